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


def write_summary(path: Path, summary: dict) -> None:
    """``summary`` as JSON, atomically (numpy values as numbers, NaN and inf as null)."""
    data = _finite(json.loads(json.dumps(summary, default=_json_default)))
    write_atomic(path, json.dumps(data, indent=2) + "\n")


def write_arrays(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """``arrays`` as a compressed ``.npz``, atomically."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_atomic(path, buffer.getvalue())


def save_run(result: RunResult, out_dir: str | Path, plots: bool = True,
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
        arrays["preplan_tip"] = result.preplan.tip.p
        arrays["preplan_angle_deg"] = result.preplan.angle_deg
    write_arrays(written[1], arrays)
    if plots and rec.t.size:
        from .plots import plot_run

        written += plot_run(result, out)
    return written


def format_summary(result: RunResult) -> str:
    """The figures of a run as the aligned text table ``pacro run-*`` prints."""
    m, st = result.metrics, result.settings
    summary = result.summary()
    window = "last 0.6 s" if result.task.kind == "setpoint" else "whole run"
    rows = [
        ("task", summary["task"] + " " + ", ".join(
            f"{k}={v}" for k, v in summary["task_settings"].items())),
        ("controller", f"{st.controller} ({st.strategy}), H={st.mpc.horizon}, "
                       f"f={st.mpc.factor}, config={st.configuration}, preset={st.preset}"),
        (f"position error ({window})", f"{m.position_error_m:.4g} m"),
        (f"angle error ({window})", f"{m.angle_error_deg:.4g} deg"
         + ("" if math.isnan(m.plan_angle_deg) else f" (plan: {m.plan_angle_deg:.4g} deg)")),
        ("fell", f"{'YES: ' + result.reason if result.fell else 'no'}"),
        ("outcome", result.outcome),
        *([("position error (whole run)", f"{m.run_position_error_m:.4g} m"),
           ("angle error (whole run)", f"{m.run_angle_error_deg:.4g} deg")]
          if window != "whole run" else []),
        ("solver time (online)", f"{m.solver_time_s:.3f} s over {m.solves} solves"),
        ("per solve median / p95 / max", f"{m.solve_time_median_s * 1e3:.2f} / "
         f"{m.solve_time_p95_s * 1e3:.2f} / {m.solve_time_max_s * 1e3:.2f} ms"),
        ("iterations per solve", f"{m.iterations_mean:.2f} (at most "
                                 f"{st.mpc.solver.max_iterations})"),
        *([("angle barrier active", f"{100 * m.angle_barrier_active:.3g} % of nodes "
            f"(beta {st.mpc.angle_beta:g}, {st.mpc.pmpc_formulation} formulation)")]
          if not math.isnan(m.angle_barrier_active) else []),
        *([("estimator", f"{st.sensing.resolved_estimator}: hinge angle RMS error "
            f"{m.estimator_angle_rms_deg:.3g} deg (pole direction "
            f"{m.estimator_direction_rms_deg:.3g} deg), rate "
            f"{m.estimator_rate_rms_deg_s:.3g} deg/s, "
            f"median {m.estimator_step_median_ms:.3g} ms per step")]
          if not math.isnan(m.estimator_angle_rms_deg) else []),
        ("deadline misses", f"{m.deadline_misses} (deadline {m.deadline_s * 1e3:.0f} ms)"),
        ("real-time factor", f"{m.real_time_factor:.2f}"),
        ("torque rate J1..J4", " / ".join(f"{v:.3g}" for v in m.torque_rate_nm)
         + " N m per step (mean |delta tau|)"),
        ("torque saturation J1..J4", " / ".join(f"{100 * v:.2g} %" for v in
                                                m.torque_saturation) + " of steps"),
        ("preplan time (offline)", f"{result.preplan_time_s:.3f} s"),
    ]  # fmt: skip
    width = max(len(r[0]) for r in rows)
    return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)
