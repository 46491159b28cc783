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
        torque_rate_nm: Mean |tau[k+1] - tau[k]| per simulation step, per arm joint [N m].
        torque_saturation: Fraction of steps with the torque at its limit, per arm joint [-].
        run_position_error_m: Mean tip error over the whole run, beside the report's window
            [m].
        run_angle_error_deg: Mean tilt over the whole run [deg].
        plan_angle_deg: PMPC: mean tilt of the offline plan over the same window as
            ``angle_error_deg`` (a path's tilt is part of its motion: compare the two), NaN
            for plain MPC [deg].
        estimator_angle_rms_deg: RMS error of the estimated hinge angles against the truth
            over the run [deg] (NaN without an estimator).
        estimator_direction_rms_deg: RMS error of the estimated pole direction in the world,
            per axis across the pole [deg] (free of the hinges' parametrisation).
        estimator_rate_rms_deg_s: RMS error of the estimated hinge rates [deg/s].
        estimator_step_median_ms: Median wall time of the estimator's work per step [ms].
        angle_barrier_active: PMPC: share of the online solutions' running nodes where the
            clipped angle barrier is active, i.e. the tilt beyond beta x the plan's (NaN for
            plain MPC) [-].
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
    torque_rate_nm: tuple[float, ...] = ()
    torque_saturation: tuple[float, ...] = ()
    run_position_error_m: float = math.nan
    run_angle_error_deg: float = math.nan
    plan_angle_deg: float = math.nan
    angle_barrier_active: float = math.nan
    estimator_angle_rms_deg: float = math.nan
    estimator_direction_rms_deg: float = math.nan
    estimator_rate_rms_deg_s: float = math.nan
    estimator_step_median_ms: float = math.nan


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


def torque_metrics(tau: np.ndarray, limits: np.ndarray, rtol: float = 1e-6
                   ) -> tuple[tuple[float, ...], tuple[float, ...]]:  # fmt: skip
    """Smoothness of the applied torques: mean |delta tau| per step and time at the limit.

    Args:
        tau: Torques, one row per simulation step [N m].
        limits: Torque limit per joint [N m].
        rtol: A torque within ``rtol`` of its limit counts as saturated.

    Returns:
        (mean absolute change per step, fraction of steps saturated), per joint.
    """
    tau = np.asarray(tau, dtype=float)
    if tau.shape[0] == 0:
        nan = (math.nan,) * tau.shape[1]
        return nan, nan
    rate = np.abs(np.diff(tau, axis=0)).mean(axis=0) if tau.shape[0] > 1 else \
        np.zeros(tau.shape[1])  # fmt: skip
    limits = np.asarray(limits, dtype=float)
    saturated = (np.abs(tau) >= limits * (1 - rtol)).mean(axis=0)
    return tuple(float(v) for v in rate), tuple(float(v) for v in saturated)


def barrier_share(active: list[int], horizon: int) -> float:
    """Share of running nodes with an active angle barrier over all solves (NaN if none)."""
    return float(np.sum(active)) / (len(active) * horizon) if active else math.nan


def window_mean(values: np.ndarray, steps: int, kind: str) -> float:
    """Mean |value| over the evaluation window of a run of ``steps`` steps (NaN if empty)."""
    v = np.abs(np.asarray(values, dtype=float)[:steps])
    if v.size == 0:
        return math.nan
    start = max(0, v.size - SETPOINT_WINDOW) if kind == "setpoint" else 0
    return float(v[start:].mean())


def pole_directions(model, q: np.ndarray) -> np.ndarray:
    """Unit pivot-to-tip directions in the world of the configurations ``q`` (N x nq)."""
    import pinocchio as pin

    data = model.createData()
    pivot, tip = model.getJointId("pendulum_x"), model.getFrameId("pendulum_tip")
    out = np.zeros((q.shape[0], 3))
    for k in range(q.shape[0]):
        pin.forwardKinematics(model, data, q[k])
        pin.updateFramePlacement(model, data, tip)
        out[k] = data.oMf[tip].translation - data.oMi[pivot].translation
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def estimator_metrics(q: np.ndarray, v: np.ndarray, estimate: np.ndarray | None,
                      times: tuple[float, ...], model=None) -> dict[str, float]:  # fmt: skip
    """The estimator's errors against the truth, and its cost.

    With the planner's Pinocchio ``model``, also the error of the pole's direction in the
    world: the hinge angles are a parametrisation, singular where the second hinge is at
    90 deg (the human-like configuration holds it at 88.8 deg), the direction is not.
    """
    if estimate is None or estimate.shape[0] == 0:
        return {}
    nq = q.shape[1]
    angle = estimate[:, nq - 2 : nq] - q[:, nq - 2 :]
    rate = estimate[:, -2:] - v[:, -2:]
    direction = {}
    if model is not None:
        diff = pole_directions(model, estimate[:, :nq]) - pole_directions(model, q)
        # Per axis across the pole (comparable with one hinge angle's error) [rad].
        direction = {"estimator_direction_rms_deg": float(np.degrees(np.sqrt(
            np.mean(np.sum(diff**2, axis=1)) / 2.0)))}  # fmt: skip
    return {**direction,
            "estimator_angle_rms_deg": float(np.degrees(np.sqrt(np.mean(angle**2)))),
            "estimator_rate_rms_deg_s": float(np.degrees(np.sqrt(np.mean(rate**2)))),
            "estimator_step_median_ms": 1e3 * float(np.median(times)) if times else math.nan}
