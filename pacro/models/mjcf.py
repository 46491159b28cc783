"""MJCF writer (MuJoCo Menagerie conventions) for a :class:`~pacro.models.RobotDescription`.

Conventions: radian angles; ``visual`` and ``collision`` default classes; inertials given
explicitly (``inertiafromgeom="false"``, so geometry never changes the dynamics); one keyframe
per named configuration; the robot file is separate from ``scene.xml``, which includes it.

Contacts cannot change the dynamics of the arm and pendulum: visual geoms have
``contype = conaffinity = 0``; collision geoms have ``contype = 0, conaffinity = 1``, so two robot
geoms never collide with each other (0 & 1 = 0) and only the scene's floor (``contype = 1``) can
touch the robot, which it cannot reach from the 1.2 m base in the named configurations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ._format import num, vec
from ._spec import Geometry, Joint, Link, Pose, RobotDescription
from ._transforms import matrix_to_quat, rpy_to_matrix


@dataclass(frozen=True)
class MjcfOptions:
    """Simulation options written into the robot file.

    Attributes:
        timestep: Integration step [s].
        integrator: MuJoCo integrator name (``Euler``, ``RK4``, ``implicit``, ``implicitfast``).
    """

    timestep: float = 0.002  # [s]
    integrator: str = "Euler"

    def __post_init__(self) -> None:
        from ..exceptions import ParameterError, UnknownNameError

        if not (np.isfinite(self.timestep) and self.timestep > 0):
            raise ParameterError("timestep", self.timestep, "a finite number > 0")
        choices = ("Euler", "RK4", "implicit", "implicitfast")
        if self.integrator not in choices:
            raise UnknownNameError("integrator", self.integrator, choices)


def _quat(rpy: Sequence[float]) -> str:
    return vec(matrix_to_quat(rpy_to_matrix(tuple(rpy))))


def _placement(pose: Pose) -> str:
    out = f' pos="{vec(pose.xyz)}"'
    if any(pose.rpy):
        out += f' quat="{_quat(pose.rpy)}"'
    return out


def _geom(geom: Geometry, cls: str, name: str) -> str:
    if geom.kind == "box":
        size = vec(0.5 * np.asarray(geom.size))  # MuJoCo takes half extents
    elif geom.kind == "cylinder":
        size = f"{num(geom.size[0])} {num(0.5 * geom.size[1])}"
    else:
        size = num(geom.size[0])
    rgba = f' rgba="{vec(geom.rgba)}"' if cls == "visual" else ""
    return (
        f'<geom name="{name}" class="{cls}" type="{geom.kind}" size="{size}"'
        f"{_placement(geom.pose)}{rgba}/>"
    )


def _joint(joint: Joint) -> str:
    limited = "true" if joint.limited else "false"
    out = (
        f'<joint name="{joint.name}" axis="{vec(joint.axis)}" '
        f'range="{num(joint.lower)} {num(joint.upper)}" limited="{limited}"'
    )
    for attr, value in (
        ("damping", joint.damping),
        ("frictionloss", joint.friction),
        ("armature", joint.armature),
    ):
        if value:
            out += f' {attr}="{num(value)}"'
    return out + "/>"


class _Writer:
    def __init__(self, robot: RobotDescription) -> None:
        self.robot = robot
        self.lines: list[str] = []

    def _foldable(self, link: Link) -> Joint | None:
        """The single revolute child joint of a massless, shapeless link, if it can be folded.

        MuJoCo needs positive mass on every body that carries a joint; a massless link between two
        hinges (pendulum_x -> pendulum_y) is therefore written as one body with both joints,
        which MuJoCo composes in order, exactly like the serial URDF chain.
        """
        kids = self.robot.child_joints(link.name)
        if link.inertial is not None or link.geometry or len(kids) != 1:
            return None
        if any(f.link == link.name for f in self.robot.frames):
            return None
        kid = kids[0]
        return kid if kid.kind == "revolute" and kid.origin.is_identity else None

    def body(self, joint: Joint, depth: int) -> None:
        pad = "  " * depth
        joints = [joint] if joint.kind == "revolute" else []
        link = self.robot.link(joint.child)
        while joints and (nxt := self._foldable(link)) is not None:
            joints.append(nxt)
            link = self.robot.link(nxt.child)
        cls = ' childclass="wam"' if joint.parent == self.robot.root else ""
        self.lines.append(f'{pad}<body name="{link.name}"{_placement(joint.origin)}{cls}>')
        inner = pad + "  "
        if link.inertial is not None:
            ixx, iyy, izz, ixy, ixz, iyz = link.inertial.inertia
            self.lines.append(
                f'{inner}<inertial pos="{vec(link.inertial.com)}" mass="{num(link.inertial.mass)}"'
                f' fullinertia="{vec((ixx, iyy, izz, ixy, ixz, iyz))}"/>'
            )
        else:  # massless (base, plate, pole): explicit, so Pinocchio's MJCF parser reads it too
            self.lines.append(f'{inner}<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>')
        for j in joints:
            self.lines.append(inner + _joint(j))
        for i, geom in enumerate(link.geometry):
            self.lines.append(inner + _geom(geom, "visual", f"{link.name}_visual_{i}"))
            self.lines.append(inner + _geom(geom, "collision", f"{link.name}_collision_{i}"))
        for frame in self.robot.frames:
            if frame.link == link.name:
                self.lines.append(f'{inner}<site name="{frame.name}" pos="{vec(frame.xyz)}"/>')
        for child in self.robot.child_joints(link.name):
            self.body(child, depth + 1)
        self.lines.append(f"{pad}</body>")


def to_mjcf(
    robot: RobotDescription,
    keyframes: dict[str, Sequence[float]] | None = None,
    options: MjcfOptions | None = None,
) -> str:
    """MJCF text of the robot file (no floor, light or camera: see :func:`to_scene_mjcf`).

    Args:
        robot: The description.
        keyframes: Named joint configurations, written as ``<key>`` elements.
        options: Timestep and integrator.

    Returns:
        The MJCF document.
    """
    opts = options or MjcfOptions()
    w = _Writer(robot)
    for joint in robot.child_joints(robot.root):
        w.body(joint, 2)
    tip = robot.frames[-1].name if robot.frames else None
    out = [
        f'<mujoco model="{robot.name}">',
        "  <!-- Generated by pacro from one parametric description; do not edit. -->",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{num(opts.timestep)}" integrator="{opts.integrator}"/>',
        "  <default>",
        '    <default class="wam">',
        '      <site size="0.01" rgba="1 0 0 1" group="4"/>',
        '      <default class="visual">',
        '        <geom contype="0" conaffinity="0" group="2" density="0"/>',
        "      </default>",
        '      <default class="collision">',
        '        <geom contype="0" conaffinity="1" group="3" density="0"/>',
        "      </default>",
        "    </default>",
        "  </default>",
        "  <worldbody>",
        *w.lines,
        "  </worldbody>",
        "  <actuator>",
    ]
    for joint in robot.movable_joints:
        if joint.actuated:
            out.append(
                f'    <motor name="{joint.name}" joint="{joint.name}" gear="1" '
                f'ctrlrange="{num(-joint.effort)} {num(joint.effort)}"/>'
            )
    out.append("  </actuator>")
    if robot.frames:
        out.append("  <sensor>")
        for frame in robot.frames:
            out.append(
                f'    <framepos name="{frame.name}_pos" objtype="site" objname="{frame.name}"/>'
            )
        if tip is not None:
            out.append(f'    <framequat name="{tip}_quat" objtype="site" objname="{tip}"/>')
        out.append("  </sensor>")
    if keyframes:
        out.append("  <keyframe>")
        for name, q in keyframes.items():
            out.append(f'    <key name="{name}" qpos="{vec(q)}"/>')
        out.append("  </keyframe>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


def to_scene_mjcf(robot_file: str, model_name: str) -> str:
    """MJCF text of a scene (floor, light, camera) that includes the robot file.

    Args:
        robot_file: File name of the robot MJCF, relative to the scene file.
        model_name: Name of the scene model.

    Returns:
        The MJCF document.
    """
    return f"""<mujoco model="{model_name} scene">
  <!-- Generated by pacro; do not edit. -->
  <include file="{robot_file}"/>
  <statistic center="0 0 1.1" extent="1.6"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="120" elevation="-20"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 3.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="1" conaffinity="0"/>
    <camera name="front" pos="1.5 -1.5 2.1" mode="targetbody" target="pole" fovy="50"/>
    <camera name="side" pos="0 -2.1 1.8" mode="targetbody" target="pole" fovy="50"/>
  </worldbody>
</mujoco>
"""
