"""Reference files: tip offsets from the initial tip, one reader per format.

A new format is one reader (a path to N x 3 offsets every 8 ms, in pacro's world) and one
line in :data:`REFERENCE_FORMATS`; ``run-trajectory --format`` and ``pacro log import
--reference-format`` read this registry.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from .._registry import lookup
from ..exceptions import TrajectoryFileError
from ..models import get_conventions
from .trajectories import load_trajectory

LAB_REFERENCE_DT = 0.008
"""The lab's references are sampled every 8 ms (its evaluation script's time base) [s]."""


def load_reference(path: str | Path, fmt: str = "lab-wam", loops: int = 4
                   ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Read a reference of tip offsets from the initial tip, in pacro's world frame.

    ``lab-wam``: array ``pos`` of shape (N, K, 3) (or (N, 3)), offsets of the tip from its start
    in the lab's world frame every 8 ms; column 0 is used and turned into pacro's world
    (:data:`pacro.models.CONVENTIONS` ``["lab-wam"]``). ``rows``: as :func:`load_trajectory`,
    resampled to 8 ms. Either is played ``loops`` times in a row, as on the rig (the lab's
    script tiles its reference 4 times).

    Args:
        path: The file.
        fmt: One of :data:`REFERENCE_FORMATS`.
        loops: How many times the reference is played.

    Returns:
        (t from 0 [s], offsets N x 3 [m]).

    Raises:
        UnknownNameError: Unknown format.
        TrajectoryFileError: Missing file, no ``pos`` array, wrong shape, NaN.
    """
    reader = lookup(REFERENCE_FORMATS, "reference format", fmt)
    if not (isinstance(loops, int) and loops >= 1):
        raise TrajectoryFileError(str(path), f"loops must be an integer >= 1, got {loops!r}")
    path = Path(path)
    one = reader(path)
    offsets = np.tile(one, (loops, 1))
    return LAB_REFERENCE_DT * np.arange(offsets.shape[0]), offsets


def read_rows(path: Path) -> np.ndarray:
    """One play of a ``rows`` reference (t, x, y, z in CSV or NPY), every 8 ms (N x 3) [m]."""
    return load_trajectory(path, np.zeros(3), LAB_REFERENCE_DT).p


def read_lab_wam(path: Path) -> np.ndarray:
    """One play of the lab's reference (its ``pos`` array), in pacro's world (N x 3) [m]."""
    if not path.is_file():
        raise TrajectoryFileError(str(path), "no such file")
    try:
        with np.load(path, allow_pickle=False) as data:
            if "pos" not in data.files:
                present = ", ".join(data.files) or "none"
                raise TrajectoryFileError(str(path), f"no array 'pos' (it has: {present})")
            pos = np.asarray(data["pos"], dtype=float)
    except (OSError, ValueError) as e:
        raise TrajectoryFileError(str(path), f"not a readable .npz file ({e})") from e
    if pos.ndim == 3 and pos.shape[2] == 3:
        pos = pos[:, 0, :]
    if pos.ndim != 2 or pos.shape[1] != 3 or pos.shape[0] < 2:
        raise TrajectoryFileError(str(path), f"'pos' must be N x K x 3 or N x 3 with N >= 2, "
                                             f"got shape {pos.shape}")  # fmt: skip
    bad = np.nonzero(~np.all(np.isfinite(pos), axis=1))[0]
    if bad.size:
        raise TrajectoryFileError(str(path), "NaN or infinite value", int(bad[0]) + 1)
    return get_conventions("lab-wam").vectors(pos)




REFERENCE_FORMATS: dict[str, Callable[[Path], np.ndarray]] = {
    "lab-wam": read_lab_wam,  # the lab's eight_trajectories.npz
    "rows": read_rows,  # (t, x, y, z) rows in CSV or NPY
}
"""Reference readers by format name."""
