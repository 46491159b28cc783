"""``pacro run-*``: one closed-loop run (setpoint, circle, spiral, figure eight, file)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from ..models import PRESETS
from ._choices import RegistryChoice, names_of
from ._errors import EXIT_FAILED, _handle_errors
from ._paths import LOG_PATH, REFERENCE_PATH
from ._run_options import RunCommand, run_extras, settings_params


class _DelayType(click.ParamType):
    name = "STEPS|measured|drawn"

    def convert(self, value, param, ctx):  # noqa: D102
        from ..control.delays import parse_compute_delay
        from ..exceptions import ParameterError

        try:
            choice = parse_compute_delay(value)
        except ParameterError:
            self.fail(f"{value!r}: give steps >= 0, 'measured' or 'drawn'", param, ctx)
        return value if choice.measured else choice.steps


_DELAY = _DelayType()


def run_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Options shared by the run commands."""
    from ..models import CONFIGURATIONS

    opts = [
        click.option("--config", "configuration", type=click.Choice(list(CONFIGURATIONS)),
                     default="rotated", show_default=True, help="Initial configuration."),
        click.option("--preset", type=click.Choice(PRESETS), default="default",
                     show_default=True, help="Model preset."),
        click.option("--controller", type=RegistryChoice(names_of("control", "CONTROLLERS")),
                     default="pmpc",
                     show_default=True,
                     help="pmpc: preplanned MPC; mpc: plain MPC; lqr: the lab's gains along "
                          "PMPC's plan; lab-lqr: the lab's LQR as it ran (its plan, weights, "
                          "one torque per f steps)."),
        click.option("--horizon", type=click.IntRange(min=1), default=20, show_default=True,
                     help="MPC nodes H."),
        click.option("--factor", type=click.IntRange(min=1), default=4, show_default=True,
                     help="Integration factor f (node dt = f x 2 ms)."),
        click.option("--strategy", type=RegistryChoice(names_of("control", "STRATEGIES")),
                     default="fast",
                     show_default=True, help="fast: pacro's; baseline: the report's solving."),
        click.option("--beta", type=click.FloatRange(min=0, min_open=True), default=1.0,
                     show_default=True,
                     help="PMPC: scale of the plan's tilt that bounds the online tilt."),
        click.option("--pmpc-formulation",
                     type=RegistryChoice(names_of("control", "PMPC_FORMULATIONS")),
                     default="pacro", show_default=True,
                     help="PMPC's tilt costs: pacro (upright cost, terminal pull, barrier) or "
                          "report (only the clipped barrier at beta x the plan's tilt)."),
        click.option("--compute-delay", type=_DELAY, default="0", show_default=True,
                     help="Steps (2 ms) from the state a solve starts from to when its torques "
                          "act; 'measured': each solve's own wall time; 'drawn': a seeded draw "
                          "from the committed measured solve times (replayable; the rig's). "
                          "Meanwhile the previous solution acts (at most (H - 1) x f)."),
        click.option("--rig", type=RegistryChoice(names_of("rig", "RIG_PRESETS")), default=None,
                     help="A real setup's sensing, friction and delays (lab: the lab's WAM); "
                          "options given beside it win."),
        click.option("--max-iterations", type=click.IntRange(min=1), default=None,
                     help="Solver iterations per control step (default: the strategy's)."),
        click.option("--deadline-budget/--no-deadline-budget", default=True,
                     show_default=True,
                     help="fast: cap each solve's iterations at what the solve-time model "
                          "predicts fits in 75 % of the control period (deterministic)."),
        click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=6.0,
                     show_default=True, help="Simulated time [s]."),
        click.option("--start-from", "start_log", type=LOG_PATH,
                     default=None, metavar="LOG",
                     help="Start from a real log's first sample (its joints and pendulum, in "
                          "pacro's conventions) instead of the configuration's posture."),
        click.option("--start-format", type=RegistryChoice(names_of("logs", "FORMATS")),
                     default="lab-wam", show_default=True, help="Format of the --start-from log."),
        click.option("--fall-angle", type=click.FloatRange(0, 180, min_open=True), default=45.0,
                     show_default=True, help="Tilt [deg] that counts as a fall."),
        click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
                     help="Write summary.json, run.npz and PNG plots here."),
        click.option("--no-plots", is_flag=True, help="With --out: skip the PNG plots."),
        click.option("--video", is_flag=True, help="With --out: also render run.mp4."),
        click.option("--rerun", "rerun_file", type=click.Path(dir_okay=False, path_type=Path),
                     default=None,
                     help="Also write a Rerun recording (FILE.rrd; extra 'rerun'): truth vs "
                          "estimate, markers, target, tip, torques."),
        click.option("--show-settings", is_flag=True,
                     help="Print the resolved settings (JSON) and exit without running."),
        click.option("--settings", "settings_file", type=click.Path(path_type=Path),
                     default=None, metavar="FILE",
                     help="Run from a summary.json, a sweep record or --show-settings output; "
                          "options given here override it."),
    ]  # fmt: skip
    for opt in reversed(opts):
        func = opt(func)
    return func


