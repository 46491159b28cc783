"""The plant as it differs from the planner: model mismatch, sensors, actuation and pushes.

All default to the perfect twin of the planner (the report's setting). The plant's MuJoCo model
is generated from :meth:`PlantSettings.apply`; the planner keeps its own parameters, so a
mismatch is a difference between two parameter sets, never a branch inside the controller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from ..models import ModelOptions, WamParams
from ..models.options import check_friction_name

PUSH_BODIES: tuple[str, ...] = ("tip", "forearm")
ESTIMATORS: tuple[str, ...] = ("ekf", "luenberger", "none")
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _finite(name: str, value: float, low: float | None = None, strict: bool = False) -> None:
    ok = is_finite(value) and (low is None or (value > low if strict else value >= low))
    if not ok:
        bound = "" if low is None else f" {'>' if strict else '>='} {low}"
        raise ParameterError(name, value, f"a finite number{bound}")


@dataclass(frozen=True)
class PlantSettings:
    """How the simulated robot differs from the planner's model (``None``: the same).

    Attributes:
        pendulum_mass: The plant's pendulum mass [kg].
        pendulum_length: The plant's pendulum length [m].
        friction: ``"none"``, ``"identified"`` (MuJoCo damping and frictionloss from the lab's
            identification) or a ``*.json`` of ``pacro identify`` (also its armature).
        armature: Rotor inertia on each arm joint of the plant [kg m^2].
        torque_scale: Applied torque = scale x commanded + bias [-].
        torque_bias: Torque offset on every arm joint [N m].
    """

    pendulum_mass: float | None = None  # [kg]
    pendulum_length: float | None = None  # [m]
    friction: str | None = None
    armature: float | None = None  # [kg m^2]
    torque_scale: float = 1.0  # [-]
    torque_bias: float = 0.0  # [N m]

    def __post_init__(self) -> None:
        for name in ("pendulum_mass", "pendulum_length"):
            value = getattr(self, name)
            if value is not None:
                _finite(name, value, 0.0, strict=True)
        if self.armature is not None:
            _finite("armature", self.armature, 0.0)
        check_friction_name(self.friction, "plant friction")
        _finite("torque_scale", self.torque_scale, 0.0, strict=True)
        _finite("torque_bias", self.torque_bias)

    @property
    def same_model(self) -> bool:
        """The plant's model is the planner's."""
        return all(v is None for v in (self.pendulum_mass, self.pendulum_length, self.friction,
                                       self.armature))  # fmt: skip

    @property
    def exact_actuation(self) -> bool:
        """Torques are applied as commanded."""
        return self.torque_scale == 1.0 and self.torque_bias == 0.0

    def apply(self, planner: WamParams) -> WamParams:
        """The plant's parameters: the planner's with this mismatch."""
        options = ModelOptions(pendulum_length=self.pendulum_length,
                               pendulum_mass=self.pendulum_mass, friction=self.friction,
                               armature=self.armature)  # fmt: skip
        return options.apply(planner)


@dataclass(frozen=True)
class SensingSettings:
    """What the controller sees instead of MuJoCo's state (defaults: the exact state).

    Attributes:
        joint_noise: Gaussian noise on every joint position reading [rad] (std).
        encoder_resolution: Joint positions are quantised to this step [rad] (0: none).
        velocity_filter_hz: Velocities estimated from the measured positions by finite
            differences and a first-order low-pass at this cutoff [Hz] (``None``: MuJoCo's).
        pendulum_rate_hz: The pendulum angles come from a motion-capture-like measurement at
            this rate [Hz], held in between; its velocities are differences of samples
            (``None``: every step).
        pendulum_latency_s: Age of the pendulum measurement [s].
        seed: Seed of the noise.
        markers: Motion capture of the pole with this many markers
            (:mod:`pacro.control.mocap`; ``None``: the hinge angles are read directly, held at
            ``pendulum_rate_hz``). With markers, ``pendulum_rate_hz`` (default 120) and
            ``pendulum_latency_s`` are the capture system's.
        marker_noise: Marker noise scale [m].
        marker_noise_law: ``uniform-direction`` (the lab's) or ``gaussian``.
        marker_dropout: Probability a marker is missing from a frame [-].
        estimator: ``ekf``, ``luenberger`` (the lab's) or ``none`` (``None``: ``ekf`` with
            markers, else ``none``).
        estimator_friction: Joint friction the EKF models (``none``, ``identified``: the lab's
            damping and smoothed Coulomb friction, or a ``pacro identify`` file: its damping
            and Coulomb friction; ``None``: none). The planner never models it.
        compensate_disturbance: What the estimator says acts on the arm beside the command
            (the EKF: its torque disturbance minus the friction it models) is subtracted from
            every command: integral action against friction or a torque bias. The lab's
            observer estimates no disturbance at LI = 0, so it changes nothing there.
    """

    joint_noise: float = 0.0  # [rad]
    encoder_resolution: float = 0.0  # [rad]
    velocity_filter_hz: float | None = None  # [Hz]
    pendulum_rate_hz: float | None = None  # [Hz]
    pendulum_latency_s: float = 0.0  # [s]
    seed: int = 0
    markers: int | None = None
    marker_noise: float = 0.0  # [m]
    marker_noise_law: str = "uniform-direction"
    marker_dropout: float = 0.0  # [-]
    estimator: str | None = None
    estimator_friction: str | None = None
    compensate_disturbance: bool = True

    def __post_init__(self) -> None:
        if self.estimator is not None and self.estimator not in ESTIMATORS:
            raise UnknownNameError("estimator", self.estimator, ESTIMATORS)
        check_friction_name(self.estimator_friction, "estimator friction")
        _finite("marker_noise", self.marker_noise, 0.0)
        if not (is_finite(self.marker_dropout) and 0 <= self.marker_dropout < 1):
            raise ParameterError("marker_dropout", self.marker_dropout, "in [0, 1)")
        if self.markers is not None:
            self.mocap()  # markers, noise law: validated where defined
            if self.estimator == "none":  # frames alone give no hinge velocities
                raise ParameterError("estimator", self.estimator,
                                     "ekf or luenberger with markers")  # fmt: skip
        _finite("joint_noise", self.joint_noise, 0.0)
        _finite("encoder_resolution", self.encoder_resolution, 0.0)
        _finite("pendulum_latency_s", self.pendulum_latency_s, 0.0)
        for name in ("velocity_filter_hz", "pendulum_rate_hz"):
            value = getattr(self, name)
            if value is not None:
                _finite(name, value, 0.0, strict=True)
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise ParameterError("seed", self.seed, "an integer >= 0")

    @property
    def exact(self) -> bool:
        """The controller sees MuJoCo's state (how an estimator would be used does not count)."""
        return replace(self, seed=0, estimator_friction=None,
                       compensate_disturbance=True) == SensingSettings()  # fmt: skip

    @property
    def resolved_estimator(self) -> str:
        """The estimator that runs: ``ekf`` whenever the pendulum comes from markers."""
        if self.estimator is not None:
            return self.estimator
        return "ekf" if self.markers is not None else "none"

    def mocap(self):
        """The motion-capture settings (markers given)."""
        from .mocap import MocapSettings

        return MocapSettings(rate_hz=self.pendulum_rate_hz or 120.0,
                             latency_s=self.pendulum_latency_s, markers=self.markers or 4,
                             noise_m=self.marker_noise, noise_law=self.marker_noise_law,
                             dropout=self.marker_dropout, seed=self.seed + 1)  # fmt: skip


@dataclass(frozen=True)
class Push:
    """An impulse on the robot: a constant force over ``duration`` seconds.

    Attributes:
        time: Start [s].
        impulse: Force x duration [N s].
        axis: World direction ``x``, ``y``, ``z`` (``-x`` ...).
        body: ``"tip"`` (at the pendulum tip) or ``"forearm"`` (at its centre of mass).
        duration: How long the force acts [s].
    """

    time: float  # [s]
    impulse: float  # [N s]
    axis: str = "x"
    body: str = "tip"
    duration: float = 0.01  # [s]

    def __post_init__(self) -> None:
        _finite("push time", self.time, 0.0)
        _finite("push impulse", self.impulse)
        _finite("push duration", self.duration, 0.0, strict=True)
        if self.axis.lstrip("+-") not in _AXES:
            raise UnknownNameError("push axis", self.axis, ("x", "y", "z", "-x", "-y", "-z"))
        if self.body not in PUSH_BODIES:
            raise UnknownNameError("push body", self.body, PUSH_BODIES)

    @property
    def direction(self) -> np.ndarray:
        """Unit vector of the force."""
        sign = -1.0 if self.axis.startswith("-") else 1.0
        return sign * np.array(_AXES[self.axis.lstrip("+-")])


@dataclass(frozen=True)
class Disturbances:
    """Delay and pushes.

    Attributes:
        delay_steps: Torques are applied this many simulation steps after they are computed
            (the first command is held until then).
        pushes: Impulses during the run.
    """

    delay_steps: int = 0
    pushes: tuple[Push, ...] = ()

    def __post_init__(self) -> None:
        if not (isinstance(self.delay_steps, int) and self.delay_steps >= 0):
            raise ParameterError("delay_steps", self.delay_steps, "an integer >= 0")


class Sensor:
    """Turns MuJoCo's state into what the controller reads (built once; reuses its arrays).

    Args:
        settings: Noise, filters, pendulum measurement.
        nq: Joint count (the last two are the pendulum hinges).
        dt: Simulation step [s].
    """

    def __init__(self, settings: SensingSettings, nq: int, dt: float) -> None:
        self.s = settings
        self.nq, self.dt = nq, dt
        self.pend = slice(nq - 2, nq)
        self._out = np.zeros(2 * nq)
        self._q_prev = np.zeros(nq)
        self._v_filt = np.zeros(nq)
        self._alpha = (1.0 if settings.velocity_filter_hz is None else
                       dt / (dt + 1.0 / (2 * math.pi * settings.velocity_filter_hz)))  # fmt: skip
        rate = settings.pendulum_rate_hz
        self._period = 1 if rate is None else max(1, int(round(1.0 / (rate * dt))))
        self._lag = int(round(settings.pendulum_latency_s / dt))
        # ring buffer of the true hinge (q, v) of the last lag + 1 steps
        self._history = np.zeros((self._lag + 1, 4))
        self._raw = np.zeros(nq)
        self._pend_q = np.zeros(2)
        self._pend_v = np.zeros(2)
        self._rng = np.random.default_rng(settings.seed)

    def reset(self, x0: np.ndarray) -> None:
        """Start at rest at ``x0``."""
        self._rng = np.random.default_rng(self.s.seed)
        self._q_prev[:] = x0[: self.nq]
        self._v_filt[:] = 0.0
        self._history[:] = 0.0
        self._pend_q[:] = x0[self.pend]
        self._pend_v[:] = 0.0

    def measure(self, x: np.ndarray, k: int) -> np.ndarray:
        """The measured state at step ``k`` (the returned array is reused)."""
        nq, s, out = self.nq, self.s, self._out
        q, v = out[:nq], out[nq:]
        q[:] = x[:nq]
        v[:] = x[nq:]
        if s.joint_noise > 0:
            q += self._rng.normal(0.0, s.joint_noise, nq)
        if s.encoder_resolution > 0:
            np.round(q / s.encoder_resolution, out=q)
            q *= s.encoder_resolution
        if s.velocity_filter_hz is not None:
            raw = self._raw
            if k > 0:
                np.subtract(q, self._q_prev, out=raw)
                raw /= self.dt
            else:
                raw[:] = 0.0
            self._v_filt += self._alpha * (raw - self._v_filt)
            self._q_prev[:] = q
            v[:] = self._v_filt
        if s.pendulum_rate_hz is not None or self._lag > 0:
            slot = k % self._history.shape[0]
            self._history[slot, :2] = x[self.pend]
            self._history[slot, 2:] = x[nq:][self.pend]
            if k % self._period == 0:
                # the sample of `lag` steps ago (of step 0 until then)
                oldest = self._history[max(0, k - self._lag) % self._history.shape[0]]
                old_q, old_v = oldest[:2], oldest[2:]
                if s.pendulum_rate_hz is not None and k > 0:
                    self._pend_v[:] = (old_q - self._pend_q) / (self._period * self.dt)
                else:
                    self._pend_v[:] = old_v
                self._pend_q[:] = old_q
            q[self.pend] = self._pend_q
            v[self.pend] = self._pend_v
        return out


class Actuator:
    """Commanded -> applied torques: delay, then scale and bias (built once)."""

    def __init__(self, plant: PlantSettings, delay_steps: int, nu: int) -> None:
        self.scale, self.bias = plant.torque_scale, plant.torque_bias
        self.exact = plant.exact_actuation
        self.delay = delay_steps
        self._queue = np.zeros((delay_steps + 1, nu))  # ring buffer of the last commands
        self._k = 0
        self._out = np.zeros(nu)
        self._cmd = self._out

    def reset(self) -> None:
        """Forget queued commands."""
        self._k = 0

    @property
    def commanded(self) -> np.ndarray:
        """The command acting now: after the delay, before scale and bias (what was sent)."""
        return self._cmd

    def apply(self, u: np.ndarray) -> np.ndarray:
        """The torque applied now, given the command computed now (array reused)."""
        if self.delay:
            n = self._queue.shape[0]
            if self._k == 0:  # hold the first command until the delayed ones arrive
                self._queue[:] = u
            self._queue[self._k % n] = u
            u = self._queue[(self._k - self.delay) % n] if self._k >= self.delay else \
                self._queue[0]  # fmt: skip
            self._k += 1
        self._cmd = u
        if self.exact:
            self._out[:] = u
        else:
            np.multiply(u, self.scale, out=self._out)
            self._out += self.bias
        return self._out
