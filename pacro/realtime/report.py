"""What a wall-clock run measured, as one-line summaries and record files.

The robot side writes the run folder every ``pacro run-*`` writes (:mod:`pacro.runs`:
``summary.json`` with the resolved settings and the same figures, ``run.npz``, the plots and
``index.html``), measured as a simulated run is (:func:`pacro.control.measure_run`), with the
wall clock's own figures under ``summary.json``'s ``wall_clock`` (ticks missed,
measurement-to-torque latency, its own work per tick, mode changes, dropped commands) and its
per-tick arrays in ``wall_clock.npz``. The controller side writes ``controller.json`` and
``controller.npz``.
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._io import write_atomic
from ..control import RunResult, measure_run, tracking_errors
from ..runs import SimulationRecord, save_run, write_run_page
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
            "scheduling": record.scheduling, "middleware": record.middleware,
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
            "middleware": record.middleware,
            "tick_ms": _percentiles(record.tick), "estimator_ms": _percentiles(record.estimator),
            "solves": int(record.solves.size), "solve_ms": _percentiles(record.solves),
            "solver_threads": record.solver_threads, "took_over": record.took_over,
            "iterations_mean": float(record.solve_iterations.mean())
            if record.solve_iterations.size else float("nan"),
            "dropped": record.dropped}  # fmt: skip


def serve_summary(record: ServeRecord) -> str:
    """A few lines for the terminal."""
    f = serve_figures(record)
    tick, est = f["tick_ms"], f["estimator_ms"]
    return "\n".join([
        f"serve: stopped: {f['reason']}",
        *([f"took over at t = {f['took_over']:.3f} s (standby)"]
          if f["took_over"] is not None else []),
        f"readings answered            {f['readings']} ({f['skipped']} passed over for newer)",
        f"tick (estimate + policy) [ms] p50 {tick['p50']:.3f}, p99 {tick['p99']:.3f}, "
        f"max {tick['max']:.3f}",
        f"estimator [ms]               p50 {est['p50']:.3f}, p99 {est['p99']:.3f}",
        *([f"solves (own process) [ms]    {f['solves']}: p50 {f['solve_ms']['p50']:.3f}, "
           f"p99 {f['solve_ms']['p99']:.3f}, max {f['solve_ms']['max']:.3f}, "
           f"{f['iterations_mean']:.2f} iterations on average"]
          if f["solves"] else []),
        *(f"{topic} admitted {c['admitted']}, dropped "
          + (", ".join(f"{k} {v}" for k, v in c.items() if v and k != "admitted") or "none")
          for topic, c in f["dropped"].items()),
    ])  # fmt: skip


def _npz(**arrays: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


@dataclass(frozen=True)
class WallClockRun:
    """A wall-clock run as the run folder takes it (:class:`pacro.runs.RunLike`).

    Attributes:
        result: The plant's record measured as every run is (no solves: they ran elsewhere).
        figures: The wall clock's own (:func:`robot_figures`).
    """

    result: RunResult
    figures: dict

    @property
    def record(self) -> SimulationRecord:
        """Every tick's data."""
        return self.result.record

    @property
    def preplan(self):
        """PMPC's plan (``None`` otherwise)."""
        return self.result.preplan

    @property
    def torque_limits(self) -> tuple[float, ...]:
        """The arm's torque limits [N m]."""
        return self.result.torque_limits

    @property
    def task(self):
        """The task."""
        return self.result.task

    def summary(self) -> dict:
        """A run's summary, with the wall clock's figures under ``wall_clock``."""
        return {**self.result.summary(), "wall_clock": self.figures}


def wall_clock_run(record: RobotRecord, task, prepared) -> WallClockRun:
    """The robot side's record as a run (:class:`WallClockRun`)."""
    n = record.t.size
    sim = SimulationRecord(record.t, record.q, record.v, record.tau, record.tip, record.pivot,
                           prepared.target.p[:n], pendulum_angle_deg(record.pivot, record.tip),
                           record.fell, record.reason)  # fmt: skip
    dt = float(prepared.config.mpc.sim_dt)
    result = measure_run(task, prepared, sim, None, n * dt)
    return WallClockRun(result, robot_figures(record, prepared))


def write_robot_record(record: RobotRecord, task, prepared, out_dir: str | Path,
                       plots: bool = True) -> list[Path]:  # fmt: skip
    """The run folder of the robot side in ``out_dir`` (and ``wall_clock.npz``, per tick)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = save_run(wall_clock_run(record, task, prepared), out, plots=plots)
    paths.append(out / "wall_clock.npz")
    write_atomic(paths[-1], _npz(t=record.t, mode=record.mode, latency=record.latency,
                                 work=record.work, sent=record.sent))  # fmt: skip
    paths.append(write_run_page(out))
    return paths


def write_serve_record(record: ServeRecord, out_dir: str | Path) -> list[Path]:
    """``controller.json`` (figures) and ``controller.npz`` (per reading) in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "controller.json", out / "controller.npz"]
    write_atomic(paths[0], json.dumps(serve_figures(record), indent=2, default=float))
    write_atomic(paths[1], _npz(t=record.t, estimate=record.estimate, tau=record.tau,
                                tick=record.tick, estimator=record.estimator,
                                solves=record.solves, iterations=record.solve_iterations,
                                received=record.received,
                                answered=record.answered))  # fmt: skip
    return paths

