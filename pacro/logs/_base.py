"""A real robot's log in pacro's conventions, and the checks every reader applies."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..exceptions import LogFileError
from ..models import Conventions

UNIT_TOLERANCE = 0.05
"""A logged pole direction must have a norm within 5 % of 1 (it is normalised)."""


@dataclass(frozen=True)
class RobotLog:
    """Samples of the real arm and pendulum, in pacro's joint convention and world frame.

    Attributes:
        t: Time stamps from the log's start, strictly increasing [s].
        q: Arm joint angles J1..J4 [rad].
        v: Arm joint velocities [rad/s].
        tau: Commanded arm torques [N m].
        direction: Unit vector of the pole, pivot to tip, in pacro's world [-].
        path: The file read.
        format: The reader's name.
        conventions: The conventions the reader converted from.
        skipped_rows: 0-based rows of the file dropped because they held NaN or inf.
    """

    t: np.ndarray  # [s]
    q: np.ndarray  # [rad]
    v: np.ndarray  # [rad/s]
    tau: np.ndarray  # [N m]
    direction: np.ndarray  # [-]
    path: str
    format: str
    conventions: Conventions
    skipped_rows: tuple[int, ...] = field(default=())

    @property
    def rows(self) -> int:
        """Usable samples."""
        return int(self.t.size)

    @property
    def duration(self) -> float:
        """Time from the first to the last sample [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def sample_period(self) -> float:
        """Median time between samples [s]."""
        return float(np.median(np.diff(self.t)))


def build_log(path: str, fmt: str, conventions: Conventions, t, q, v, tau, direction
              ) -> RobotLog:  # fmt: skip
    """Check arrays in the file's convention, drop NaN rows, convert to pacro's.

    Raises:
        LogFileError: Wrong shapes, time stamps that do not increase, a direction that is not
            a unit vector, or fewer than 2 usable rows.
    """
    arrays = {"t": np.asarray(t, dtype=float), "q": np.asarray(q, dtype=float),
              "v": np.asarray(v, dtype=float), "tau": np.asarray(tau, dtype=float),
              "direction": np.asarray(direction, dtype=float)}  # fmt: skip
    n = arrays["t"].shape[0] if arrays["t"].ndim == 1 else -1
    if n < 0:
        raise LogFileError(path, f"time stamps must be one column, got shape {arrays['t'].shape}")
    for name, width in (("q", 4), ("v", 4), ("tau", 4), ("direction", 3)):
        if arrays[name].shape != (n, width):
            raise LogFileError(path, f"{name} must be {n} x {width} (one row per time stamp), "
                                     f"got shape {arrays[name].shape}")  # fmt: skip
    finite = np.all(np.isfinite(np.column_stack(list(arrays.values()))), axis=1)
    skipped = tuple(int(i) for i in np.nonzero(~finite)[0])
    if finite.sum() < 2:
        raise LogFileError(path, f"no usable rows: {finite.sum()} of {n} are free of NaN")
    arrays = {k: a[finite] for k, a in arrays.items()}
    back = np.nonzero(np.diff(arrays["t"]) <= 0)[0]
    if back.size:
        row = int(np.nonzero(finite)[0][back[0] + 1])
        raise LogFileError(path, f"time stamps go back (or repeat) at row {row}: "
                                 f"{arrays['t'][back[0]]:.6g} s then "
                                 f"{arrays['t'][back[0] + 1]:.6g} s")  # fmt: skip
    norm = np.linalg.norm(arrays["direction"], axis=1)
    off = np.nonzero(np.abs(norm - 1.0) > UNIT_TOLERANCE)[0]
    if off.size:
        row = int(np.nonzero(finite)[0][off[0]])
        raise LogFileError(path, f"the pole direction at row {row} is not a unit vector "
                                 f"(norm {norm[off[0]]:.4g})")  # fmt: skip
    return RobotLog(
        t=arrays["t"] - arrays["t"][0],
        q=conventions.joints(arrays["q"]),
        v=conventions.joints(arrays["v"]),
        tau=conventions.joints(arrays["tau"]),
        direction=conventions.vectors(arrays["direction"] / norm[:, None]),
        path=path, format=fmt, conventions=conventions, skipped_rows=skipped,
    )  # fmt: skip


def npz_arrays(path: str, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The named arrays of an ``.npz`` file.

    Raises:
        LogFileError: Missing or unreadable file, or a missing array (naming those present).
    """
    if not Path(path).is_file():
        raise LogFileError(path, "no such file")
    what = f"a log is an .npz archive with the arrays {', '.join(names)}"
    if Path(path).stat().st_size == 0:
        raise LogFileError(path, f"the file is empty; {what}")
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as e:  # numpy's messages talk of pickles
        raise LogFileError(path, f"not an .npz archive (nor any file numpy reads); {what}"
                           ) from e  # fmt: skip
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise LogFileError(path, f"a single .npy array, not an archive; {what}")
    try:
        with data:
            present = list(data.files)
            missing = [n for n in names if n not in present]
            if missing:
                raise LogFileError(path, f"no array {', '.join(map(repr, missing))} (it has: "
                                         f"{', '.join(present) or 'none'})")  # fmt: skip
            return {n: np.asarray(data[n]) for n in names}
    except (OSError, ValueError, EOFError) as e:
        raise LogFileError(path, f"unreadable arrays ({e}); {what}") from e
