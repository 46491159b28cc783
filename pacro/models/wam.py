"""Parametric 4-DOF Barrett WAM with a spherical inverted pendulum on its end effector.

Sources of every default (see also ``shared/reference/wam.md`` of the project):

* Kinematic chain: the report's model files (Barrett inertial-specification link frames).
* Link masses, COMs and COM-referenced inertia tensors: Barrett "inertial specifications"
  (Sept 2008) / libbarrett ``config/wam4.conf``, with the report's extra digits of mass and COM,
  transformed from the specification's DH link frames into pacro's (:mod:`._barrett`).
* Torque limits 150, 125, 40, 60 N m: the lab's own MuJoCo robot models (``max_ctrl``).
  Barrett publishes no official peak torque; other sources are listed in :data:`TORQUE_LIMITS`.
* Velocity limit 200 rad/s: the report's model files (no controller here enforces it).
* Pendulum 0.3 m, 0.5 kg, solid cylinder of radius 0.015 m: the report; its inertia is computed.
* Identified friction (optional): later work at the same lab, see :data:`IDENTIFIED_FRICTION`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from . import _barrett
from ._spec import Frame, Geometry, Inertial, Joint, Link, Pose, RobotDescription

MOUNTS: tuple[str, ...] = ("standard", "rotated")
"""Base mounts: upright, or the base rotated by -90 degrees about the world x axis."""

ARM_JOINTS: tuple[str, ...] = ("shoulder_yaw", "shoulder_pitch", "shoulder_roll", "elbow")
N_ARM = len(ARM_JOINTS)
"""Actuated arm joints (the model's last two joints are the passive hinges)."""
PENDULUM_JOINTS: tuple[str, ...] = ("pendulum_x", "pendulum_y")
FRAMES: tuple[str, ...] = ("ee", "pendulum_base", "pendulum_tip")
"""Named frames: tool flange (bottom of the base plate), pendulum pivot, pendulum tip."""

BASE_POSITION: tuple[float, float, float] = (0.0, -0.0075, 1.2)  # [m]

TORQUE_LIMITS: dict[str, tuple[float, float, float, float]] = {
    "lab": (150.0, 125.0, 40.0, 60.0),  # the lab's MuJoCo models (default)
    "report": (1500.0, 1250.0, 400.0, 600.0),  # the report's model files
    "jhu": (60.0, 60.0, 45.0, 20.0),  # JHU barrett_model URDF
    "libbarrett": (25.0, 20.0, 15.0, 15.0),  # libbarrett PID safety limit
}
"""Torque limits [N m] of J1..J4 by source."""

IDENTIFIED_FRICTION: dict[str, tuple[float, float, float, float]] = {
    "damping": (1.31174, 0.492821, 1.48827, 0.150353),  # [N m s/rad]
    "coulomb": (1.70477, 1.43072, 0.685072, 0.854358),  # [N m]
}
"""Joint friction identified on the real WAM (same lab, later work)."""

# The report's files: the COM tensors above shifted to the link origin, used as COM tensors.
_REPORT_INERTIAS: tuple[tuple[float, ...], ...] = (
    (0.29486350, 0.11350017, 0.25065343, -0.00795023, -0.00009311, 0.00018711),
    (0.02606840, 0.01472202, 0.01934814, -0.00001346, -0.00011701, 0.00003659),
    (0.13671601, 0.00588354, 0.13951371, -0.01680434, 0.00000510, -0.00000530),
    (0.03952350, 0.04008214, 0.00210299, 0.00000189, 0.00003117, 0.00000131),
)
_REPORT_PENDULUM_INERTIA = (0.0065625, 0.0065625, 0.005625, 0.0, 0.0, 0.0)

_HALF_PI = math.pi / 2.0
# name, parent, child, origin xyz, origin rpy, axis, lower, upper
_ARM_CHAIN = (
    ("shoulder_yaw", "wam_base", "shoulder_yaw_link", (0.0, 0.0, 0.346),
     (-_HALF_PI, 0.0, -_HALF_PI), (0.0, 1.0, 0.0), -2.6, 2.6),
    ("shoulder_pitch", "shoulder_yaw_link", "shoulder_pitch_link", (0.0, 0.0, 0.0),
     (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), -2.0, 2.0),
    ("shoulder_roll", "shoulder_pitch_link", "upper_arm_link", (0.0, 0.0, 0.0),
     (0.0, 0.0, 0.0), (0.0, -1.0, 0.0), -2.8, 2.8),
    ("elbow", "upper_arm_link", "forearm_link", (0.045, -0.55, 0.0),
     (_HALF_PI, 0.0, 0.0), (0.0, 1.0, 0.0), -0.9, 3.1),
)  # fmt: skip

_GREY = (0.75, 0.75, 0.78, 1.0)
_DARK = (0.25, 0.25, 0.28, 1.0)
_ORANGE = (0.95, 0.5, 0.1, 1.0)
_ROLL_Z_TO_Y = Pose(rpy=(_HALF_PI, 0.0, 0.0))  # turns a z-axis cylinder onto the y axis

# Primitive shapes sized to the real links (Barrett drawings: 0.55 m upper arm, 0.35 m forearm).
_ARM_GEOMETRY: dict[str, tuple[Geometry, ...]] = {
    "wam_base": (Geometry("box", (0.2, 0.2, 0.25), Pose((0.0, 0.0, 0.125)), _DARK),),
    "shoulder_yaw_link": (
        Geometry("cylinder", (0.09, 0.24), Pose((0.0, 0.12, 0.0), _ROLL_Z_TO_Y.rpy), _GREY),
    ),
    "shoulder_pitch_link": (Geometry("sphere", (0.085,), Pose(), _GREY),),
    "upper_arm_link": (
        Geometry("cylinder", (0.045, 0.5), Pose((0.0, -0.25, 0.0), _ROLL_Z_TO_Y.rpy), _GREY),
        Geometry("sphere", (0.055,), Pose((0.045, -0.55, 0.0)), _GREY),
    ),
    "forearm_link": (
        Geometry("cylinder", (0.035, 0.3), Pose((-0.045, 0.0, 0.19)), _GREY),
        Geometry("box", (0.1, 0.07, 0.07), Pose((-0.02, 0.0, 0.03)), _GREY),
    ),
}


@dataclass(frozen=True)
class PendulumParams:
    """The pendulum on the end effector.

    Attributes:
        length: Pivot-to-tip length [m].
        mass: Mass [kg].
        radius: Radius of the solid cylinder used for its inertia and geometry [m].
        inertia: Override of (ixx iyy izz ixy ixz iyz) about the COM [kg m^2]; ``None``
            computes it from a solid cylinder of ``mass``, ``radius`` and ``length``.
    """

    length: float = 0.3  # [m]
    mass: float = 0.5  # [kg]
    radius: float = 0.015  # [m]
    inertia: tuple[float, float, float, float, float, float] | None = None  # [kg m^2]

    def __post_init__(self) -> None:
        for name in ("length", "mass", "radius"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(f"pendulum.{name}", value, "a finite number > 0")

    @property
    def inertial(self) -> Inertial:
        """Mass properties in the pendulum frame (z along the pendulum, origin at the pivot)."""
        if self.inertia is not None:
            six = self.inertia
        else:
            ixx = self.mass * (3.0 * self.radius**2 + self.length**2) / 12.0
            six = (ixx, ixx, 0.5 * self.mass * self.radius**2, 0.0, 0.0, 0.0)
        return Inertial(self.mass, (0.0, 0.0, 0.5 * self.length), six)


def _four(name: str, values: tuple[float, ...], positive: bool) -> None:
    if len(values) != 4:
        raise ParameterError(name, values, "four values, one per arm joint")
    for v in values:
        ok = is_finite(v) and (v > 0 if positive else v >= 0)
        if not ok:
            raise ParameterError(name, values, "finite numbers " + ("> 0" if positive else ">= 0"))


@dataclass(frozen=True)
class WamParams:
    """Every parameter of the WAM + pendulum model.

    Attributes:
        mount: ``"standard"`` (upright) or ``"rotated"`` (base rotated -90 deg about x).
        torque_limits: J1..J4 torque limits [N m].
        velocity_limits: J1..J4 velocity limits [rad/s].
        damping: J1..J4 viscous damping [N m s/rad].
        friction: J1..J4 Coulomb friction [N m].
        armature: J1..J4 reflected rotor inertia [kg m^2].
        inertia_about_origin: Reproduce the report's mistake: link tensors about the link origin.
        spec_frames_unmapped: Reproduce the report's mistake: the specification's COMs and
            tensors written unchanged into pacro's link frames, which are not the
            specification's (the upper arm's COM then lies 0.21 m behind the shoulder).
        plate_thickness: Base plate height [m] (massless).
        pole_length: Connection pole height [m] (massless).
        pendulum: The pendulum.
        preset: Name recorded in the model (``"default"`` or ``"report"``).
        markers: Motion-capture markers on the pendulum, as fractions of its length from the
            pivot: sites (MJCF) and frames (URDF) ``marker_0``, ``marker_1``, ... [-].
    """

    mount: str = "standard"
    torque_limits: tuple[float, float, float, float] = TORQUE_LIMITS["lab"]  # [N m]
    velocity_limits: tuple[float, float, float, float] = (200.0,) * 4  # [rad/s]
    damping: tuple[float, float, float, float] = (0.0,) * 4  # [N m s/rad]
    friction: tuple[float, float, float, float] = (0.0,) * 4  # [N m]
    armature: tuple[float, float, float, float] = (0.0,) * 4  # [kg m^2]
    inertia_about_origin: bool = False
    spec_frames_unmapped: bool = False
    plate_thickness: float = 0.005  # [m]
    pole_length: float = 0.05  # [m]
    pendulum: PendulumParams = field(default_factory=PendulumParams)
    preset: str = "default"
    markers: tuple[float, ...] = ()  # [-]

    def __post_init__(self) -> None:
        if self.mount not in MOUNTS:
            raise UnknownNameError("mount", self.mount, MOUNTS)
        if self.preset not in PRESETS:
            raise UnknownNameError("preset", self.preset, PRESETS)
        _four("torque_limits", self.torque_limits, positive=True)
        _four("velocity_limits", self.velocity_limits, positive=True)
        _four("damping", self.damping, positive=False)
        _four("friction", self.friction, positive=False)
        _four("armature", self.armature, positive=False)
        for name in ("plate_thickness", "pole_length"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        if not all(is_finite(f) and 0 <= f <= 1 for f in self.markers):
            raise ParameterError("markers", self.markers, "fractions in [0, 1]")

    @property
    def model_name(self) -> str:
        """File stem of the generated model, e.g. ``wam4_rotated`` or ``wam4_rotated_report``."""
        suffix = "" if self.preset == "default" else f"_{self.preset}"
        return f"wam4_{self.mount}{suffix}"


PRESETS: tuple[str, ...] = ("default", "report")


def preset_params(preset: str = "default", mount: str = "standard",
                  **overrides: object) -> WamParams:  # fmt: skip
    """Parameters of a named preset.

    Args:
        preset: ``"default"`` (Barrett COM tensors, lab torque limits, computed pendulum inertia)
            or ``"report"`` (the report's own files, mistakes included: tensors about the link
            origin, the 0.15 m-radius pendulum inertia, torque limits 1500/1250/400/600 N m).
        mount: ``"standard"`` or ``"rotated"``.
        **overrides: Fields of :class:`WamParams` to replace.

    Returns:
        The validated parameters.

    Raises:
        UnknownNameError: For an unknown preset or mount.
    """
    if preset == "default":
        params = WamParams(mount=mount)
    elif preset == "report":
        params = WamParams(
            mount=mount,
            torque_limits=TORQUE_LIMITS["report"],
            inertia_about_origin=True,
            spec_frames_unmapped=True,
            pendulum=PendulumParams(inertia=_REPORT_PENDULUM_INERTIA),
            preset="report",
        )
    else:
        raise UnknownNameError("preset", preset, PRESETS)
    return replace(params, **overrides) if overrides else params


def build_wam(params: WamParams | None = None) -> RobotDescription:
    """Build the backend-neutral description of the WAM + pendulum.

    Args:
        params: Model parameters; defaults to ``WamParams()``.

    Returns:
        The robot description from which URDF and MJCF are generated.
    """
    p = params or WamParams()
    base_rpy = (0.0, 0.0, 0.0) if p.mount == "standard" else (-_HALF_PI, 0.0, 0.0)
    links = [Link("world"), Link("wam_base", geometry=_ARM_GEOMETRY["wam_base"])]
    joints = [Joint("wam_mount", "fixed", "world", "wam_base", Pose(BASE_POSITION, base_rpy))]
    mapped = _barrett.link_inertials()
    for i, link_name in enumerate(_barrett.LINKS):
        mass, com, six = _barrett.SPEC[i] if p.spec_frames_unmapped else mapped[i]
        inertia = _REPORT_INERTIAS[i] if p.inertia_about_origin else six
        links.append(Link(link_name, Inertial(mass, com, inertia), _ARM_GEOMETRY[link_name]))
        name, parent, child, xyz, rpy, axis, lower, upper = _ARM_CHAIN[i]
        joints.append(
            Joint(
                name, "revolute", parent, child, Pose(xyz, rpy), axis, lower, upper,
                effort=p.torque_limits[i], velocity=p.velocity_limits[i],
                damping=p.damping[i], friction=p.friction[i], armature=p.armature[i],
            )
        )  # fmt: skip
    pend = p.pendulum
    links += [
        Link("plate", None, (Geometry("cylinder", (0.04, p.plate_thickness),
                                      Pose((0.0, 0.0, p.plate_thickness / 2)), _DARK),)),
        Link("pole", None, (Geometry("cylinder", (0.008, p.pole_length),
                                     Pose((0.0, 0.0, p.pole_length / 2)), _DARK),)),
        Link("pendulum_link_x"),  # massless link between the two orthogonal hinges
        Link("pendulum", pend.inertial, (Geometry("cylinder", (pend.radius, pend.length),
                                                  Pose((0.0, 0.0, pend.length / 2)), _ORANGE),)),
    ]  # fmt: skip
    # The pendulum hinges are passive: no torque, unlimited in simulation (the +-pi range only
    # bounds sampling; URDF has no unlimited single-coordinate revolute joint).
    passive = dict(lower=-math.pi, upper=math.pi, limited=False, effort=0.0, velocity=100.0)
    joints += [
        Joint("plate_mount", "fixed", "forearm_link", "plate", Pose((-0.045, 0.0, 0.35))),
        Joint("pole_mount", "fixed", "plate", "pole", Pose((0.0, 0.0, p.plate_thickness))),
        Joint("pendulum_x", "revolute", "pole", "pendulum_link_x",
              Pose((0.0, 0.0, p.pole_length)), (1.0, 0.0, 0.0), **passive),
        Joint("pendulum_y", "revolute", "pendulum_link_x", "pendulum", Pose(),
              (0.0, 1.0, 0.0), **passive),
    ]  # fmt: skip
    frames = (
        Frame("ee", "plate"),
        Frame("pendulum_base", "pole", (0.0, 0.0, p.pole_length)),
        Frame("pendulum_tip", "pendulum", (0.0, 0.0, pend.length)),
        *(Frame(f"marker_{i}", "pendulum", (0.0, 0.0, f * pend.length))
          for i, f in enumerate(p.markers)),
    )
    return RobotDescription(p.model_name, "world", tuple(links), tuple(joints), frames)
