"""pacro's MPC as a policy of the Gymnasium environment: the baseline for learning methods."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..control import MpcSettings, RunConfig, prepare, tracking_errors
from .wam import WamPendulumEnv


class MpcPolicy:
    """pacro's controller (MPC or PMPC) acting through :class:`WamPendulumEnv`.

    Built once for an environment (the plan, for PMPC, is made here); call :meth:`reset`
    with the first observation, then the policy with each observation and the time.

    Args:
        env: The environment (its task, configuration, preset and model).
        controller: ``"pmpc"`` or ``"mpc"``.
        mpc: Receding-horizon settings (default: H = 20, f = 4, fast strategy).
    """

    def __init__(self, env: WamPendulumEnv, controller: str = "pmpc",
                 mpc: MpcSettings | None = None) -> None:  # fmt: skip
        if env.frame_skip != 1:
            raise ValueError("MpcPolicy steps at the simulation rate: use frame_skip=1")
        config = RunConfig(configuration=env.configuration, preset=env.preset,
                           controller=controller, mpc=mpc or MpcSettings(),
                           duration=env.duration, fall_angle_deg=env.fall_angle_deg)  # fmt: skip
        self.prepared = prepare(env.task, config, **env.model_overrides)
        self.controller = self.prepared.controller
        self._nx = env.model.nq + env.model.nv

    def reset(self, observation: np.ndarray) -> None:
        """Warm up the controller at the first state."""
        self.controller.reset(np.asarray(observation[: self._nx], dtype=float))

    def __call__(self, observation: np.ndarray, t: float) -> np.ndarray:
        """Arm torques for this observation at time ``t`` [s]."""
        return self.controller.step(np.asarray(observation[: self._nx], dtype=float), t).copy()


@dataclass(frozen=True)
class Episode:
    """What an episode recorded, one row per step (the states before each action).

    Attributes:
        tip: Tip positions [m].
        target: Targets [m].
        tilt_deg: Pendulum tilts [deg].
        reward: Rewards.
        terminated: The pendulum fell or the simulation became unstable.
        position_error_m: The report's tip error (setpoints: last 0.6 s) [m].
        angle_error_deg: The report's angle error [deg].
    """

    tip: np.ndarray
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
    tips, targets, tilts, rewards = [], [], [], []
    terminated = truncated = False
    while not (terminated or truncated):
        tips.append(info["tip"])
        targets.append(info["target"])
        tilts.append(info["tilt_deg"])
        obs, reward, terminated, truncated, info = env.step(policy(obs, info["t"]))
        rewards.append(reward)
    tip, target, tilt = np.array(tips), np.array(targets), np.array(tilts)
    pos, ang, _ = tracking_errors(tip, target, tilt, env.task.kind)
    return Episode(tip, target, tilt, np.array(rewards), terminated, pos, ang)
