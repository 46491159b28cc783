"""Log and reference paths on the command line: a file, or ``example:NAME`` for one pacro ships."""

from __future__ import annotations

from pathlib import Path

import click


class LogPath(click.ParamType):
    """A log file's path; ``example:hold`` and ``example:eight`` name the shipped logs.

    Args:
        reference: The path is a reference's (``example:eight``: the eight's reference).
    """

    name = "LOG"

    def __init__(self, reference: bool = False) -> None:
        self.reference = reference
        if reference:
            self.name = "FILE"

    def convert(self, value, param, ctx) -> Path:  # noqa: D102
        if isinstance(value, Path):
            return value
        from ..exceptions import UnknownNameError
        from ..logs import log_path, reference_path

        try:
            return (reference_path if self.reference else log_path)(value)
        except UnknownNameError as e:
            self.fail(str(e), param, ctx)


LOG_PATH = LogPath()
REFERENCE_PATH = LogPath(reference=True)
