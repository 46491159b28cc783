"""Writing a run to disk: summary.json, run.npz and PNG plots, each written atomically."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np

from .._io import write_atomic
from .run import RunResult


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


def save_run(result: RunResult, out_dir: str | Path, plots: bool = True) -> list[Path]:
    """Write ``summary.json``, ``run.npz`` and (optionally) the plots into ``out_dir``.

    ``run.npz`` holds t, q, v, tau (arm torques applied at each MuJoCo step), tip, tip_target,
    angle_deg, pivot, the controller's per-solve times and iterations, and the preplanned tip
    trajectory (PMPC): enough to replay and check the run outside pacro.

    Returns:
        The files written.
    """
    out = Path(out_dir)
    rec = result.record
    summary = _finite(json.loads(json.dumps(result.summary(), default=_json_default)))
    written = [out / "summary.json", out / "run.npz"]
    write_atomic(written[0], json.dumps(summary, indent=2) + "\n")
    arrays = {
        "t": rec.t, "q": rec.q, "v": rec.v, "tau": rec.tau, "tip": rec.tip,
        "tip_target": rec.tip_target, "angle_deg": rec.angle_deg, "pivot": rec.pivot,
    }  # fmt: skip
    if rec.tau_applied is not None:
        arrays["tau_applied"] = rec.tau_applied
    if rec.push_force is not None and np.any(rec.push_force):
        arrays["push_force"] = rec.push_force
    if result.preplan is not None:
        arrays["preplan_tip"] = result.preplan.tip.p
        arrays["preplan_angle_deg"] = result.preplan.angle_deg
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_atomic(written[1], buffer.getvalue())
    if plots and rec.t.size:
        from .plots import plot_run

        written += plot_run(result, out)
    return written
