"""The run folder: ``summary.json`` and ``run.npz``, written atomically and read back.

A run of ``pacro run-*`` and a real robot's log (``pacro log import``) write the same folder;
the video, the page, the viewer and the replay read it with :func:`load_run`.
"""

from __future__ import annotations

import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._io import write_atomic
from ..exceptions import ModelFileError


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def _finite(obj):
    """JSON has no NaN/inf: write them as null."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    return obj


def write_summary(path: Path, summary: dict) -> None:
    """``summary`` as JSON, atomically (numpy values as numbers, NaN and inf as null)."""
    data = _finite(json.loads(json.dumps(summary, default=_json_default)))
    write_atomic(path, json.dumps(data, indent=2) + "\n")


def write_arrays(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """``arrays`` as a compressed ``.npz``, atomically."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_atomic(path, buffer.getvalue())



@dataclass(frozen=True)
class RunData:
    """A saved run folder, as the renderers need it.

    Attributes:
        folder: The folder.
        summary: ``summary.json``.
        arrays: ``run.npz`` (t, q, tip, tip_target, angle_deg, ...).
    """

    folder: Path
    summary: dict
    arrays: dict

    @property
    def duration(self) -> float:
        """Recorded time [s]."""
        t = self.arrays["t"]
        return float(t[-1] - t[0] + (t[1] - t[0])) if t.size > 1 else 0.0


def load_run(folder: str | os.PathLike) -> RunData:
    """Read ``summary.json`` and ``run.npz`` of a run folder.

    Raises:
        ModelFileError: The folder is not a run folder (names the missing file).
    """
    folder = Path(folder)
    for name in ("summary.json", "run.npz"):
        if not (folder / name).is_file():
            raise ModelFileError(str(folder), f"no {name}: not a run folder (pacro run-* --out)")
    try:
        summary = json.loads((folder / "summary.json").read_text())
        with np.load(folder / "run.npz") as data:
            arrays = {k: data[k] for k in data.files}
    except (ValueError, OSError) as e:
        raise ModelFileError(str(folder), f"unreadable run files ({e})") from e
    return RunData(folder, summary, arrays)


