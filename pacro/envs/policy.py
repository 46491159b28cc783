"""pacro's MPC as a policy of the Gymnasium environment: the baseline for learning methods."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..control import MpcSettings, prepare, tracking_errors
from .wam import WamPendulumEnv


class MpcPolicy:
    """pacro's controller (PMPC, MPC or the LQR) acting through :class:`WamPendulumEnv`.

    Built once for an environment (the plan, for PMPC, is made here); call :meth:`reset`
    with the first observation, then the policy with each observation and the time.

    Args:
        env: The environment (its task and run configuration: models, plant, sensing).
        controller: A name of :data:`pacro.control.CONTROLLERS` (``"pmpc"``, ``"mpc"``,
            ``"lqr"``).
        mpc: Receding-horizon settings (default: the environment's: H = 20, f = 4, fast
            strategy, and a rig preset's computation delay).
    """

    def __init__(self, env: WamPendulumEnv, controller: str = "pmpc",
                 mpc: MpcSettings | None = None) -> None:  # fmt: skip
        if env.frame_skip != 1:
            raise ValueError("MpcPolicy steps at the simulation rate: use frame_skip=1")
        config = replace(env.config, controller=controller, mpc=mpc or env.config.mpc)
        self.prepared = prepare(env.task, config, **env.model_overrides)
        self.env = env
        self.controller = self.prepared.controller
        self._nx = env.model.nq + env.model.nv
        # As in pacro run-*: an online controller solves with the rotor inertia the rig's
        # estimator learns.
        observer = env.loop.observer
        self._armature = observer.filter.armature if observer is not None else np.zeros(0)
        self._adapt = getattr(self.controller, "adapt_inertia", None) \
            if self._armature.size else None  # fmt: skip

    def reset(self, observation: np.ndarray) -> None:
        """Warm up the controller at the episode's known initial state, as ``pacro run-*`` does.

        That is the environment's state at rest at the reset (``observation`` is what the
        sensing read then, which under a rig already holds the first readings' noise).
        """
        self.controller.reset(self.env.initial_state)

    def __call__(self, observation: np.ndarray, t: float) -> np.ndarray:
        """Arm torques for this observation at time ``t`` [s]."""
        if self._adapt is not None:
            self._adapt(self._armature)
        return self.controller.step(np.asarray(observation[: self._nx], dtype=float), t).copy()


@dataclass(frozen=True)
class Episode:
    """What an episode recorded, one row per step (the states before each action).

    Attributes:
        tip: Tip positions [m] (MuJoCo's).
        action: The policy's torques at each step [N m].
        tau: The torques the loop sent to the actuators at each step: the action after the
            rig's disturbance compensation [N m] (a run's ``tau``).
        target: Targets [m].
        tilt_deg: Pendulum tilts [deg].
        reward: Rewards.
        terminated: The pendulum fell or the simulation became unstable.
        position_error_m: The report's tip error (setpoints: last 0.6 s) [m].
        angle_error_deg: The report's angle error [deg].
    """

    tip: np.ndarray
    action: np.ndarray
    tau: np.ndarray
    target: np.ndarray
    tilt_deg: np.ndarray
    reward: np.ndarray
    terminated: bool
    position_error_m: float
    angle_error_deg: float


def run_episode(env: WamPendulumEnv, policy, seed: int | None = None) -> Episode:
    """Run one episode of ``policy(observation, t)`` (``policy.reset(obs)`` if it has one)."""
    obs, info = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        policy.reset(obs)
    tips, targets, tilts, rewards, actions, taus = [], [], [], [], [], []
    terminated = truncated = False
    while not (terminated or truncated):
        tips.append(info["tip"])
        targets.append(info["target"])
        tilts.append(info["tilt_deg"])
        action = policy(obs, info["t"])
        actions.append(np.array(action, dtype=float))
        obs, reward, terminated, truncated, info = env.step(action)
        taus.append(info["tau"])
        rewards.append(reward)
    tip, target, tilt = np.array(tips), np.array(targets), np.array(tilts)
    pos, ang, _ = tracking_errors(tip, target, tilt, env.task.kind)
    return Episode(tip, np.array(actions), np.array(taus), target, tilt, np.array(rewards),
                   terminated, pos, ang)
