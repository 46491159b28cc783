"""``pacro/WamPendulum-v0``: the WAM balancing its pendulum as a Gymnasium environment.

The plant side is :class:`pacro.rig.ClosedLoop`, the one ``pacro run-*`` steps: the same
models, sensing (encoders, motion capture, estimator), actuator delay and pushes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..control import RunConfig, build_models, resolved_plant
from ..exceptions import ParameterError
from ..models import ModelOptions, get_configuration, load_mujoco
from ..rig import ClosedLoop, Disturbances, PlantSettings, SensingSettings, get_preset
from ..runs import FALL_ANGLE_DEG, pendulum_angle_deg
from ..tasks import SetpointTask, Task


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
    The plant is :class:`~pacro.rig.ClosedLoop`, as in ``pacro run-*``: with a ``rig``
    preset or ``sensing`` settings the agent sees what the sensing chain reads (encoders,
    motion capture, the estimator), torques act through the actuator's delay, scale and bias,
    and pushes act. Observation: joint positions (4 arm + 2 pendulum hinges) [rad], joint
    velocities [rad/s], as read, and the tip error (tip - target) [m], the tip from MuJoCo
    when the sensing is exact, else from the read joints by the planner's kinematics: 15
    numbers. Reward: minus the weighted true tip error, tilt and torque
    (:class:`RewardWeights`). Terminated when the pendulum falls (tilt above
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
        rig: A rig preset (:data:`pacro.rig.RIG_PRESETS`, e.g. ``"lab"``), applied under the
            settings given beside it, as ``--rig`` is.
        model: Model options of planner and plant.
        plant: The plant's mismatch.
        sensing: What the agent reads (default: the exact state).
        disturbances: Actuation delay and pushes.
        **model_overrides: Fields of :class:`~pacro.models.WamParams` to replace.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, task: Task | None = None, configuration: str = "rotated",
                 preset: str = "default", duration: float = 6.0,
                 fall_angle_deg: float = FALL_ANGLE_DEG, init_noise: float = 0.0,
                 frame_skip: int = 1, reward: RewardWeights | None = None,
                 render_mode: str | None = None, width: int = 640, height: int = 480,
                 camera: str | None = "front", rig: str | None = None,
                 model: ModelOptions | None = None, plant: PlantSettings | None = None,
                 sensing: SensingSettings | None = None,
                 disturbances: Disturbances | None = None,
                 **model_overrides: Any) -> None:  # fmt: skip
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ParameterError("render_mode", render_mode, "None or 'rgb_array'")
        if not (isinstance(frame_skip, int) and frame_skip >= 1):
            raise ParameterError("frame_skip", frame_skip, "an integer >= 1")
        if not (is_finite(init_noise) and init_noise >= 0):
            raise ParameterError("init_noise", init_noise, "a finite number >= 0 [rad]")
        if not (is_finite(duration) and duration > 0):
            raise ParameterError("duration", duration, "a finite number > 0 [s]")
        self.task = task or SetpointTask("x", 0.1, -1)
        given = {"model": model, "plant": plant, "sensing": sensing,
                 "disturbances": disturbances}  # fmt: skip
        config = RunConfig(configuration=configuration, preset=preset, duration=duration,
                           fall_angle_deg=fall_angle_deg,
                           **{k: v for k, v in given.items() if v is not None})  # fmt: skip
        if rig is not None:  # the preset under the settings given beside it
            keep = frozenset((g, f.name) for g, v in given.items() if v is not None
                             for f in dataclasses.fields(v))  # fmt: skip
            config = get_preset(rig).apply(config, keep)
        # The plant's arm drawn once (an uncertain plant), as pacro run-* records it.
        config = dataclasses.replace(config, plant=resolved_plant(config))
        self.config = config
        """The run configuration this environment is (controller fields unused)."""
        self.configuration, self.preset, self.duration = configuration, preset, duration
        self.fall_angle_deg, self.init_noise = fall_angle_deg, init_noise
        self.frame_skip = frame_skip
        self.reward_weights = reward or RewardWeights()
        self.render_mode, self.width, self.height, self.camera = render_mode, width, height, camera
        self.model_overrides = model_overrides
        conf = get_configuration(configuration)
        self.params, self.plant_params, self.pin_model, self.model = build_models(
            config, **model_overrides)  # fmt: skip
        self.q0 = np.array(conf.q, dtype=float)
        self.dt_sim = float(self.model.opt.timestep)
        self.dt = self.dt_sim * frame_skip
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.q0
        mujoco.mj_forward(self.model, data)
        tip0 = data.site_xpos[self.model.site("pendulum_tip").id].copy()
        target = self.task.build(tip0, duration, self.dt_sim)
        self.target = target.p
        self.max_steps = (target.t.size - 1) // frame_skip
        self.loop = ClosedLoop(self.model, self.max_steps * frame_skip, config.plant,
                               config.sensing, config.disturbances, self.pin_model,
                               fall_angle_deg)  # fmt: skip
        self._exact = config.sensing.exact
        self._pin_data = self.pin_model.createData()
        self._tip_frame = self.pin_model.getFrameId("pendulum_tip")
        self.limits = np.asarray(self.params.torque_limits, dtype=float)
        self.action_space = gym.spaces.Box(-self.limits, self.limits, dtype=np.float64)
        n = self.model.nq + self.model.nv + 3
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)
        self._step = 0
        self._x0 = np.zeros(self.model.nq + self.model.nv)
        self._seen = np.zeros(self.model.nq + self.model.nv)
        self._renderer = None
        self._scene = None
        self._scene_data = None

    @property
    def data(self) -> mujoco.MjData:
        """The plant's MuJoCo data."""
        return self.loop.data

    # -- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start at the configuration (perturbed by ``init_noise``), at rest."""
        super().reset(seed=seed)
        q = self.q0.copy()
        if self.init_noise > 0:
            q += self.np_random.uniform(-self.init_noise, self.init_noise, q.shape)
        seen = self.loop.reset(q)
        self._x0[:] = self.loop.x
        self._seen[:] = self.loop.x if seen is None else seen
        self._step = 0
        return self._observation(), self._info()

    def step(self, action):
        """Apply the torques for ``frame_skip`` MuJoCo steps."""
        u = np.clip(np.asarray(action, dtype=float), -self.limits, self.limits)
        for _ in range(self.frame_skip):
            seen = self.loop.step(u)
            if seen is None:
                break
            self._seen[:] = seen
        self._step += 1
        loop = self.loop
        tilt = self.tilt_deg()
        unstable = loop.unstable or not np.all(np.isfinite(loop.x))
        terminated = bool(unstable or loop.fell or tilt > self.fall_angle_deg)
        truncated = bool(not terminated and (loop.ended or self._step >= self.max_steps))
        obs = self._observation()
        w = self.reward_weights
        error = loop.tip - self._target_now()
        error = error if np.all(np.isfinite(error)) else np.full(3, np.inf)
        reward = -(w.position * float(error @ error) + w.tilt * math.radians(tilt) ** 2
                   + w.torque * float(np.sum((u / self.limits) ** 2)))  # fmt: skip
        info = {**self._info(), "tau": loop.sent.copy()}
        if terminated:
            info["reason"] = "simulation unstable" if unstable else "pendulum fell"
            info["detail"] = loop.reason or f"tilt {tilt:.1f} deg at t = {loop.time:.3f} s"
        return obs, (reward if math.isfinite(reward) else -1e9), terminated, truncated, info

    def render(self):
        """The scene as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._scene = load_mujoco(self.plant_params, scene=True)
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
        return self.loop.time

    @property
    def initial_state(self) -> np.ndarray:
        """The episode's known initial state ``(q, v)`` at rest (what a controller starts at)."""
        return self._x0.copy()

    def state(self) -> np.ndarray:
        """MuJoCo's (q, v), the truth."""
        return self.loop.x.copy()

    def tilt_deg(self) -> float:
        """Pendulum tilt from world z [deg] (MuJoCo's sites when the state was last read)."""
        return float(pendulum_angle_deg(self.loop.pivot, self.loop.tip)[0])

    def _target_now(self) -> np.ndarray:
        k = min(self._step * self.frame_skip, self.target.shape[0] - 1)
        return self.target[k]

    def _observation(self) -> np.ndarray:
        if self._exact:
            tip = self.loop.tip
        else:  # the tip where the read joints put it (the agent does not see MuJoCo)
            pin.framesForwardKinematics(self.pin_model, self._pin_data,
                                        self._seen[: self.model.nq])  # fmt: skip
            tip = self._pin_data.oMf[self._tip_frame].translation
        return np.concatenate([self._seen, tip - self._target_now()])

    def _info(self) -> dict:
        return {"t": self.time, "tip": self.loop.tip.copy(),
                "target": self._target_now().copy(), "tilt_deg": self.tilt_deg()}  # fmt: skip
