"""The report's metrics: mean tip error, mean pendulum angle, solver time, real-time factor."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SETPOINT_WINDOW = 300
"""Setpoint errors are averaged over the last 300 simulation steps (0.6 s at 500 Hz)."""


@dataclass(frozen=True)
class Metrics:
    """Figures of one run.

    Attributes:
        position_error_m: Mean L2 tip error over the evaluation window [m].
        angle_error_deg: Mean absolute pendulum angle over the window [deg].
        window_steps: Number of steps averaged.
        solver_time_s: Total wall time of the online solves [s].
        real_time_factor: Simulated time / solver time [-].
        solves: Number of online solves.
        solve_time_median_s: Median solve time [s].
        solve_time_p95_s: 95th percentile solve time [s].
        solve_time_max_s: Slowest solve [s].
        iterations_mean: Mean solver iterations per solve.
        deadline_s: Control period (factor x sim dt) [s].
        deadline_misses: Solves slower than the control period.
    """

    position_error_m: float
    angle_error_deg: float
    window_steps: int
    solver_time_s: float
    real_time_factor: float
    solves: int
    solve_time_median_s: float
    solve_time_p95_s: float
    solve_time_max_s: float
    iterations_mean: float
    deadline_s: float
    deadline_misses: int


def tracking_errors(tip: np.ndarray, target: np.ndarray, angle_deg: np.ndarray, kind: str,
                    ) -> tuple[float, float, int]:  # fmt: skip
    """Mean L2 position error and mean absolute angle over the report's window.

    Args:
        tip: Tip positions, one row per step [m].
        target: Targets, one row per step [m].
        angle_deg: Pendulum angles [deg].
        kind: ``"setpoint"`` (last :data:`SETPOINT_WINDOW` steps) or ``"path"`` (all steps).

    Returns:
        (position error [m], angle [deg], steps averaged); NaN if there are no steps.
    """
    n = tip.shape[0]
    if n == 0:
        return math.nan, math.nan, 0
    start = max(0, n - SETPOINT_WINDOW) if kind == "setpoint" else 0
    err = np.linalg.norm(tip[start:] - target[start:], axis=1)
    return float(err.mean()), float(np.abs(angle_deg[start:]).mean()), n - start


def solve_metrics(times: list[float], iterations: list[int], simulated_s: float,
                  deadline_s: float) -> dict[str, float]:  # fmt: skip
    """Timing figures of the online solves."""
    t = np.asarray(times, dtype=float)
    total = float(t.sum())
    return {
        "solver_time_s": total,
        "real_time_factor": simulated_s / total if total > 0 else math.inf,
        "solves": int(t.size),
        "solve_time_median_s": float(np.median(t)) if t.size else math.nan,
        "solve_time_p95_s": float(np.percentile(t, 95)) if t.size else math.nan,
        "solve_time_max_s": float(t.max()) if t.size else math.nan,
        "iterations_mean": float(np.mean(iterations)) if iterations else math.nan,
        "deadline_s": deadline_s,
        "deadline_misses": int(np.count_nonzero(t > deadline_s)),
    }
