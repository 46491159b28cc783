"""``pacro build-models``: write the URDF and MJCF of one setup."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from ..models import FRICTIONS, MOUNTS, PRESETS, TORQUE_LIMITS, generate, preset_params
from ..models import write_model_files as _write_model_files
from ._errors import _handle_errors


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
        click.option("--friction", type=click.Choice(FRICTIONS), default="none",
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
    from ..models import ModelOptions

    options = ModelOptions(pendulum_length, pendulum_mass, pendulum_radius, torque_limits,
                           None if friction == "none" else friction)  # fmt: skip
    return options.apply(preset_params(preset, mount))


@click.command("build-models")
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
