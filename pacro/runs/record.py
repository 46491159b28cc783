"""What a closed-loop run records, one row per MuJoCo step, and how the pendulum's tilt is read."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

FALL_ANGLE_DEG = 45.0
"""Tilt [deg] beyond which the pendulum counts as fallen (the report: a mean error above 10 deg
already means a crash; 45 deg is far outside anything a balancing controller recovers from)."""


def pendulum_angle_deg(pivot: np.ndarray, tip: np.ndarray) -> np.ndarray:
    """Angle [deg] between the vector pivot -> tip and world z, row by row."""
    d = np.atleast_2d(tip) - np.atleast_2d(pivot)
    # atan2 keeps full precision near vertical, where arccos(cos) rounds tilts < 1e-8 to 0.
    return np.degrees(np.arctan2(np.hypot(d[:, 0], d[:, 1]), d[:, 2]))


@dataclass(frozen=True)
class SimulationRecord:
    """Everything recorded in a closed-loop run, one row per MuJoCo step.

    Attributes:
        t: Time at the start of each step [s].
        q: Joint positions [rad].
        v: Joint velocities [rad/s].
        tau: Arm torques applied during each step [N m].
        tip: Tip position [m].
        pivot: Pendulum pivot position [m].
        tip_target: Target tip position [m].
        angle_deg: Angle of the vector pivot -> tip with world z [deg].
        fell: Whether the run stopped on a fall or an instability.
        reason: Why it stopped early ("" if it completed).
        tau_applied: Torques MuJoCo applied (after delay, scale and bias) [N m].
        push_force: External force of the pushes at each step, world frame [N].
        estimate: The state the controller read at each step when an estimator ran (q, v),
            else ``None``.
        estimator_times: Wall time of the estimator's work at each step [s] (empty without).
        mocap_frames: Motion capture's frames as ``(time taken [s], measured markers N x 3
            [m])`` (empty without markers).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    tip: np.ndarray
    pivot: np.ndarray
    tip_target: np.ndarray
    angle_deg: np.ndarray
    fell: bool
    reason: str
    tau_applied: np.ndarray | None = None
    push_force: np.ndarray | None = None
    estimate: np.ndarray | None = None
    estimator_times: tuple[float, ...] = ()
    mocap_frames: tuple = ()


class RunLike(Protocol):
    """What the run folder needs of a finished run (:class:`pacro.control.RunResult`).

    Attributes:
        record: Every step's data.
        preplan: The offline plan, or ``None`` (its ``tip`` and ``angle_deg`` are saved).
        torque_limits: The arm's torque limits [N m].
        task: The task (its ``kind`` picks the error window).
    """

    record: SimulationRecord
    preplan: Any
    torque_limits: tuple[float, ...]
    task: Any

    def summary(self) -> dict:
        """The figures and resolved settings, JSON-ready."""
        ...
