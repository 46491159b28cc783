"""The plant as it differs from the planner, and what the controller sees of it.

All default to the perfect twin of the planner (the report's setting). The plant's MuJoCo model
is generated from :meth:`PlantSettings.apply`; the planner keeps its own parameters, so a
mismatch is a difference between two parameter sets, never a branch inside the controller.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from .._numbers import is_finite
from .._vocabulary import option
from ..estimation import ESTIMATORS
from ..exceptions import ParameterError, UnknownNameError
from ..models import ModelOptions, WamParams
from ..models.options import check_friction_name
from .mocap import NOISE_LAWS, MocapSettings
from .uncertainty import (
    NO_UNCERTAINTY,
    PlantSample,
    check_uncertainty_name,
    get_uncertainty,
    uncertainty_choices,
)

NO_ESTIMATOR = "none"
"""The estimator choice that reads the state without one."""


def estimator_choices() -> tuple[str, ...]:
    """The registered estimators and ``none``, as the command line offers them."""
    return (*ESTIMATORS, NO_ESTIMATOR)



def _finite(name: str, value: float, low: float | None = None, strict: bool = False) -> None:
    ok = is_finite(value) and (low is None or (value > low if strict else value >= low))
    if not ok:
        bound = "" if low is None else f" {'>' if strict else '>='} {low}"
        raise ParameterError(name, value, f"a finite number{bound}")


@dataclass(frozen=True)
class PlantSettings:
    """How the simulated robot differs from the planner's model (``None``: the same).

    ``friction`` is ``none``, ``identified`` (MuJoCo damping and frictionloss from the lab's
    identification) or a ``*.json`` of ``pacro identify`` (also its armature).
    ``uncertainty`` makes the plant one arm drawn from what is known of the real one
    (:mod:`pacro.rig.uncertainty`: ``lab``, or a ``pacro identify`` file's 95 % intervals
    with the same stated ranges), per ``sample_seed`` (default: the sensors' seed, so every
    seed is another arm); :meth:`resolved` draws it into ``sample``, which the record keeps.
    The fields given beside it win over the draw. The entries below are also the run
    commands' ``--help``.

    Attributes:
        pendulum_mass: Plant only: pendulum mass [kg].
        pendulum_length: Plant only: pendulum length [m].
        friction: Plant only: none, identified or a pacro identify file (friction and
            armature).
        armature: Plant only: rotor inertia per arm joint [kg m^2].
        armature_scale: Plant only: the plant's rotor inertia (drawn, from a file or
            given) times this [-].
        torque_scale: Applied torque = scale x commanded + bias.
        torque_bias: Torque offset on every arm joint [N m].
        uncertainty: Plant only: one arm drawn per seed from what is known of the real one:
            none, lab (the identified intervals and stated ranges) or a pacro identify file.
        sample_seed: Plant only: seed of that draw (default: --noise-seed).
        sample: The drawn arm (resolved from ``uncertainty``; not an option).
    """

    pendulum_mass: float | None = field(default=None, metadata=option(
        name="plant_pendulum_mass"))  # [kg]
    pendulum_length: float | None = field(default=None, metadata=option(
        name="plant_pendulum_length"))  # [m]
    friction: str | None = field(default=None, metadata=option(
        name="plant_friction", metavar="NAME|PARAMS.json"))
    armature: float | None = field(default=None, metadata=option(
        name="plant_armature"))  # [kg m^2]
    armature_scale: float | None = field(default=None, metadata=option(
        name="plant_armature_scale", low=0))  # [-]
    torque_scale: float = 1.0  # [-]
    torque_bias: float = 0.0  # [N m]
    uncertainty: str | None = field(default=None, metadata=option(
        name="plant_uncertainty", metavar="|".join(uncertainty_choices()) + "|PARAMS.json"))
    sample_seed: int | None = field(default=None, metadata=option(
        name="plant_seed", low=0))
    sample: PlantSample | None = field(default=None, metadata=option(cli=False))

    def __post_init__(self) -> None:
        check_uncertainty_name(self.uncertainty)
        if self.sample_seed is not None and not (isinstance(self.sample_seed, int)
                                                 and self.sample_seed >= 0):  # fmt: skip
            raise ParameterError("sample_seed", self.sample_seed, "an integer >= 0")
        for name in ("pendulum_mass", "pendulum_length"):
            value = getattr(self, name)
            if value is not None:
                _finite(name, value, 0.0, strict=True)
        for name in ("armature", "armature_scale"):
            if getattr(self, name) is not None:
                _finite(name, getattr(self, name), 0.0)
        check_friction_name(self.friction, "plant friction")
        _finite("torque_scale", self.torque_scale, 0.0, strict=True)
        _finite("torque_bias", self.torque_bias)

    @property
    def sampled(self) -> bool:
        """The plant is drawn from an uncertainty."""
        return self.uncertainty not in (None, NO_UNCERTAINTY)

    def resolved(self, noise_seed: int, markers: int = 0) -> PlantSettings:
        """These settings with the arm drawn (``sample``), if an uncertainty asks for one.

        Args:
            noise_seed: The sensors' seed (the draw's when ``sample_seed`` is ``None``).
            markers: Marker sites on the plant's pendulum (each gets its offset).
        """
        if not self.sampled or self.sample is not None:
            return self
        seed = noise_seed if self.sample_seed is None else self.sample_seed
        return replace(self, sample=get_uncertainty(self.uncertainty).sample(seed, markers))

    @property
    def same_model(self) -> bool:
        """The plant's model is the planner's."""
        return self.sample is None and all(v is None for v in (
            self.pendulum_mass, self.pendulum_length, self.friction, self.armature,
            self.armature_scale))

    @property
    def torque_offsets(self) -> tuple[float, ...]:
        """Per arm joint, the torque added to the scaled command [N m] (bias minus offset)."""
        offset = self.sample.offset if self.sample is not None else (0.0,) * 4
        return tuple(self.torque_bias - o for o in offset)

    @property
    def exact_actuation(self) -> bool:
        """Torques are applied as commanded."""
        return self.torque_scale == 1.0 and all(b == 0.0 for b in self.torque_offsets)

    def apply(self, planner: WamParams) -> WamParams:
        """The plant's parameters: the planner's, then the draw, then the fields given."""
        params = planner
        s = self.sample
        if s is not None:
            pend = replace(planner.pendulum, mass=planner.pendulum.mass * s.pendulum_mass_scale)
            params = replace(planner, damping=tuple(s.damping), friction=tuple(s.coulomb),
                             armature=tuple(s.armature), pendulum=pend)  # fmt: skip
        options = ModelOptions(pendulum_length=self.pendulum_length,
                               pendulum_mass=self.pendulum_mass, friction=self.friction,
                               armature=self.armature)  # fmt: skip
        params = options.apply(params)
        if self.armature_scale is not None:
            params = replace(params, armature=tuple(self.armature_scale * a
                                                    for a in params.armature))  # fmt: skip
        return params


@dataclass(frozen=True)
class SensingSettings:
    """What the controller sees instead of MuJoCo's state (defaults: the exact state).

    Without an estimator the hinge angles are read directly, held at ``pendulum_rate_hz``
    (``None``: every step; velocities are then differences of samples). With one the pole is
    seen by motion capture (:mod:`pacro.rig.mocap`; ``markers``, default 4), whose rate
    (default 120 Hz) and latency are ``pendulum_rate_hz`` and ``pendulum_latency_s``
    (``estimator`` ``None``: ``ekf`` with markers or a late or slow pendulum reading, else
    ``none``; :data:`~pacro.estimation.ESTIMATORS`).
    The estimator's noise levels are its own tuning (``estimator_joint_noise``,
    ``estimator_marker_noise``; by default the sensors' as set, which only a perfect twin knows:
    the rig preset fixes them to what the lab expected, so a plant's noise can change without
    the filter knowing). ``estimator_friction`` is ``none``, ``identified`` (the lab's damping
    and smoothed Coulomb friction) or a ``pacro identify`` file (its damping and Coulomb
    friction); the planner never models it. ``compensate_disturbance`` subtracts what the
    estimator says acts on the arm beside the command (the EKF: its torque disturbance minus the
    friction it models) from every command: integral action against friction or a torque bias;
    the lab's observer estimates no disturbance at LI = 0, so it changes nothing there. The
    entries below are also the run commands' ``--help``.

    Attributes:
        joint_noise: Encoder noise (std) [rad].
        encoder_resolution: Encoder quantisation step [rad].
        velocity_filter_hz: Velocities from positions, low-pass cutoff [Hz].
        pendulum_rate_hz: Pendulum measured at this rate [Hz] (motion capture).
        pendulum_latency_s: Age of the pendulum measurement [s].
        seed: Seed of the sensor noise.
        markers: Motion capture of the pole with N markers (rate and latency:
            --pendulum-rate, default 120 Hz, and --pendulum-latency).
        marker_noise: Marker noise scale S [m].
        marker_noise_law: A random direction x U[0, S] (the lab's), or S per axis.
        marker_dropout: Probability a marker is missing from a frame.
        estimator: State estimator: ekf, luenberger (the lab's) or none [default: ekf with
            markers or a late or slow pendulum measurement, else none].
        estimator_friction: Joint friction the EKF models (the planner never does): none,
            identified or a pacro identify file [default: none].
        estimator_joint_noise: Joint noise (std) the estimator assumes, its own tuning
            (default: --joint-noise) [rad].
        estimator_marker_noise: Marker noise scale the estimator assumes, its own tuning
            (default: --marker-noise) [m].
        estimator_disturbance_rate: How fast the EKF lets the torque beside the command
            change, its own tuning (random-walk intensity; fast, it follows what the model
            lacks, such as rotor inertia) [N m / s^0.5].
        estimator_frame_bias: The EKF learns a constant bias of the frames' pole direction
            (markers off their sites, a base not level) of about this size, its own tuning
            (default: 0.01; 0: none) [rad].
        estimator_armature: The EKF learns the arm joints' rotor inertia beyond the model's
            (starting from none, about this size), and an online controller (MPC, PMPC)
            solves with it; its own tuning (default: 0.2; 0: none) [kg m^2].
        compensate_disturbance: With an estimator: subtract the torque it says acts beside
            the command (disturbance minus modelled friction) from every command.
    """

    joint_noise: float = 0.0  # [rad]
    encoder_resolution: float = 0.0  # [rad]
    velocity_filter_hz: float | None = field(default=None, metadata=option(
        name="velocity_filter", spec="velocity_filter_hz"))  # [Hz]
    pendulum_rate_hz: float | None = field(default=None, metadata=option(
        name="pendulum_rate", spec="pendulum_rate_hz"))  # [Hz]
    pendulum_latency_s: float = field(default=0.0, metadata=option(
        name="pendulum_latency", spec="pendulum_latency_s"))  # [s]
    seed: int = field(default=0, metadata=option(low=0, spec="noise_seed"))
    markers: int | None = field(default=None, metadata=option(low=2))
    marker_noise: float = field(default=0.0, metadata=option(low=0))  # [m]
    marker_noise_law: str = field(default="uniform-direction", metadata=option(
        choices=NOISE_LAWS))
    marker_dropout: float = field(default=0.0, metadata=option(
        low=0, high=1, high_open=True))  # [-]
    estimator: str | None = field(default=None, metadata=option(choices=estimator_choices))
    estimator_friction: str | None = field(default=None, metadata=option(
        metavar="NAME|PARAMS.json"))
    estimator_joint_noise: float | None = field(default=None, metadata=option(
        low=0))  # [rad]
    estimator_marker_noise: float | None = field(default=None, metadata=option(
        low=0))  # [m]
    estimator_disturbance_rate: float | None = field(default=None, metadata=option(
        low=0))  # [N m / s^0.5]
    estimator_frame_bias: float | None = field(default=None, metadata=option(
        low=0))  # [rad]
    estimator_armature: float | None = field(default=None, metadata=option(
        low=0))  # [kg m^2]
    compensate_disturbance: bool = field(default=True, metadata=option(
        flag="compensation/no-compensation"))

    def __post_init__(self) -> None:
        if self.estimator is not None and self.estimator not in estimator_choices():
            raise UnknownNameError("estimator", self.estimator, estimator_choices())
        check_friction_name(self.estimator_friction, "estimator friction")
        _finite("marker_noise", self.marker_noise, 0.0)
        for name in ("estimator_joint_noise", "estimator_marker_noise",
                     "estimator_disturbance_rate", "estimator_frame_bias",
                     "estimator_armature"):
            if getattr(self, name) is not None:
                _finite(name, getattr(self, name), 0.0)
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
        return replace(self, seed=0, estimator_friction=None, estimator_joint_noise=None,
                       estimator_marker_noise=None, estimator_disturbance_rate=None,
                       estimator_frame_bias=None, estimator_armature=None,
                       compensate_disturbance=True) == SensingSettings()  # fmt: skip

    @property
    def resolved_estimator(self) -> str:
        """The estimator that runs: ``ekf`` for markers or a late or slow pendulum reading."""
        if self.estimator is not None:
            return self.estimator
        # Markers, or a pendulum seen late or slowly: held samples alone make a late,
        # stepped velocity that PMPC falls on; the filter predicts between them.
        degraded = self.pendulum_rate_hz is not None or self.pendulum_latency_s > 0
        return "ekf" if self.markers is not None or degraded else "none"

    def mocap(self) -> MocapSettings:
        """The motion-capture settings (markers given)."""
        return MocapSettings(rate_hz=self.pendulum_rate_hz or 120.0,
                             latency_s=self.pendulum_latency_s, markers=self.markers or 4,
                             noise_m=self.marker_noise, noise_law=self.marker_noise_law,
                             dropout=self.marker_dropout, seed=self.seed + 1)  # fmt: skip
