"""The lab's hardware controller: the FDDP plan's torques plus its time-varying gains.

No online solve: at time t the torque is the plan's torque of the node containing t, corrected
by that node's feedback gains K_n about the plan's state interpolated at t. The lab ran this on
the real WAM when its MPC could not cope with the rig's sensing and delays (``rig.md``).
"""

from __future__ import annotations

import numpy as np

from .controller import SolveStats
from .preplan import Preplan
from .problem import N_ARM


class LqrController:
    """Time-varying LQR along an offline plan (built once; :meth:`reset`, :meth:`step`).

    Args:
        plan: The FDDP plan (its node states, torques and gains).
        node_dt: The plan's node duration [s].
        torque_limits: The actuators' limits [N m].
    """

    def __init__(self, plan: Preplan, node_dt: float, torque_limits: np.ndarray) -> None:
        self.plan, self.node_dt = plan, float(node_dt)
        self._xs, self._us, self._K = plan.xs, plan.us, plan.K
        self._n = self._us.shape[0]
        self._limits = np.asarray(torque_limits, dtype=float)
        self._u = np.zeros(N_ARM)
        self.stats = SolveStats()  # no online solves: stays empty

    def reset(self, x0: np.ndarray) -> None:
        """Nothing to forget: the policy is the plan."""
        self.stats = SolveStats()

    def step(self, x: np.ndarray, t: float) -> np.ndarray:
        """Arm torques at state ``x`` and time ``t`` [s] (the returned array is reused)."""
        s = min(max(t / self.node_dt, 0.0), float(self._n))
        n = min(int(s), self._n - 1)
        w = s - n
        nominal = (1.0 - w) * self._xs[n] + w * self._xs[n + 1]
        u = self._us[n] - self._K[n] @ (x - nominal)
        np.clip(u[:N_ARM], -self._limits, self._limits, out=self._u)
        return self._u
