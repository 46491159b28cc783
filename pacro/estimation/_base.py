"""What every estimator shares: its state vector layout and its counters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError

N_ARM = 4
"""Actuated arm joints (the last two of the model's joints are the passive hinges)."""


def check_friction(damping: tuple[float, ...], coulomb: tuple[float, ...],
                   coulomb_velocity: float) -> None:  # fmt: skip
    """Validate an estimator's friction model (per arm joint; ``ParameterError`` if not)."""
    for name, value in (("damping", damping), ("coulomb", coulomb)):
        if len(value) != N_ARM or not all(is_finite(c) and c >= 0 for c in value):
            raise ParameterError(name, value, f"{N_ARM} finite numbers >= 0")
    if not (is_finite(coulomb_velocity) and coulomb_velocity > 0):
        raise ParameterError("coulomb_velocity", coulomb_velocity, "a finite number > 0 [rad/s]")


@dataclass
class EstimatorStats:
    """Counters of an estimator since its reset.

    Attributes:
        joint_updates: Joint readings applied.
        frame_updates: Motion-capture frames applied.
        rejected: Readings or frames rejected by the gate.
        too_old: Frames older than the history (dropped).
        replayed_steps: Steps re-propagated for late frames.
    """

    joint_updates: int = 0
    frame_updates: int = 0
    rejected: int = 0
    too_old: int = 0
    replayed_steps: int = 0


@dataclass(frozen=True)
class Frame:
    """One motion-capture frame of the pole.

    Attributes:
        taken: When it was taken [s].
        direction: The pole's measured unit direction in the world, pivot to tip.
        hinges: The two hinge angles it gives at the arm's joint reading then [rad].
    """

    taken: float
    direction: np.ndarray
    hinges: np.ndarray


class StateEstimate:
    """The estimate ``z = (q, v, d)``: positions, velocities, arm torque disturbance.

    Subclasses set ``self.n`` (joints) and ``self.z``.
    """

    n: int
    z: np.ndarray

    def update_frame(self, hinges: np.ndarray, t_taken: float) -> bool:  # pragma: no cover
        raise NotImplementedError

    def update_capture(self, frame: Frame) -> bool:
        """Apply a motion-capture frame (by default: its hinge angles)."""
        return self.update_frame(frame.hinges, frame.taken)

    @property
    def unmodelled_torque(self) -> np.ndarray:
        """What acts on the arm beside the command, as far as the estimator knows [N m].

        The loop subtracts it from the commands (``SensingSettings.compensate_disturbance``).
        By default the estimated disturbance.
        """
        return self.disturbance

    @property
    def state(self) -> np.ndarray:
        """The estimated ``(q, v)`` now (a view)."""
        return self.z[: 2 * self.n]

    @property
    def disturbance(self) -> np.ndarray:
        """The estimated torque disturbance on each arm joint [N m] (a view)."""
        return self.z[2 * self.n :]
