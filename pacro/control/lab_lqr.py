"""The lab's LQR as it ran on the real WAM: its own plan, its weights, at its rate.

The lab's hardware controller (``Flo-Wo/IP2-Pendulum-Acrobatics``, ``src_cpp/controller/
lqr_tracker.cpp`` and its report; facts in ``rig.md``) plans the whole task once with Box-FDDP
on Euler nodes of one control period (8 ms) and then, at every control tick k, sends the
plan's torque of node k corrected by that node's feedback gains about the plan's state of
node k: ``u_k - K_k (x - x_k)``, held until the next tick. Its costs per node: the pole tip
on the target (1e3), every state about the initial one (positions and velocities, the "rest
posture", 0.1), the torques about zero (1e-3) and a quadratic barrier 0.1 rad inside the joint
limits (1e6); at the terminal node the tip and the state again. For the eight the lab raised
the control penalty to 3e-2 and the rest posture to 5 ("high LQR gains made the real torques
oscillate"). Its plan had no friction and no armature; all six joints were inputs of the
plan, the hinges' bounded at zero.

Here the control period is the run's factor f times the loop's step (f 4: 8 ms, 125 Hz, the
lab's simulation; the real rig ran at 120 Hz).
"""

from __future__ import annotations

import math

import numpy as np

from .controller import SolveStats
from .preplan import Preplan, PreplanSettings
from .problem import N_ARM, CostWeights, ProblemSettings

LAB_HOLD_WEIGHTS = CostWeights(
    tip=1e3, terminal_tip=1e3, upright=0.0, yaw=0.0, terminal_upright=0.0,
    arm_posture=0.1, pendulum_posture=0.1, arm_velocity=0.1, pendulum_velocity=0.1,
    terminal_posture=0.1, terminal_velocity=0.1, control=1e-3, joint_limits=1e6,
)  # fmt: skip
"""The lab's LQR plan weights for a hold (``lqr_tracker.cpp``; control 1e-3 per the report)."""

LAB_TRACKING_WEIGHTS = CostWeights(
    **{**LAB_HOLD_WEIGHTS.__dict__, "arm_posture": 5.0, "pendulum_posture": 5.0,
       "arm_velocity": 5.0, "pendulum_velocity": 5.0, "terminal_posture": 5.0,
       "terminal_velocity": 5.0, "control": 3e-2},
)  # fmt: skip
"""The eight's: the rest posture raised 0.1 -> 5 and the control penalty to 3e-2."""

LAB_PLAN_ITERATIONS = 1000
"""Box-FDDP iterations of the plan at most (the lab allowed 5000; it converges far sooner)."""


def lab_plan_formulation(setpoint: bool, period: float) -> tuple[PreplanSettings, ProblemSettings]:
    """The lab's plan: one Euler node per control period, its weights, all six joints inputs.

    Args:
        setpoint: A hold or setpoint (else a path: the eight's weights).
        period: The control period [s] (one node each).
    """
    plan = PreplanSettings(node_dt=period, velocity_penalty=0.0, crop_step=None,
                           max_iterations=LAB_PLAN_ITERATIONS, rollout_start=True)  # fmt: skip
    problem = ProblemSettings(actuation="full", joint_barrier="quadratic", limit_margin=0.1,
                              control_reference="zero",
                              weights=LAB_HOLD_WEIGHTS if setpoint else LAB_TRACKING_WEIGHTS)
    return plan, problem


class LabLqrController:
    """The lab's time-varying LQR (built once; :meth:`reset`, :meth:`step`).

    Args:
        plan: The plan (one node per control period).
        period_steps: Loop steps per control period (the run's factor f).
        sim_dt: The loop's step [s].
        torque_limits: The actuators' limits [N m].
    """

    def __init__(self, plan: Preplan, period_steps: int, sim_dt: float,
                 torque_limits: np.ndarray) -> None:  # fmt: skip
        self.plan, self.period_steps = plan, int(period_steps)
        self.node_dt = self.period_steps * float(sim_dt)
        self._xs, self._us, self._K = plan.xs, plan.us, plan.K
        self._n = self._us.shape[0]
        self._limits = np.asarray(torque_limits, dtype=float)
        self._u = np.zeros(N_ARM)
        self._k = 0
        self.stats = SolveStats()  # no online solves: stays empty

    def reset(self, x0: np.ndarray) -> None:
        """Start again at the first tick."""
        self._k = 0
        self.stats = SolveStats()

    def step(self, x: np.ndarray, t: float) -> np.ndarray:
        """Arm torques at state ``x`` and time ``t`` [s]: a new one on each control tick."""
        if self._k % self.period_steps == 0:
            n = min(max(int(math.floor(t / self.node_dt + 1e-9)), 0), self._n - 1)
            u = self._us[n] - self._K[n] @ (x - self._xs[n])
            np.clip(u[:N_ARM], -self._limits, self._limits, out=self._u)
        self._k += 1
        return self._u
