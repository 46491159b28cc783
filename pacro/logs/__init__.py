"""Real robot logs: one reader per format, measured like a run, checked against the model.

Readers (:data:`FORMATS`) return a :class:`RobotLog` in pacro's conventions. :func:`measure_log`
gives it the record and metrics of a simulated run and :func:`save_log_run` its run folder;
:mod:`.dynamics` compares its torques with the model's and :mod:`.identify` fits joint friction,
armature and offsets to them.
"""

from __future__ import annotations

import os

from ..exceptions import UnknownNameError
from . import lab_wam, pacro_log
from ._base import RobotLog
from .corrections import Corrections, check_corrections
from .dynamics import DynamicsComparison, compare
from .identify import Identification, identify, residual_rms
from .measure import (
    LAB_PUBLISHED,
    ImportSettings,
    LogKinematics,
    LogModel,
    LogRun,
    estimate_start,
    measure_log,
)
from .output import format_log_run, save_log_run

FORMATS: dict[str, object] = {lab_wam.NAME: lab_wam, pacro_log.NAME: pacro_log}
"""Log readers by format name."""


def read_log(path: str | os.PathLike, format: str = "lab-wam") -> RobotLog:  # noqa: A002
    """Read a log with the reader of ``format``.

    Raises:
        UnknownNameError: Unknown format (lists the formats).
        LogFileError: The file is missing or malformed.
    """
    if format not in FORMATS:
        raise UnknownNameError("log format", format, FORMATS)
    return FORMATS[format].read(path)


__all__ = [
    "FORMATS",
    "LAB_PUBLISHED",
    "Corrections",
    "DynamicsComparison",
    "Identification",
    "ImportSettings",
    "LogKinematics",
    "LogModel",
    "LogRun",
    "RobotLog",
    "check_corrections",
    "compare",
    "estimate_start",
    "format_log_run",
    "identify",
    "measure_log",
    "read_log",
    "residual_rms",
    "save_log_run",
]
