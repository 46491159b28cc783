"""The ``pacro`` command line: thin wrappers that parse, call the library, print and write."""

from __future__ import annotations

import functools
import logging
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from .exceptions import InputError, PacroError
from .models import MOUNTS, PRESETS, TORQUE_LIMITS, PendulumParams, generate, preset_params
from .models import write_model_files as _write_model_files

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


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--verbose", "-v", is_flag=True, help="Log progress and show tracebacks.")
@click.version_option(package_name="pacro")
def main(verbose: bool) -> None:
    """Pendulum acrobatics: a Barrett WAM balancing a spherical pendulum."""
    logging.basicConfig(
        level=logging.INFO if verbose else logging.WARNING, format="%(levelname)s %(message)s"
    )


def model_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Options that choose a model: preset, mount and the pendulum parameters."""
    opts = [
        click.option("--preset", type=click.Choice(PRESETS), default="default", show_default=True,
                     help="default: Barrett COM inertias; report: the report's files, mistakes "
                          "included."),
        click.option("--pendulum-length", type=float, default=None, help="Pendulum length [m]."),
        click.option("--pendulum-mass", type=float, default=None, help="Pendulum mass [kg]."),
        click.option("--pendulum-radius", type=float, default=None, help="Pendulum radius [m]."),
        click.option("--torque-limits", type=click.Choice(sorted(TORQUE_LIMITS)), default=None,
                     help="Source of the J1..J4 torque limits (default: the preset's)."),
        click.option("--friction", type=click.Choice(["none", "identified"]), default="none",
                     show_default=True, help="Joint friction: none, or identified on the WAM."),
    ]  # fmt: skip
    for opt in reversed(opts):
        func = opt(func)
    return func


def params_from_options(
    mount: str,
    preset: str,
    pendulum_length: float | None,
    pendulum_mass: float | None,
    pendulum_radius: float | None,
    torque_limits: str | None,
    friction: str,
):
    """Build :class:`~pacro.models.WamParams` from the CLI model options."""
    from dataclasses import replace

    from .models import IDENTIFIED_FRICTION

    params = preset_params(preset, mount)
    pend = params.pendulum
    changes = {
        k: v
        for k, v in (
            ("length", pendulum_length),
            ("mass", pendulum_mass),
            ("radius", pendulum_radius),
        )
        if v is not None
    }
    if changes:
        params = replace(params, pendulum=PendulumParams(**{**pend.__dict__, **changes}))
    if torque_limits:
        params = replace(params, torque_limits=TORQUE_LIMITS[torque_limits])
    if friction == "identified":
        params = replace(
            params, damping=IDENTIFIED_FRICTION["damping"], friction=IDENTIFIED_FRICTION["coulomb"]
        )
    return params  # fmt: skip


@main.command("build-models")
@click.option("--mount", type=click.Choice(MOUNTS), default="standard", show_default=True)
@model_options
@click.option("--out", "out_dir", required=True, help="Output directory.",
              type=click.Path(file_okay=False, path_type=Path))  # fmt: skip
@_handle_errors
def build_models(mount: str, out_dir: Path, **model_opts: Any) -> None:
    """Write the URDF, the robot MJCF and the scene MJCF of one setup."""
    params = params_from_options(mount, **model_opts)
    files = generate(params)
    for path in _write_model_files(files, out_dir):
        click.echo(f"wrote {path}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
