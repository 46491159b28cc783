"""``pacro/WamPendulum-v0``: the WAM balancing its pendulum as a Gymnasium environment."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from .._numbers import is_finite
from ..control import SetpointTask, Task
from ..control.simulation import FALL_ANGLE_DEG, pendulum_angle_deg, route_mujoco_warnings
from ..exceptions import ParameterError
from ..models import get_configuration, load_mujoco, preset_params


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the report's costs in the reward (minus the weighted sum, per step).

    Attributes:
        position: On the squared tip error [1/m^2].
        tilt: On the squared pendulum tilt [1/rad^2].
        torque: On the squared torques, each over its limit [-].
    """

    position: float = 100.0  # [1/m^2]
    tilt: float = 10.0  # [1/rad^2]
    torque: float = 1e-3  # [-]

    def __post_init__(self) -> None:
        for name in ("position", "tilt", "torque"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")


class WamPendulumEnv(gym.Env):
    """The closed loop of ``pacro run-*`` with the controller replaced by an agent.

    One step is one MuJoCo step (2 ms) times ``frame_skip``, the action (4 arm torques) held.
    Observation: joint positions (4 arm + 2 pendulum hinges) [rad], joint velocities [rad/s]
    and the tip error (tip - target) [m]: 15 numbers. Reward: minus the weighted tip error,
    tilt and torque (:class:`RewardWeights`). Terminated when the pendulum falls (tilt above
    ``fall_angle_deg``) or the simulation becomes unstable; truncated at the task's end.

    Args:
        task: What the tip should do (default: the report's setpoint (x, 0.1, -1)).
        configuration: Named initial configuration.
        preset: Model preset.
        duration: Episode length [s].
        fall_angle_deg: Tilt that ends an episode [deg].
        init_noise: Initial joint positions are perturbed by U(-n, n) [rad] at each reset.
        frame_skip: MuJoCo steps per environment step.
        reward: Reward weights.
        render_mode: ``None`` or ``"rgb_array"``.
        width: Rendered image width [px].
        height: Rendered image height [px].
        camera: Named camera of the scene (``None``: the free camera).
        **model_overrides: Fields of :class:`~pacro.models.WamParams` to replace.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, task: Task | None = None, configuration: str = "rotated",
                 preset: str = "default", duration: float = 6.0,
                 fall_angle_deg: float = FALL_ANGLE_DEG, init_noise: float = 0.0,
                 frame_skip: int = 1, reward: RewardWeights | None = None,
                 render_mode: str | None = None, width: int = 640, height: int = 480,
                 camera: str | None = "front", **model_overrides: Any) -> None:  # fmt: skip
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ParameterError("render_mode", render_mode, "None or 'rgb_array'")
        if not (isinstance(frame_skip, int) and frame_skip >= 1):
            raise ParameterError("frame_skip", frame_skip, "an integer >= 1")
        if not (is_finite(init_noise) and init_noise >= 0):
            raise ParameterError("init_noise", init_noise, "a finite number >= 0 [rad]")
        if not (is_finite(duration) and duration > 0):
            raise ParameterError("duration", duration, "a finite number > 0 [s]")
        route_mujoco_warnings()
        self.task = task or SetpointTask("x", 0.1, -1)
        self.configuration, self.preset, self.duration = configuration, preset, duration
        self.fall_angle_deg, self.init_noise = fall_angle_deg, init_noise
        self.frame_skip = frame_skip
        self.reward_weights = reward or RewardWeights()
        self.render_mode, self.width, self.height, self.camera = render_mode, width, height, camera
        self.model_overrides = model_overrides
        conf = get_configuration(configuration)
        self.params = preset_params(preset, conf.mount, **model_overrides)
        self.model = load_mujoco(self.params)
        self.data = mujoco.MjData(self.model)
        self.q0 = np.array(conf.q, dtype=float)
        self._tip = self.model.site("pendulum_tip").id
        self._pivot = self.model.site("pendulum_base").id
        self.dt_sim = float(self.model.opt.timestep)
        self.dt = self.dt_sim * frame_skip
        self.data.qpos[:] = self.q0
        mujoco.mj_forward(self.model, self.data)
        target = self.task.build(self.data.site_xpos[self._tip].copy(), duration, self.dt_sim)
        self.target = target.p
        self.max_steps = (target.t.size - 1) // frame_skip
        self.limits = np.asarray(self.params.torque_limits, dtype=float)
        self.action_space = gym.spaces.Box(-self.limits, self.limits, dtype=np.float64)
        n = self.model.nq + self.model.nv + 3
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)
        self._step = 0
        self._renderer = None
        self._scene = None
        self._scene_data = None

    # -- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start at the configuration (perturbed by ``init_noise``), at rest."""
        super().reset(seed=seed)
        mujoco.mj_resetData(self.model, self.data)
        q = self.q0.copy()
        if self.init_noise > 0:
            q += self.np_random.uniform(-self.init_noise, self.init_noise, q.shape)
        self.data.qpos[:] = q
        mujoco.mj_forward(self.model, self.data)
        self._step = 0
        return self._observation(), self._info()

    def step(self, action):
        """Apply the torques for ``frame_skip`` MuJoCo steps."""
        u = np.clip(np.asarray(action, dtype=float), -self.limits, self.limits)
        self.data.ctrl[:] = u
        for _ in range(self.frame_skip):
            mujoco.mj_step(self.model, self.data)
        self._step += 1
        obs = self._observation()
        tilt = self.tilt_deg()
        unstable = (not np.all(np.isfinite(obs))
                    or self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0)  # fmt: skip
        terminated = bool(unstable or tilt > self.fall_angle_deg)
        truncated = bool(not terminated and self._step >= self.max_steps)
        w = self.reward_weights
        error = obs[-3:] if np.all(np.isfinite(obs)) else np.full(3, np.inf)
        reward = -(w.position * float(error @ error) + w.tilt * math.radians(tilt) ** 2
                   + w.torque * float(np.sum((u / self.limits) ** 2)))  # fmt: skip
        info = self._info()
        if terminated:
            info["reason"] = "simulation unstable" if unstable else "pendulum fell"
        return obs, (reward if math.isfinite(reward) else -1e9), terminated, truncated, info

    def render(self):
        """The scene as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._scene = load_mujoco(self.params, scene=True)
            self._scene_data = mujoco.MjData(self._scene)
            self._renderer = mujoco.Renderer(self._scene, self.height, self.width)
        self._scene_data.qpos[:] = self.data.qpos
        mujoco.mj_forward(self._scene, self._scene_data)
        self._renderer.update_scene(self._scene_data, camera=self.camera or -1)
        return self._renderer.render()

    def close(self) -> None:
        """Free the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # -- helpers ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    def state(self) -> np.ndarray:
        """(q, v) as the controllers take it."""
        return np.concatenate([self.data.qpos, self.data.qvel])

    def tilt_deg(self) -> float:
        """Pendulum tilt from world z [deg]."""
        return float(pendulum_angle_deg(self.data.site_xpos[self._pivot],
                                        self.data.site_xpos[self._tip])[0])  # fmt: skip

    def _target_now(self) -> np.ndarray:
        k = min(self._step * self.frame_skip, self.target.shape[0] - 1)
        return self.target[k]

    def _observation(self) -> np.ndarray:
        tip = self.data.site_xpos[self._tip]
        return np.concatenate([self.data.qpos, self.data.qvel, tip - self._target_now()])

    def _info(self) -> dict:
        return {"t": self.time, "tip": self.data.site_xpos[self._tip].copy(),
                "target": self._target_now().copy(), "tilt_deg": self.tilt_deg()}  # fmt: skip
