"""Log paths on the command line: a file, or ``example:NAME`` for a log pacro ships."""

from __future__ import annotations

from pathlib import Path

import click


class LogPath(click.ParamType):
    """A log file's path; ``example:hold`` and ``example:eight`` name the shipped logs."""

    name = "LOG"

    def convert(self, value, param, ctx) -> Path:  # noqa: D102
        if isinstance(value, Path):
            return value
        from ..exceptions import UnknownNameError
        from ..logs import log_path

        try:
            return log_path(value)
        except UnknownNameError as e:
            self.fail(str(e), param, ctx)


LOG_PATH = LogPath()