# Options whose change makes the strategy resolve the run again.
_RESOLVING = ("controller", "horizon", "factor", "strategy", "deadline_budget", "beta",
              "pmpc_formulation", "compute_delay", "rig")
_RUN_LEVEL = {"configuration": "configuration", "preset": "preset", "duration": "duration",
              "fall_angle": "fall_angle_deg"}  # fmt: skip


def _run_option_names() -> set[str]:
    """Names of the options :func:`run_options` adds (the rest of a command's are its task's)."""
    return {p.name for p in run_options(lambda **_: None).__click_params__} | {
        p.name for p in settings_params()}


def _given(ctx: click.Context) -> set[str]:
    """Names of the parameters given on the command line (or the environment)."""
    from click.core import ParameterSource

    return {p.name for p in ctx.command.params
            if ctx.get_parameter_source(p.name) not in (ParameterSource.DEFAULT, None)}


def _request(o: dict[str, Any], settings=None):
    """The RunConfig the options ask for (on top of a file's settings, if given)."""
    from ..control import MpcSettings, RunConfig
    from ..control.delays import delay_fields

    base = {} if settings is None else {
        "configuration": settings.configuration, "preset": settings.preset,
        "duration": settings.duration, "fall_angle_deg": settings.fall_angle_deg,
        "model": settings.model, "plant": settings.plant, "sensing": settings.sensing,
        "disturbances": settings.disturbances, "initial_q": settings.initial_q}  # fmt: skip
    mpc = MpcSettings(horizon=o["horizon"], factor=o["factor"], strategy=o["strategy"],
                      max_iterations=o["max_iterations"], deadline_budget=o["deadline_budget"],
                      angle_beta=o["beta"], pmpc_formulation=o["pmpc_formulation"],
                      **delay_fields(o["compute_delay"]))
    return RunConfig(**{"configuration": o["configuration"], "preset": o["preset"],
                        "duration": o["duration"], "fall_angle_deg": o["fall_angle"],
                        "initial_q": o.get("initial_q"), **run_extras(o), **base},
                     controller=o["controller"], mpc=mpc)  # fmt: skip


def _from_file(task, o: dict[str, Any], given: set[str], task_params: set[str]):
    """Task and settings of ``--settings FILE`` with the options given on top."""
    from dataclasses import replace

    from ..control import load_settings, resolve_run
    from ..control.replay import with_fields
    from ._run_options import option_fields

    file_task, settings = load_settings(o["settings_file"])
    if not given & task_params:
        if type(file_task) is not type(task):
            raise click.UsageError(f"{o['settings_file']} holds a {file_task.kind} run of "
                                   f"{type(file_task).__name__}; run it with its own command")
        task = file_task
    changes = {field: o[opt] for opt, field in _RUN_LEVEL.items() if opt in given}
    new = run_extras(o)
    for opt, (group, field) in option_fields().items():
        if opt in given:
            current = changes.get(group, getattr(settings, group))
            changes[group] = replace(current, **{field: getattr(new[group], field)})
    settings = with_fields(settings, **changes)
    if given & set(_RESOLVING) or task.kind != settings.task_kind:
        # What the strategy decides depends on these: resolve again from the file's run.
        mpc = settings.mpc
        for opt, value in (("horizon", mpc.horizon), ("factor", mpc.factor),
                           ("strategy", settings.strategy),
                           ("controller", settings.controller), ("beta", mpc.angle_beta),
                           ("pmpc_formulation", mpc.pmpc_formulation)):  # fmt: skip
            if opt not in given:
                o[opt] = value
        if "max_iterations" not in given:
            o["max_iterations"] = None
        return task, resolve_run(task, _request(o, settings))
    if "max_iterations" in given:
        solver = replace(settings.mpc.solver, max_iterations=o["max_iterations"],
                         iterations_rule="given")  # fmt: skip
        settings = replace(settings, mpc=replace(settings.mpc, solver=solver))
    return task, settings


def _preset_options(name: str) -> dict[str, Any]:
    """A rig preset's overrides as the values of the options that set those fields."""
    from ..control.delays import preset_delay
    from ..rig import get_preset
    from ._run_options import option_fields

    option_of = {field: opt for opt, field in option_fields().items()}
    out = {option_of[(group, field)]: value for group, field, value in
           get_preset(name).overrides if group != "mpc"}  # fmt: skip
    delay = preset_delay(get_preset(name).overrides)
    return out if delay is None else {**out, "compute_delay": delay}


