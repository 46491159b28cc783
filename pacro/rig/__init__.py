"""The rig: what the real setup does to the controller, and the plant side of the closed loop.

Below :mod:`pacro.control`: the plant's mismatch and the sensing settings
(:class:`PlantSettings`, :class:`SensingSettings`), the sensors (joint encoders,
:class:`Sensor`; motion capture, :class:`MotionCapture`), the actuator (delay, scale, bias),
pushes, the sensing glue that builds the sensors and the estimator
(:class:`EstimatedSensing`), the named presets as settings overrides (:data:`RIG_PRESETS`)
and :class:`ClosedLoop`, the steppable plant that ``pacro run-*`` and the Gymnasium
environment both use.
"""

from .actuator import Actuator
from .encoders import Sensor
from .loop import ClosedLoop, route_mujoco_warnings
from .mocap import NOISE_LAWS, FrameMaker, MocapSettings, MotionCapture, line_direction
from .presets import LAB, LAB_FRAME_LATENCY, RIG_PRESETS, RigPreset, get_preset
from .pushes import PUSH_BODIES, Disturbances, Push, push_schedule
from .sensing import EstimatedSensing, frame_angle_noise
from .settings import NO_ESTIMATOR, PlantSettings, SensingSettings, estimator_choices
from .vocabulary import SETTINGS_GROUPS, build_groups, run_settings

__all__ = [
    "LAB",
    "LAB_FRAME_LATENCY",
    "FrameMaker",
    "NOISE_LAWS",
    "NO_ESTIMATOR",
    "PUSH_BODIES",
    "RIG_PRESETS",
    "SETTINGS_GROUPS",
    "Actuator",
    "ClosedLoop",
    "Disturbances",
    "EstimatedSensing",
    "MocapSettings",
    "MotionCapture",
    "PlantSettings",
    "Push",
    "RigPreset",
    "SensingSettings",
    "Sensor",
    "build_groups",
    "estimator_choices",
    "frame_angle_noise",
    "get_preset",
    "line_direction",
    "push_schedule",
    "route_mujoco_warnings",
    "run_settings",
]
