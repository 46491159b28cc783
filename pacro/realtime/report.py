"""What a wall-clock run measured, as one-line summaries and record files.

The robot side writes ``robot.json`` (resolved settings, outcome, tip error, ticks missed,
measurement-to-torque latency, its own work per tick, mode changes, dropped commands) and
``robot.npz`` (per tick); the controller side ``controller.json`` and ``controller.npz``.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from .._io import write_atomic
from ..control import settings_record, tracking_errors
from ..runs.record import pendulum_angle_deg
from .robot import MODES, RobotRecord
from .serve import ServeRecord


def _percentiles(x: np.ndarray, scale: float = 1e3) -> dict[str, float]:
    """p50 / p99 / max of ``x`` times ``scale`` (ms by default); NaN when empty."""
    if not x.size:
        return {"p50": float("nan"), "p99": float("nan"), "max": float("nan")}
    return {"p50": float(np.median(x) * scale), "p99": float(np.percentile(x, 99) * scale),
            "max": float(x.max() * scale)}  # fmt: skip


def robot_figures(record: RobotRecord, prepared) -> dict:
    """The robot side's figures: outcome, tip error, missed ticks, latency, work."""
    n = record.t.size
    target = prepared.target.p[:n]
    error = float("nan")
    if n:
        angle = pendulum_angle_deg(record.pivot, record.tip)
        error = float(tracking_errors(record.tip, target, angle, "path")[0])
    return {"outcome": "fell" if record.fell else ("balanced" if n else "not run"),
            "reason": record.reason, "steps": n,
            "duration_s": float(n * prepared.config.mpc.sim_dt),
            "run_position_error_m": error,
            "missed_ticks": record.missed,
            "missed_per_10k": 1e4 * record.missed / max(n, 1),
            "safe_hold_share": float(np.mean(record.mode == MODES.index("safe-hold")))
            if n else float("nan"),
            "latency_ms": _percentiles(record.latency), "work_ms": _percentiles(record.work),
            "events": [[t, what] for t, what in record.events],
            "scheduling": record.scheduling,
            "dropped": record.dropped}  # fmt: skip


def robot_summary(record: RobotRecord, prepared) -> str:
    """A few lines for the terminal."""
    f = robot_figures(record, prepared)
    lat, work = f["latency_ms"], f["work_ms"]
    dropped = ", ".join(f"{k} {v}" for k, v in f["dropped"].items() if v and k != "admitted")
    return "\n".join([
        f"robot: {f['outcome']} after {f['duration_s']:.3f} s"
        + (f" ({f['reason']})" if f["reason"] else ""),
        f"tip error (whole run)        {f['run_position_error_m']:.4g} m",
        f"missed ticks                 {f['missed_ticks']} ({f['missed_per_10k']:.1f} per 10^4)",
        f"reading -> torque [ms]       p50 {lat['p50']:.3f}, p99 {lat['p99']:.3f}, "
        f"max {lat['max']:.3f}",
        f"robot work per tick [ms]     p50 {work['p50']:.3f}, p99 {work['p99']:.3f}",
        f"safe hold                    {100 * f['safe_hold_share']:.1f} % of ticks, "
        f"{len(f['events'])} mode changes",
        f"commands admitted            {f['dropped']['admitted']}; dropped: {dropped or 'none'}",
    ])  # fmt: skip


def serve_figures(record: ServeRecord) -> dict:
    """The controller side's figures: tick and estimator times, drops, why it stopped."""
    return {"reason": record.reason, "readings": int(record.t.size),
            "skipped": record.skipped, "scheduling": record.scheduling,
            "tick_ms": _percentiles(record.tick), "estimator_ms": _percentiles(record.estimator),
            "solves": int(record.solves.size), "solve_ms": _percentiles(record.solves),
            "dropped": record.dropped}  # fmt: skip


def serve_summary(record: ServeRecord) -> str:
    """A few lines for the terminal."""
    f = serve_figures(record)
    tick, est = f["tick_ms"], f["estimator_ms"]
    return "\n".join([
        f"serve: stopped: {f['reason']}",
        f"readings answered            {f['readings']} ({f['skipped']} passed over for newer)",
        f"tick (estimate + policy) [ms] p50 {tick['p50']:.3f}, p99 {tick['p99']:.3f}, "
        f"max {tick['max']:.3f}",
        f"estimator [ms]               p50 {est['p50']:.3f}, p99 {est['p99']:.3f}",
        *([f"solves (own process) [ms]    {f['solves']}: p50 {f['solve_ms']['p50']:.3f}, "
           f"p99 {f['solve_ms']['p99']:.3f}, max {f['solve_ms']['max']:.3f}"]
          if f["solves"] else []),
        *(f"{topic} admitted {c['admitted']}, dropped "
          + (", ".join(f"{k} {v}" for k, v in c.items() if v and k != "admitted") or "none")
          for topic, c in f["dropped"].items()),
    ])  # fmt: skip


def _npz(**arrays: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def write_robot_record(record: RobotRecord, task, prepared, out_dir: str | Path) -> list[Path]:
    """``robot.json`` (settings and figures) and ``robot.npz`` (per tick) in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = {**settings_record(task, prepared.config),
               "wall_clock": robot_figures(record, prepared)}  # fmt: skip
    paths = [out / "robot.json", out / "robot.npz"]
    write_atomic(paths[0], json.dumps(summary, indent=2, default=float))
    write_atomic(paths[1], _npz(t=record.t, q=record.q, v=record.v, tau=record.tau,
                                tip=record.tip, pivot=record.pivot, mode=record.mode,
                                latency=record.latency, work=record.work))  # fmt: skip
    return paths


def write_serve_record(record: ServeRecord, out_dir: str | Path) -> list[Path]:
    """``controller.json`` (figures) and ``controller.npz`` (per reading) in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "controller.json", out / "controller.npz"]
    write_atomic(paths[0], json.dumps(serve_figures(record), indent=2, default=float))
    write_atomic(paths[1], _npz(t=record.t, estimate=record.estimate, tau=record.tau,
                                tick=record.tick, estimator=record.estimator,
                                solves=record.solves))  # fmt: skip
    return paths

