"""The ``pacro`` command line: thin wrappers that parse, call the library, print and write."""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from ._cli_errors import EXIT_FAILED, _handle_errors
from ._cli_run_options import plant_options, run_extras
from .models import MOUNTS, PRESETS, TORQUE_LIMITS, generate, preset_params
from .models import write_model_files as _write_model_files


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
    from .models import ModelOptions

    options = ModelOptions(pendulum_length, pendulum_mass, pendulum_radius, torque_limits,
                           None if friction == "none" else friction)  # fmt: skip
    return options.apply(preset_params(preset, mount))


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
    for line in report.matching:
        click.echo(f"  matched {line}")
    if report.discrepancies:
        click.echo(f"  {len(report.discrepancies)} static difference(s), in chain order:")
        for d in report.discrepancies:
            seen = {True: "the dynamics see it", False: "the dynamics of this chain do not see "
                    "it (a wrong file all the same)", None: "not in the free dynamics"}
            click.echo(f"    {d.description}  [{seen[d.observable]}]")  # fmt: skip
    if report.diagnosis:
        click.echo(f"  diagnosis: {report.diagnosis}")
    for note in report.notes:
        click.echo(f"  note: {note}")
    click.echo(f"  time: static {report.timings['static_s']:.3f} s, "
               f"{report.settings.samples} samples {report.timings['sampled_s']:.2f} s, "
               f"rollout {report.timings['rollout_s']:.2f} s")  # fmt: skip


