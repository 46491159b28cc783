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


def _parse_pairs(values: tuple[str, ...], option: str) -> list[tuple[str, str]]:
    pairs = []
    for value in values:
        left, sep, right = value.partition("=")
        if not sep or not left or not right:
            raise click.BadParameter(f"{value!r} is not of the form URDF_NAME=MJCF_NAME",
                                     param_hint=option)  # fmt: skip
        pairs.append((left, right))
    return pairs


def _print_report(report) -> None:
    click.echo(f"{report.urdf}  vs  {report.mjcf}: {'PASS' if report.passed else 'FAIL'}")
    click.echo(f"  {'quantity':<20} {'group':<8} {'max error':>10} {'mean error':>10} "
               f"{'tolerance':>10}  {'worst':<18} status")  # fmt: skip
    for r in report.results:
        click.echo(
            f"  {r.quantity:<20} {r.group:<8} {r.max_error:>10.3g} {r.mean_error:>10.3g} "
            f"{r.tolerance:>10.3g}  {r.worst_item:<18} {'ok' if r.passed else 'FAIL'}"
        )
        if r.group == "rollout":
            click.echo(f"      {r.detail}")
    if report.diagnosis:
        click.echo(f"  diagnosis: {report.diagnosis}")
    for note in report.notes:
        click.echo(f"  note: {note}")
    click.echo(f"  time: static {report.timings['static_s']:.3f} s, "
               f"{report.settings.samples} samples {report.timings['sampled_s']:.2f} s, "
               f"rollout {report.timings['rollout_s']:.2f} s")  # fmt: skip


@main.command("validate-models")
@click.option("--urdf", type=click.Path(path_type=Path), help="URDF file (with --mjcf).")
@click.option("--mjcf", type=click.Path(path_type=Path), help="MJCF file (with --urdf).")
@click.option(
    "--frame",
    "frames",
    multiple=True,
    metavar="URDF_NAME=MJCF_NAME",
    help="Frame pair to compare (MJCF site or body); repeatable.",
)
@click.option(
    "--joint",
    "joints",
    multiple=True,
    metavar="URDF_NAME=MJCF_NAME",
    help="Joint mapping where names differ; repeatable.",
)
@click.option("--samples", type=click.IntRange(min=1), default=10000, show_default=True)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option(
    "--rollout-time",
    type=click.FloatRange(min=0),
    default=1.0,
    show_default=True,
    help="Open-loop rollout duration [s] (0: none).",
)
@click.option("--atol", type=click.FloatRange(min=0), default=1e-9, show_default=True)
@click.option("--rtol", type=click.FloatRange(min=0), default=1e-9, show_default=True)
@click.option(
    "--json",
    "json_path",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the full report(s) as JSON.",
)
@_handle_errors
def validate_models(
    urdf: Path | None,
    mjcf: Path | None,
    frames: tuple[str, ...],
    joints: tuple[str, ...],
    samples: int,
    seed: int,
    rollout_time: float,
    atol: float,
    rtol: float,
    json_path: Path | None,
) -> None:
    """Prove that a URDF and an MJCF describe the same robot (default: every built-in model).

    Exit 0 if every quantity is within tolerance, 1 on a mismatch, 2 on bad input.
    """
    import json

    from .models import write_atomic
    from .validate import (
        Tolerances,
        ValidationSettings,
        builtin_setups,
        validate_builtin,
        validate_files,
    )

    if (urdf is None) != (mjcf is None):
        raise click.UsageError("--urdf and --mjcf go together")
    settings = ValidationSettings(
        samples=samples,
        seed=seed,
        rollout_time=rollout_time,
        tolerances=Tolerances(atol=atol, rtol=rtol),
    )
    if urdf is None:
        if frames or joints:
            raise click.UsageError("--frame and --joint need --urdf and --mjcf")
        reports = [validate_builtin(p, settings) for p in builtin_setups()]
    else:
        reports = [
            validate_files(
                str(urdf),
                str(mjcf),
                frames=_parse_pairs(frames, "--frame"),
                joint_map=dict(_parse_pairs(joints, "--joint")),
                settings=settings,
            )
        ]
    for report in reports:
        _print_report(report)
    if json_path is not None:
        data = [r.to_dict() for r in reports]
        write_atomic(
            json_path, json.dumps(data if len(data) > 1 else data[0], indent=2, default=float)
        )
        click.echo(f"wrote {json_path}")
    if not all(r.passed for r in reports):
        click.get_current_context().exit(EXIT_FAILED)
    # fmt: skip


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
