"""Error handling shared by the CLI modules: one line and an exit code, no traceback."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import click

from ..exceptions import InputError, PacroError

EXIT_OK, EXIT_FAILED, EXIT_INPUT = 0, 1, 2


def _handle_errors(func: Callable[..., Any]) -> Callable[..., Any]:
    """Turn library errors into a one-line message and an exit code (2 input, 1 failure)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        ctx = click.get_current_context()
        verbose = bool(ctx.find_root().params.get("verbose"))
        try:
            return func(*args, **kwargs)
        except PacroError as e:
            if verbose:
                raise
            click.echo(f"error: {e}", err=True)
            ctx.exit(EXIT_INPUT if isinstance(e, InputError) else EXIT_FAILED)

    return wrapper
