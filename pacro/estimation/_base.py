"""What every estimator shares: its state vector layout and its counters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

N_ARM = 4
"""Actuated arm joints (the last two of the model's joints are the passive hinges)."""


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


class StateEstimate:
    """The estimate ``z = (q, v, d)``: positions, velocities, arm torque disturbance.

    Subclasses set ``self.n`` (joints) and ``self.z``.
    """

    n: int
    z: np.ndarray

    @property
    def state(self) -> np.ndarray:
        """The estimated ``(q, v)`` now (a view)."""
        return self.z[: 2 * self.n]

    @property
    def disturbance(self) -> np.ndarray:
        """The estimated torque disturbance on each arm joint [N m] (a view)."""
        return self.z[2 * self.n :]