def _plausibility(urdf: Path | None, mjcf: Path | None, json_path: Path | None) -> None:
    import json
    from dataclasses import asdict

    from ._io import write_atomic
    from .validate import check_mjcf, check_urdf

    report = check_urdf(urdf) if urdf is not None else check_mjcf(mjcf)
    click.echo(f"{report.source}: {'PLAUSIBLE' if report.passed else 'IMPLAUSIBLE'} (a "
               f"principal moment above {report.tolerance:g} x the largest its geometry "
               "allows is flagged)")  # fmt: skip
    click.echo(f"  {'body':<22} {'mass [kg]':>10} {'moment/bound':>12}  status")
    for b in report.bodies:
        click.echo(f"  {b.body:<22} {b.mass:>10.4g} {b.ratio:>12.3g}  "
                   f"{'ok' if b.plausible else 'IMPLAUSIBLE'}")  # fmt: skip
    for b in report.bodies:
        if not b.plausible:
            click.echo(f"  {b.description}")
    for line in report.skipped:
        click.echo(f"  skipped {line}")
    if json_path is not None:
        data = {**asdict(report), "passed": report.passed}
        write_atomic(json_path, json.dumps(data, indent=2, default=float))
        click.echo(f"wrote {json_path}")
    if not report.passed:
        click.get_current_context().exit(EXIT_FAILED)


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
@click.option("--strict", is_flag=True,
              help="Ignore the precision the files print (6 digits allow rounding).")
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
    strict: bool,
    json_path: Path | None,
) -> None:
    """Prove that a URDF and an MJCF describe the same robot (default: every built-in model).

    Exit 0 if every quantity is within tolerance, 1 on a mismatch, 2 on bad input.
    """
    import json

    from ._io import check_writable_file, write_atomic
    from .validate import (
        Tolerances,
        ValidationSettings,
        builtin_setups,
        validate_builtin,
        validate_files,
    )

    if json_path is not None:
        check_writable_file(json_path)
    if (urdf is None) != (mjcf is None):  # one file alone: is it physically plausible?
        if frames or joints:
            raise click.UsageError("--frame and --joint need both --urdf and --mjcf")
        _plausibility(urdf, mjcf, json_path)
        return
    settings = ValidationSettings(
        samples=samples,
        seed=seed,
        rollout_time=rollout_time,
        tolerances=Tolerances(atol=atol, rtol=rtol),
        strict=strict,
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


# -- closed-loop runs ------------------------------------------------------------------------


def run_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Options shared by the run commands."""
    from .control import CONTROLLERS, STRATEGIES
    from .models import CONFIGURATIONS

    opts = [
        click.option("--config", "configuration", type=click.Choice(list(CONFIGURATIONS)),
                     default="rotated", show_default=True, help="Initial configuration."),
        click.option("--preset", type=click.Choice(PRESETS), default="default",
                     show_default=True, help="Model preset."),
        click.option("--controller", type=click.Choice(CONTROLLERS), default="pmpc",
                     show_default=True, help="pmpc: preplanned MPC; mpc: plain MPC."),
        click.option("--horizon", type=click.IntRange(min=1), default=20, show_default=True,
                     help="MPC nodes H."),
        click.option("--factor", type=click.IntRange(min=1), default=4, show_default=True,
                     help="Integration factor f (node dt = f x 2 ms)."),
        click.option("--strategy", type=click.Choice(STRATEGIES), default="fast",
                     show_default=True, help="fast: pacro's; baseline: the report's solving."),
        click.option("--max-iterations", type=click.IntRange(min=1), default=None,
                     help="Solver iterations per control step (default: the strategy's)."),
        click.option("--deadline-budget/--no-deadline-budget", default=True,
                     show_default=True,
                     help="fast: cap each solve's iterations at what the solve-time model "
                          "predicts fits in 75 %% of the control period (deterministic)."),
        click.option("--deadline-guard", is_flag=True,
                     help="fast: stop a solve's iterations at 75 %% of the control period "
                          "by the clock (runs then depend on the machine's speed)."),
        click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=6.0,
                     show_default=True, help="Simulated time [s]."),
        click.option("--fall-angle", type=click.FloatRange(0, 180, min_open=True), default=45.0,
                     show_default=True, help="Tilt [deg] that counts as a fall."),
        click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
                     help="Write summary.json, run.npz and PNG plots here."),
        click.option("--no-plots", is_flag=True, help="With --out: skip the PNG plots."),
        click.option("--video", is_flag=True, help="With --out: also render run.mp4."),
    ]  # fmt: skip
    for opt in reversed(opts):
        func = opt(func)
    return plant_options(func)


def _execute(
    task,
    configuration: str,
    preset: str,
    controller: str,
    horizon: int,
    factor: int,
    strategy: str,
    max_iterations: int | None,
    deadline_budget: bool,
    deadline_guard: bool,
    duration: float,
    fall_angle: float,
    out_dir: Path | None,
    no_plots: bool,
    video: bool = False,
    **extra: Any,
) -> None:
    from ._io import check_writable_dir
    from .control import MpcSettings, RunConfig, run, save_run

    if video and out_dir is None:
        raise click.UsageError("--video needs --out DIR")
    if out_dir is not None:
        check_writable_dir(out_dir)
    config = RunConfig(
        configuration=configuration,
        preset=preset,
        controller=controller,
        mpc=MpcSettings(horizon=horizon, factor=factor, strategy=strategy,
                        max_iterations=max_iterations, deadline_budget=deadline_budget,
                        deadline_guard=deadline_guard),
        duration=duration,
        fall_angle_deg=fall_angle,
        **run_extras(extra),
    )
    result = run(task, config)
    m = result.metrics
    window = "last 0.6 s" if task.kind == "setpoint" else "whole run"
    rows = [
        ("task", result.summary()["task"] + " " + ", ".join(
            f"{k}={v}" for k, v in result.summary()["task_settings"].items())),
        ("controller", f"{controller} ({strategy}), H={horizon}, f={factor}, "
                       f"config={configuration}, preset={preset}"),
        (f"position error ({window})", f"{m.position_error_m:.4g} m"),
        (f"angle error ({window})", f"{m.angle_error_deg:.4g} deg"),
        ("fell", f"{'YES: ' + result.reason if result.fell else 'no'}"),
        ("solver time (online)", f"{m.solver_time_s:.3f} s over {m.solves} solves"),
        ("per solve median / p95 / max", f"{m.solve_time_median_s * 1e3:.2f} / "
         f"{m.solve_time_p95_s * 1e3:.2f} / {m.solve_time_max_s * 1e3:.2f} ms"),
        ("iterations per solve", f"{m.iterations_mean:.2f} (at most "
                                 f"{result.config.mpc.iterations})"),
        ("deadline misses", f"{m.deadline_misses} (deadline {m.deadline_s * 1e3:.0f} ms)"
                            + (f", {m.deadline_cuts} solves cut by the guard"
                               if deadline_guard else "")),
        ("real-time factor", f"{m.real_time_factor:.2f}"),
        ("torque rate J1..J4", " / ".join(f"{v:.3g}" for v in m.torque_rate_nm)
         + " N m per step (mean |delta tau|)"),
        ("torque saturation J1..J4", " / ".join(f"{100 * v:.2g} %" for v in
                                                m.torque_saturation) + " of steps"),
        ("preplan time (offline)", f"{result.preplan_time_s:.3f} s"),
    ]  # fmt: skip
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        click.echo(f"{name:<{width}}  {value}")
    if out_dir is not None:
        from .viz import render_run, write_run_page

        for path in save_run(result, out_dir, plots=not no_plots):
            click.echo(f"wrote {path}")
        if video:
            click.echo(f"wrote {render_run(out_dir)}")
        click.echo(f"wrote {write_run_page(out_dir)}")
    if result.fell:
        click.get_current_context().exit(EXIT_FAILED)


_RAMP = click.option("--ramp", "ramp_time", type=click.FloatRange(min=0), default=0.0,
                     show_default=True, help="Smooth ramp-in time [s].")  # fmt: skip


@main.command("run-setpoint")
@click.option("--direction", type=click.Choice(["x", "y", "z"]), default="x", show_default=True)
@click.option(
    "--distance",
    type=click.FloatRange(min=0),
    default=0.1,
    show_default=True,
    help="Step length [m].",
)
@click.option("--orientation", type=click.Choice(["-1", "1"]), default="-1", show_default=True)
@run_options
@_handle_errors
def run_setpoint(direction: str, distance: float, orientation: str, **opts: Any) -> None:
    """Reach a setpoint relative to the initial tip while balancing (report experiment 1).

    The defaults are the report's headline experiment: PMPC, rotated, (x, 0.1, -1), f=4, H=20.
    """
    from .control import SetpointTask

    _execute(SetpointTask(direction, distance, int(orientation)), **opts)


@main.command("run-circle")
@click.option("--radius", type=float, default=0.1, show_default=True, help="Radius [m].")
@click.option(
    "--omega",
    type=int,
    default=4,
    show_default=True,
    help="Revolutions in the run; the sign sets the direction.",
)
@click.option("--plane", type=click.Choice(["xz", "xy", "yz"]), default="xz", show_default=True)
@_RAMP
@run_options
@_handle_errors
def run_circle(radius: float, omega: int, plane: str, ramp_time: float, **opts: Any) -> None:
    """Follow a circle through the initial tip (report experiment 2)."""
    from .control import CircleTask

    _execute(CircleTask(radius, omega, plane, ramp_time), **opts)


@main.command("run-spiral")
@click.option("--radius", type=float, default=0.1, show_default=True, help="Radius [m].")
@click.option(
    "--height", type=float, default=0.12, show_default=True, help="Peak height at half time [m]."
)
@click.option(
    "--omega",
    type=int,
    default=2,
    show_default=True,
    help="Revolutions in the run; the sign sets the direction.",
)
@click.option("--plane", type=click.Choice(["xy", "xz", "yz"]), default="xy", show_default=True)
@_RAMP
@run_options
@_handle_errors
def run_spiral(
    radius: float, height: float, omega: int, plane: str, ramp_time: float, **opts: Any
) -> None:
    """Follow a spiral through the initial tip (report experiment 2)."""
    from .control import SpiralTask

    _execute(SpiralTask(radius, height, omega, plane, ramp_time), **opts)


@main.command("run-figure-eight")
@click.option("--radius", type=float, default=0.1, show_default=True, help="Half width [m].")
@click.option("--omega", type=int, default=2, show_default=True, help="Loops in the run.")
@click.option("--plane", type=click.Choice(["xz", "xy", "yz"]), default="xz", show_default=True)
@_RAMP
@run_options
@_handle_errors
def run_figure_eight(radius: float, omega: int, plane: str, ramp_time: float, **opts: Any) -> None:
    """Follow a figure eight through the initial tip."""
    from .control import FigureEightTask

    _execute(FigureEightTask(radius, omega, plane, ramp_time), **opts)


@main.command("run-trajectory")
@click.argument("file", type=click.Path(path_type=Path))
@click.option(
    "--relative",
    is_flag=True,
    help="Positions are offsets from the initial tip (default: world positions).",
)
@run_options
@_handle_errors
def run_trajectory(file: Path, relative: bool, **opts: Any) -> None:
    """Follow a user trajectory: a CSV (header allowed) or NPY file of t, x, y, z rows."""
    from .control import FileTask
    from .control.trajectories import load_trajectory

    load_trajectory(file)  # validate the file before any planning
    _execute(FileTask(str(file), relative), **opts)


# -- benchmarks -------------------------------------------------------------------------------


def _int_list(value: str, option: str) -> list[int]:
    try:
        items = [int(v) for v in value.split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"{value!r} is not a comma-separated list of integers",
                                 param_hint=option) from None  # fmt: skip
    if not items or min(items) < 1:
        raise click.BadParameter(f"{value!r}: give integers >= 1", param_hint=option)
    return items


@main.group()
def benchmark() -> None:
    """Benchmarks that print and record figures."""


@benchmark.command("speed")
@click.option("--horizons", default="5,10,20", show_default=True, help="MPC horizons H.")
@click.option("--factors", default="1,2,4", show_default=True, help="Integration factors f.")
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Parallel runs, each pinned to its own core.",
)
@click.option(
    "--extra/--no-extra",
    default=True,
    show_default=True,
    help="Also run the circle and spiral (fast, H=20, f=4).",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("benchmarks/results"),
    show_default=True,
    help="Directory for speed.json and speed.md.",
)
@click.option(
    "--duration",
    type=click.FloatRange(min=0, min_open=True),
    default=6.0,
    show_default=True,
    help="Simulated time of each run [s].",
)
@_handle_errors
def benchmark_speed(
    horizons: str, factors: str, workers: int, extra: bool, duration: float, out_dir: Path
) -> None:
    """Fast strategy vs the report's baseline: per-solve times, deadline misses, speed-ups."""
    import json
    import shlex

    from ._io import write_atomic
    from .experiments.speed import run_speed_benchmark, speed_cases, speed_markdown

    cases = speed_cases(
        _int_list(horizons, "--horizons"),
        _int_list(factors, "--factors"),
        extra=("pmpc-circle", "pmpc-spiral") if extra else (),
        duration=duration,
    )

    def progress(row: dict) -> None:
        click.echo(
            f"{row['task']:<14} {row['strategy']:<8} H={row['horizon']:<2} "
            f"f={row['factor']} solver {row['solver_time_s']:.3f} s, max solve "
            f"{1e3 * (row['solve_time_max_s'] or 0):.2f} ms, misses "
            f"{row['deadline_misses']}, error {row['position_error_m']:.3e} m, "
            f"fell {row['fell']}"
        )

    rows = run_speed_benchmark(cases, workers, progress)
    command = (
        f"pacro benchmark speed --horizons {shlex.quote(horizons)} --factors "
        f"{shlex.quote(factors)} --workers {workers} {'--extra' if extra else '--no-extra'} "
        f"--duration {duration:g} --out {shlex.quote(str(out_dir))}"
    )
    table = speed_markdown(rows)
    write_atomic(out_dir / "speed.json", json.dumps(rows, indent=2, default=float) + "\n")
    write_atomic(out_dir / "speed.md", f"<!-- produced by `{command}` -->\n\n{table}\n")
    click.echo(table)
    click.echo(f"wrote {out_dir / 'speed.json'}\nwrote {out_dir / 'speed.md'}")


from ._cli_sweep import sweep  # noqa: E402  (needs main's helpers; registered last)
from ._cli_viz import render, view  # noqa: E402

main.add_command(sweep)
main.add_command(render)
main.add_command(view)

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
