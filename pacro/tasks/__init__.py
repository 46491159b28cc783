"""Tasks: what the tip should do (setpoints, paths, user trajectories) and their reference files.

Below :mod:`pacro.control`: a task builds its target :class:`Trajectory` from the initial
tip; :data:`REFERENCE_FORMATS` lists the readers of reference files by name.
"""

from .references import LAB_REFERENCE_DT, REFERENCE_FORMATS, load_reference
from .tasks import CircleTask, FigureEightTask, FileTask, SetpointTask, SpiralTask, Task, task_name
from .trajectories import (
    Trajectory,
    circle,
    direction_vector,
    figure_eight,
    load_trajectory,
    setpoint,
    spiral,
)

__all__ = [
    "LAB_REFERENCE_DT",
    "REFERENCE_FORMATS",
    "CircleTask",
    "FigureEightTask",
    "FileTask",
    "SetpointTask",
    "SpiralTask",
    "Task",
    "Trajectory",
    "circle",
    "direction_vector",
    "figure_eight",
    "load_reference",
    "load_trajectory",
    "setpoint",
    "spiral",
    "task_name",
]
