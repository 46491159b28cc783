"""Saving a run: its folder's summary.json, run.npz and PNG plots, each written atomically."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .folder import write_arrays, write_summary
from .record import RunLike


def save_run(result: RunLike, out_dir: str | Path, plots: bool = True,
             host_probe_ms: float | None = None) -> list[Path]:  # fmt: skip
    """Write ``summary.json``, ``run.npz`` and (optionally) the plots into ``out_dir``.

    ``run.npz`` holds t, q, v, tau (arm torques applied at each MuJoCo step), tip, tip_target,
    angle_deg, pivot, the controller's per-solve times and iterations, and the preplanned tip
    trajectory (PMPC): enough to replay and check the run outside pacro.

    Args:
        result: The run.
        out_dir: The folder (created).
        plots: Also write the PNG plots.
        host_probe_ms: The host's speed just before the run
            (:func:`pacro.experiments.host_probe_ms`), recorded in ``summary.json``.

    Returns:
        The files written.
    """
    out = Path(out_dir)
    rec = result.record
    written = [out / "summary.json", out / "run.npz"]
    write_summary(written[0], {**result.summary(), "host_probe_ms": host_probe_ms})
    arrays = {
        "t": rec.t, "q": rec.q, "v": rec.v, "tau": rec.tau, "tip": rec.tip,
        "tip_target": rec.tip_target, "angle_deg": rec.angle_deg, "pivot": rec.pivot,
    }  # fmt: skip
    if rec.tau_applied is not None:
        arrays["tau_applied"] = rec.tau_applied
    if rec.push_force is not None and np.any(rec.push_force):
        arrays["push_force"] = rec.push_force
    if result.preplan is not None:
        n = rec.t.size  # the run's rows (a path's plan goes on beyond them)
        arrays["preplan_tip"] = result.preplan.tip.p[:n]
        arrays["preplan_angle_deg"] = result.preplan.angle_deg[:n]
    write_arrays(written[1], arrays)
    if plots and rec.t.size:
        from .plots import plot_run

        written += plot_run(result, out)
    return written
