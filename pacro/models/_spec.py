"""Backend-neutral robot description: links, joints, geometry and named frames.

The URDF and MJCF generators both read a :class:`RobotDescription`; nothing about the robot is
written twice. Every dataclass is frozen and validates itself in ``__post_init__``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError
from ._transforms import inertia_matrix

Vec3 = tuple[float, float, float]
_ZERO3: Vec3 = (0.0, 0.0, 0.0)


def _check_finite(name: str, values: tuple[float, ...]) -> None:
    if not all(math.isfinite(float(v)) for v in values):
        raise ParameterError(name, values, "finite numbers")


def _check_positive(name: str, value: float) -> None:
    if not (is_finite(value) and value > 0.0):
        raise ParameterError(name, value, "a finite number > 0")


def _check_nonnegative(name: str, value: float) -> None:
    if not (is_finite(value) and value >= 0.0):
        raise ParameterError(name, value, "a finite number >= 0")


@dataclass(frozen=True)
class Pose:
    """A rigid placement relative to a parent frame.

    Attributes:
        xyz: Translation [m].
        rpy: URDF roll, pitch, yaw about fixed x, y, z [rad].
    """

    xyz: Vec3 = _ZERO3  # [m]
    rpy: Vec3 = _ZERO3  # [rad]

    def __post_init__(self) -> None:
        _check_finite("pose.xyz", self.xyz)
        _check_finite("pose.rpy", self.rpy)
        if len(self.xyz) != 3 or len(self.rpy) != 3:
            raise ParameterError("pose", (self.xyz, self.rpy), "two 3-vectors")

    @property
    def is_identity(self) -> bool:
        """True if both translation and rotation are exactly zero."""
        return all(v == 0.0 for v in self.xyz + self.rpy)


@dataclass(frozen=True)
class Inertial:
    """Mass properties of a link.

    Attributes:
        mass: Mass [kg].
        com: Centre of mass in the link frame [m].
        inertia: (ixx, iyy, izz, ixy, ixz, iyz) about the COM, link-frame axes [kg m^2].
    """

    mass: float  # [kg]
    com: Vec3  # [m]
    inertia: tuple[float, float, float, float, float, float]  # [kg m^2], about the COM

    def __post_init__(self) -> None:
        _check_positive("mass", self.mass)
        _check_finite("com", self.com)
        if len(self.inertia) != 6:
            raise ParameterError("inertia", self.inertia, "six values ixx iyy izz ixy ixz iyz")
        _check_finite("inertia", self.inertia)
        eig = np.linalg.eigvalsh(self.matrix)
        if eig[0] <= 0.0:
            raise ParameterError("inertia", self.inertia, "positive definite")
        # Principal moments of a real body satisfy I1 + I2 >= I3 (triangle inequality).
        tol = 1e-12 * float(eig[-1])
        if eig[0] + eig[1] < eig[2] - tol:
            raise ParameterError(
                "inertia", self.inertia, "physical (principal moments satisfy I1 + I2 >= I3)"
            )

    @property
    def matrix(self) -> np.ndarray:
        """3x3 inertia tensor about the COM [kg m^2]."""
        return inertia_matrix(self.inertia)


@dataclass(frozen=True)
class Geometry:
    """A primitive shape attached to a link, used for visuals and collisions.

    Attributes:
        kind: ``"box"``, ``"cylinder"`` (axis along local z) or ``"sphere"``.
        size: Box full extents (x, y, z), cylinder (radius, length) or sphere (radius,) [m].
        pose: Placement of the shape centre in the link frame.
        rgba: Colour (red, green, blue, alpha) in [0, 1].
    """

    kind: Literal["box", "cylinder", "sphere"]
    size: tuple[float, ...]  # [m]
    pose: Pose = field(default_factory=Pose)
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)

    def __post_init__(self) -> None:
        expected = {"box": 3, "cylinder": 2, "sphere": 1}
        if self.kind not in expected:
            raise ParameterError("geometry.kind", self.kind, "one of box, cylinder, sphere")
        if len(self.size) != expected[self.kind]:
            raise ParameterError(
                f"{self.kind}.size", self.size, f"{expected[self.kind]} positive lengths"
            )
        for v in self.size:
            _check_positive(f"{self.kind}.size", v)


@dataclass(frozen=True)
class Link:
    """A rigid body.

    Attributes:
        name: Unique link name.
        inertial: Mass properties, or ``None`` for a massless link.
        geometry: Visual and collision shapes.
    """

    name: str
    inertial: Inertial | None = None
    geometry: tuple[Geometry, ...] = ()

    def __post_init__(self) -> None:
        if not self.name or not self.name.replace("_", "").isalnum():
            raise ParameterError("link.name", self.name, "a non-empty identifier")


@dataclass(frozen=True)
class Joint:
    """A joint between two links.

    Attributes:
        name: Unique joint name.
        kind: ``"revolute"`` or ``"fixed"``.
        parent: Parent link name.
        child: Child link name.
        origin: Child-frame placement in the parent frame at zero joint angle.
        axis: Unit rotation axis in the child frame (revolute only).
        lower: Lower position limit [rad].
        upper: Upper position limit [rad].
        limited: Whether the simulator enforces the position limits.
        effort: Torque limit [N m] (0 for a passive joint).
        velocity: Velocity limit [rad/s].
        damping: Viscous damping [N m s/rad].
        friction: Coulomb friction [N m].
        armature: Rotor inertia reflected at the joint [kg m^2].
    """

    name: str
    kind: Literal["revolute", "fixed"]
    parent: str
    child: str
    origin: Pose = field(default_factory=Pose)
    axis: Vec3 = (0.0, 0.0, 1.0)
    lower: float = -math.pi  # [rad]
    upper: float = math.pi  # [rad]
    limited: bool = True
    effort: float = 0.0  # [N m]
    velocity: float = 0.0  # [rad/s]
    damping: float = 0.0  # [N m s/rad]
    friction: float = 0.0  # [N m]
    armature: float = 0.0  # [kg m^2]

    def __post_init__(self) -> None:
        if self.kind not in ("revolute", "fixed"):
            raise ParameterError(f"joint {self.name}.kind", self.kind, "revolute or fixed")
        _check_finite(f"joint {self.name}.axis", self.axis)
        if self.kind == "revolute":
            if abs(float(np.linalg.norm(self.axis)) - 1.0) > 1e-9:
                raise ParameterError(f"joint {self.name}.axis", self.axis, "a unit vector")
            if not (is_finite(self.lower) and is_finite(self.upper)):
                raise ParameterError(
                    f"joint {self.name}.lower/upper", (self.lower, self.upper), "finite"
                )
            if self.lower >= self.upper:
                raise ParameterError(
                    f"joint {self.name}.lower", self.lower, f"< upper ({self.upper})"
                )
        for attr in ("effort", "velocity", "damping", "friction", "armature"):
            _check_nonnegative(f"joint {self.name}.{attr}", getattr(self, attr))

    @property
    def actuated(self) -> bool:
        """True for a revolute joint with a positive torque limit."""
        return self.kind == "revolute" and self.effort > 0.0


@dataclass(frozen=True)
class Frame:
    """A named frame fixed to a link (a URDF link with a fixed joint, an MJCF site).

    Attributes:
        name: Frame name (same in both files).
        link: Link it is attached to.
        xyz: Position in the link frame [m].
    """

    name: str
    link: str
    xyz: Vec3 = _ZERO3  # [m]

    def __post_init__(self) -> None:
        _check_finite(f"frame {self.name}.xyz", self.xyz)


@dataclass(frozen=True)
class RobotDescription:
    """A serial or tree-shaped robot with a fixed base.

    Attributes:
        name: Model name (used as the MJCF model name and file stem).
        root: Name of the world-fixed root link.
        links: All links, root first.
        joints: All joints, in depth-first order from the root.
        frames: Named frames.
    """

    name: str
    root: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    frames: tuple[Frame, ...] = ()

    def __post_init__(self) -> None:
        names = [link.name for link in self.links]
        if len(set(names)) != len(names):
            raise ParameterError("links", names, "unique names")
        if self.root not in names:
            raise ParameterError("root", self.root, f"one of the links {names}")
        jnames = [j.name for j in self.joints]
        if len(set(jnames)) != len(jnames):
            raise ParameterError("joints", jnames, "unique names")
        children = set()
        for j in self.joints:
            for end in (j.parent, j.child):
                if end not in names:
                    raise ParameterError(f"joint {j.name}", end, f"a link name in {names}")
            if j.child in children or j.child == self.root:
                raise ParameterError(f"joint {j.name}.child", j.child, "a link with one parent")
            children.add(j.child)
        for f in self.frames:
            if f.link not in names:
                raise ParameterError(f"frame {f.name}.link", f.link, f"a link name in {names}")

    def link(self, name: str) -> Link:
        """The link called ``name``."""
        return next(link for link in self.links if link.name == name)

    def child_joints(self, link: str) -> tuple[Joint, ...]:
        """Joints whose parent is ``link``, in declaration order."""
        return tuple(j for j in self.joints if j.parent == link)

    @property
    def movable_joints(self) -> tuple[Joint, ...]:
        """Revolute joints in order (this is the order of q in both backends)."""
        return tuple(j for j in self.joints if j.kind != "fixed")

    @property
    def moving_mass(self) -> float:
        """Total mass [kg] of the links that move (children of at least one revolute joint)."""
        moving: set[str] = set()
        for j in self.joints:  # depth-first order: parents come before children
            if j.kind != "fixed" or j.parent in moving:
                moving.add(j.child)
        return sum(
            link.inertial.mass for link in self.links if link.name in moving and link.inertial
        )
