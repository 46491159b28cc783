"""Real robot logs: one reader per format, measured like a run, checked against the model.

Readers (:data:`FORMATS`) return a :class:`RobotLog` in pacro's conventions. :func:`measure_log`
gives it the record and metrics of a simulated run and :func:`save_log_run` its run folder;
:mod:`.dynamics` compares its torques with the model's and :mod:`.identify` fits joint friction,
armature and offsets to them.
"""

from __future__ import annotations

from ._base import RobotLog
from .corrections import Corrections, check_corrections
from .dynamics import DynamicsComparison, compare
from .examples import EXAMPLES, Example, example, log_path, reference_path
from .formats import FORMATS, LogFormat, read_log
from .identify import Identification, identify, residual_rms
from .measure import (
    LAB_PUBLISHED,
    ImportSettings,
    LogKinematics,
    LogModel,
    LogRun,
    estimate_start,
    measure_log,
    start_state,
)
from .output import format_log_run, save_log_run

__all__ = [
    "EXAMPLES",
    "FORMATS",
    "LAB_PUBLISHED",
    "Corrections",
    "DynamicsComparison",
    "Example",
    "Identification",
    "ImportSettings",
    "LogFormat",
    "LogKinematics",
    "LogModel",
    "LogRun",
    "RobotLog",
    "check_corrections",
    "compare",
    "estimate_start",
    "example",
    "format_log_run",
    "identify",
    "log_path",
    "measure_log",
    "read_log",
    "reference_path",
    "residual_rms",
    "save_log_run",
    "start_state",
]
