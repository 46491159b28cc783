"""A measured log as a run folder (``summary.json``, ``run.npz``, plots, ``index.html``)."""

from __future__ import annotations

import math
from pathlib import Path

from ..runs.folder import write_arrays, write_summary
from .measure import LogRun


def save_log_run(run: LogRun, out_dir: str | Path, plots: bool = True) -> list[Path]:
    """Write the folder a ``pacro run-*`` writes, from a log (``pacro render`` works on it).

    ``run.npz`` holds the log's rows: t, q (arm joints and the hinge angles that give the logged
    direction in pacro's model), v, tau (commanded), tip, tip_target, angle_deg, pivot.

    Returns:
        The files written.
    """
    from ..runs.page import write_run_page
    from ..runs.plots import plot_record

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rec = run.record
    written = [out / "summary.json", out / "run.npz"]
    write_summary(written[0], run.summary())
    write_arrays(written[1], {"t": rec.t, "q": rec.q, "v": rec.v, "tau": rec.tau,
                              "tip": rec.tip, "tip_target": rec.tip_target,
                              "angle_deg": rec.angle_deg, "pivot": rec.pivot})  # fmt: skip
    if plots:
        kind = "path" if run.kind == "tracking" else "setpoint"
        written += plot_record(rec, out, run.torque_limits, kind, tip_label="tip (real log)")
    written.append(write_run_page(out))
    return written


def _m(value: float) -> str:
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else f"{value:.4e} m"  # fmt: skip


def format_log_run(run: LogRun) -> str:
    """The figures of a measured log as the aligned text ``pacro log import`` prints."""
    lab = run.lab_figures
    pub = lab["published"]
    log = run.log
    rows = [
        ("log", f"{log.path} ({log.format}: {log.rows} rows, {log.duration:.1f} s, median "
                f"{1e3 * log.sample_period:.3g} ms apart; {len(log.skipped_rows)} NaN rows "
                "skipped)"),
        ("conventions", log.conventions.description),
        ("task", run.kind + ("" if run.kind == "hold" else
                             f" (reference starts at {run.reference_start_s:.3f} s"
                             + (", estimated" if run.reference_start_estimated else "")
                             + f"; {run.loops} plays)")),
        ("window", f"{run.window_s[0]:.2f} .. {run.window_s[1]:.2f} s"),
        ("position error (window)", _m(run.position_error_m)),
        ("angle error (window)", f"{run.angle_error_deg:.4g} deg (max {run.max_angle_deg:.3g})"),
        ("position error (whole log)", _m(run.run_position_error_m)),
        *([("lab's hold figure, its way", f"{_m(lab['hold_m'])} (published "
                                          f"{pub['hold']:.4e} m)")] if "hold_m" in lab else []),
        *([("lab's tracking figure, its way",
            f"{_m(lab['tracking_m'])} over {lab['tracking_samples']} samples "
            f"(published {pub['tracking']:.4e} m)")] if "tracking_m" in lab else []),
        ("torque rate J1..J4", " / ".join(f"{v:.3g}" for v in run.torque_rate_nm)
         + " N m per sample (mean |delta tau|)"),
        ("torque range J1..J4", " / ".join(f"{lo:.3g}..{hi:.3g}" for lo, hi in
                                           run.torque_range_nm) + " N m"),
        ("torque saturation J1..J4", " / ".join(f"{100 * v:.2g} %" for v in
                                                run.torque_saturation) + " of samples"),
        ("fell", "YES" if run.fell else "no"),
        ("outcome", run.outcome),
    ]  # fmt: skip
    width = max(len(r[0]) for r in rows)
    return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)
