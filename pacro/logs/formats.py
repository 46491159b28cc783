"""The log formats pacro reads, by name: one line each.

A new format is one module with a ``read(path) -> RobotLog`` (arrays in the file's
convention through :func:`~pacro.logs._base.build_log`) plus one line in :data:`FORMATS`;
``pacro log import --format``, ``validate-log``, ``identify`` and ``--start-format`` read
this registry.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

from .._registry import lookup
from . import lab_wam, pacro_log, pacro_mcap
from ._base import RobotLog


@dataclass(frozen=True)
class LogFormat:
    """A registered log format.

    Attributes:
        read: Reads a file of this format into pacro's conventions.
        reference_format: The reference format its tracking logs come with
            (:data:`pacro.tasks.REFERENCE_FORMATS`).
    """

    read: Callable[[str | os.PathLike], RobotLog]
    reference_format: str = "rows"


FORMATS: dict[str, LogFormat] = {
    lab_wam.NAME: LogFormat(lab_wam.read, reference_format="lab-wam"),
    pacro_log.NAME: LogFormat(pacro_log.read),
    pacro_mcap.NAME: LogFormat(pacro_mcap.read),
}
"""Log readers by format name."""


def read_log(path: str | os.PathLike, format: str = "lab-wam") -> RobotLog:  # noqa: A002
    """Read a log with the reader of ``format``.

    Raises:
        UnknownNameError: Unknown format (lists the formats).
        LogFileError: The file is missing or malformed.
    """
    return lookup(FORMATS, "log format", format).read(path)
