"""Model layer: one parametric WAM + pendulum description -> matching URDF and MJCF."""

from ._spec import Frame, Geometry, Inertial, Joint, Link, Pose, RobotDescription
from .configurations import (
    CONFIGURATIONS,
    REPORT_CONFIGURATIONS,
    Configuration,
    configurations_for,
    get_configuration,
)
from .conventions import CONVENTIONS, LAB_PENDULUM, Conventions, get_conventions
from .hinges import hinge_angles
from .joint_params import JointParams, read_joint_params
from .loaders import (
    ModelFiles,
    generate,
    load_mujoco,
    load_mujoco_xml,
    load_pinocchio,
    load_pinocchio_urdf,
    write_model_files,
)
from .mjcf import MjcfOptions, to_mjcf, to_scene_mjcf
from .options import FRICTIONS, ModelOptions
from .urdf import to_urdf
from .wam import (
    ARM_JOINTS,
    FRAMES,
    IDENTIFIED_FRICTION,
    MOUNTS,
    N_ARM,
    PENDULUM_JOINTS,
    PRESETS,
    TORQUE_LIMITS,
    PendulumParams,
    WamParams,
    build_wam,
    preset_params,
)

__all__ = [
    "ARM_JOINTS",
    "CONVENTIONS",
    "LAB_PENDULUM",
    "Conventions",
    "JointParams",
    "get_conventions",
    "read_joint_params",
    "CONFIGURATIONS",
    "REPORT_CONFIGURATIONS",
    "FRAMES",
    "FRICTIONS",
    "IDENTIFIED_FRICTION",
    "ModelOptions",
    "MOUNTS",
    "N_ARM",
    "PENDULUM_JOINTS",
    "PRESETS",
    "TORQUE_LIMITS",
    "Configuration",
    "Frame",
    "Geometry",
    "Inertial",
    "Joint",
    "Link",
    "MjcfOptions",
    "ModelFiles",
    "PendulumParams",
    "Pose",
    "RobotDescription",
    "WamParams",
    "build_wam",
    "configurations_for",
    "generate",
    "get_configuration",
    "hinge_angles",
    "load_mujoco",
    "load_mujoco_xml",
    "load_pinocchio",
    "load_pinocchio_urdf",
    "preset_params",
    "to_mjcf",
    "to_scene_mjcf",
    "to_urdf",
    "write_model_files",
]