def _execute(task, **o: Any) -> None:
    import json

    from .._io import check_writable_dir
    from ..control import format_summary, resolve_run, run, save_run, settings_record

    ctx = click.get_current_context()
    given = _given(ctx)
    task_params = {p.name for p in ctx.command.params} - _run_option_names()
    if o["rig"] is not None:  # the preset's values, under the options given beside it
        o = {**o, **{k: v for k, v in _preset_options(o["rig"]).items() if k not in given}}
    if o["start_log"] is not None:
        o = {**o, "initial_q": _log_start(o["start_log"], o["start_format"], o["configuration"])}
    out_dir, video = o["out_dir"], o["video"]
    if video and out_dir is None:
        raise click.UsageError("--video needs --out DIR")
    if o["settings_file"] is not None:
        task, settings = _from_file(task, dict(o), given, task_params)
    else:
        settings = resolve_run(task, _request(o))
    if o["show_settings"]:
        click.echo(json.dumps(settings_record(task, settings), indent=2, default=float))
        return
    if out_dir is not None:
        check_writable_dir(out_dir)
    rerun_file = o["rerun_file"]
    if rerun_file is not None:
        from .._io import check_writable_file
        from ..viz.rerun import check_rerun

        if rerun_file.suffix != ".rrd":
            raise click.BadParameter(f"{rerun_file}: give a FILE.rrd", param_hint="--rerun")
        check_writable_file(rerun_file)
        check_rerun()
    from ..experiments import host_probe_ms

    probe = host_probe_ms() if out_dir is not None else None
    from ._progress import progress_bar

    with progress_bar("simulating", "step") as progress:
        result = run(task, settings, progress=progress)
    click.echo(format_summary(result))
    if out_dir is not None:
        from ..viz import render_run, write_run_page

        for path in save_run(result, out_dir, plots=not o["no_plots"], host_probe_ms=probe):
            click.echo(f"wrote {path}")
        if video:
            with progress_bar("rendering", "frame") as progress:
                click.echo(f"wrote {render_run(out_dir, progress=progress)}")
        click.echo(f"wrote {write_run_page(out_dir)}")
    if rerun_file is not None:
        from ..viz.rerun import write_rerun

        click.echo(f"wrote {write_rerun(result, rerun_file)}")
    from ..runs import FAILED_OUTCOMES

    if result.outcome in FAILED_OUTCOMES:
        ctx.exit(EXIT_FAILED)


_RAMP = click.option("--ramp", "ramp_time", type=click.FloatRange(min=0), default=0.0,
                     show_default=True, help="Smooth ramp-in time [s].")  # fmt: skip


@click.command("run-setpoint", cls=RunCommand)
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
    from ..control import SetpointTask

    _execute(SetpointTask(direction, distance, int(orientation)), **opts)


@click.command("run-circle", cls=RunCommand)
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
    from ..control import CircleTask

    _execute(CircleTask(radius, omega, plane, ramp_time), **opts)


@click.command("run-spiral", cls=RunCommand)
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
    from ..control import SpiralTask

    _execute(SpiralTask(radius, height, omega, plane, ramp_time), **opts)


@click.command("run-figure-eight", cls=RunCommand)
@click.option("--radius", type=float, default=0.1, show_default=True, help="Half width [m].")
@click.option("--omega", type=int, default=2, show_default=True, help="Loops in the run.")
@click.option("--plane", type=click.Choice(["xz", "xy", "yz"]), default="xz", show_default=True)
@_RAMP
@run_options
@_handle_errors
def run_figure_eight(radius: float, omega: int, plane: str, ramp_time: float, **opts: Any) -> None:
    """Follow a figure eight through the initial tip."""
    from ..control import FigureEightTask

    _execute(FigureEightTask(radius, omega, plane, ramp_time), **opts)


def _log_start(path: Path, fmt: str, configuration: str) -> tuple[float, ...]:
    """The first sample of a real log as an initial state: its joints and hinge angles."""
    from ..logs import read_log, start_state

    return start_state(read_log(path, fmt), configuration)


@click.command("run-trajectory", cls=RunCommand)
@click.argument("file", type=click.Path(path_type=Path), required=False)
@click.option(
    "--relative",
    is_flag=True,
    help="Positions are offsets from the initial tip (default: world positions).",
)
@click.option("--reference", type=REFERENCE_PATH, default=None,
              help="A reference file instead of FILE (see --format; example:eight: the lab's).")
@click.option("--format", "fmt", type=RegistryChoice(names_of("tasks", "REFERENCE_FORMATS")),
              default="rows",
              show_default=True, help="rows: t, x, y, z (CSV or NPY); lab-wam: the lab's "
                                      "reference npz (column 0, 8 ms, offsets, looped).")
@click.option("--loops", type=click.IntRange(1), default=4, show_default=True,
              help="Plays of a lab-wam reference in a row.")
@run_options
@_handle_errors
def run_trajectory(file: Path | None, relative: bool, reference: Path | None, fmt: str,
                   loops: int, **opts: Any) -> None:  # fmt: skip
    """Follow a user trajectory: a file of t, x, y, z rows, or a lab reference.

    FILE is a CSV (header allowed) or NPY of t, x, y, z rows; --reference REF --format lab-wam
    reads the lab's reference npz (column 0, 8 ms, offsets from the initial tip, looped).
    """
    from ..control import FileTask
    from ..tasks import load_reference

    if (file is None) == (reference is None):
        raise click.UsageError("give the trajectory as FILE or as --reference REF, not both")
    path = file if file is not None else reference
    task = FileTask(str(path), relative or fmt == "lab-wam", format=fmt, loops=loops)
    load_reference(path, fmt, loops)  # validate the file before any planning
    _execute(task, **opts)
