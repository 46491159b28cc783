"""``pacro sweep``: thin commands over :mod:`pacro.experiments` (parse, run, print, write)."""

from __future__ import annotations

import functools
import shlex
import signal
import sys
import time
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import click

from ._errors import _handle_errors


def _split(value: str, option: str) -> list[str]:
    items = [v.strip() for v in value.split(",") if v.strip()]
    if not items:
        raise click.BadParameter(f"{value!r} is an empty list", param_hint=option)
    return items


def _choices(value: str, option: str, choices: Sequence[str]) -> list[str]:
    items = _split(value, option)
    bad = [v for v in items if v not in choices]
    if bad:
        raise click.BadParameter(f"unknown {', '.join(map(repr, bad))}; choose from "
                                 f"{', '.join(choices)}", param_hint=option)  # fmt: skip
    return items


def _numbers(value: str, option: str, kind: type, minimum: float | None = None,
             exclusive: bool = False) -> list:  # fmt: skip
    try:
        items = [kind(v) for v in _split(value, option)]
    except ValueError:
        noun = "integers" if kind is int else "numbers"
        raise click.BadParameter(f"{value!r} is not a comma-separated list of {noun}",
                                 param_hint=option) from None  # fmt: skip
    for v in items:
        if v != v or v in (float("inf"), float("-inf")):
            raise click.BadParameter(f"{v} is not a finite number", param_hint=option)
        if minimum is not None and (v <= minimum if exclusive else v < minimum):
            raise click.BadParameter(f"{v} must be {'>' if exclusive else '>='} {minimum}",
                                     param_hint=option)  # fmt: skip
    return items


def _setpoints(values: tuple[str, ...]) -> list[tuple[str, float, int]]:
    out = []
    for value in values:
        parts = [p.strip() for p in value.split(",")]
        try:
            from ..tasks.trajectories import direction_vector

            d, dist, o = parts[0], float(parts[1]), int(parts[2])
            direction_vector(d)
            if len(parts) != 3 or o not in (-1, 1) or not dist > 0:
                raise ValueError
        except (ValueError, IndexError, KeyError):
            raise click.BadParameter(f"{value!r}: give DIRECTION,DISTANCE,ORIENTATION, e.g. "
                                     "x,0.1,-1 (direction x|y|z or a unit vector ux/uy/uz, "
                                     "distance > 0 m, orientation -1|1)",
                                     param_hint="--task") from None  # fmt: skip
        out.append((d, dist, o))
    return out


def _common(func: Callable[..., Any]) -> Callable[..., Any]:
    """Options shared by the sweep commands."""
    from ..models import PRESETS, REPORT_CONFIGURATIONS
    from ._choices import LazyOption, names_of

    controllers, strategies = names_of("control", "CONTROLLERS"), names_of("control", "STRATEGIES")
    formulations = names_of("control", "PMPC_FORMULATIONS")
    opts = [
        # The grids' default: pacro's controllers (the lab's LQR as it ran has its own sweep,
        # pacro twin).
        click.option("--controller", "controllers", cls=LazyOption,
                     default=lambda: ",".join(reversed([c for c in controllers()
                                                        if c != "lab-lqr"])),
                     show_default=True, help=lambda: f"List of {', '.join(controllers())}."),
        click.option("--config", "configurations", default=",".join(REPORT_CONFIGURATIONS),
                     show_default=True, help="List of initial configurations."),
        click.option("--strategy", "strategies", cls=LazyOption, default="fast",
                     show_default=True, help=lambda: f"List of {', '.join(strategies())}."),
        click.option("--preset", "presets", default="default", show_default=True,
                     help=f"List of {', '.join(PRESETS)}."),
        click.option("--beta", "betas", default="1.0", show_default=True,
                     help="PMPC: list of angle-bound scales."),
        click.option("--pmpc-formulation", "formulations", cls=LazyOption, default="pacro",
                     show_default=True, help=lambda: "PMPC: list of tilt formulations "
                                                     f"({', '.join(formulations())})."),
        click.option("--replicas", type=click.IntRange(min=0), default=0, show_default=True,
                     help="Run each point K times with seeded 1e-6 rad joint-reading noise "
                          "(seeds 0..K-1; 0: once, exact state)."),
        click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=6.0,
                     show_default=True, help="Simulated time of each run [s]."),
    ]  # fmt: skip
    func = execution_options()(func)  # listed after the grid's own options
    for opt in reversed(opts):
        func = opt(func)
    return func


def execution_options(save_runs: bool = True) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """The options of a command that runs a sweep: where, on what, resuming how."""

    def wrap(func: Callable[..., Any]) -> Callable[..., Any]:
        opts = [
            click.option("--out", "out_dir", required=True,
                         type=click.Path(file_okay=False, path_type=Path),
                         help="Results folder (a rerun resumes it)."),
            click.option("--workers", type=click.IntRange(min=1), default=None,
                         help="Local processes, one run each, pinned [default: cores]."),
            click.option("--scheduler", default=None,
                         help="Dask scheduler address (e.g. tcp://host:8786) instead of local."),
            click.option("--retry-failed", is_flag=True, help="Rerun runs recorded as failed."),
            click.option("--allow-mixed", is_flag=True, help="Add records to a folder that "
                                                             "holds records of another code "
                                                             "version."),
            *([click.option("--save-runs", is_flag=True,
                            help="Also keep each run's folder (runs/KEY) with a page the "
                                 "report links.")] if save_runs else []),
            click.option("--progress/--no-progress", default=True, show_default=True,
                         help="Progress bar on stderr."),
        ]  # fmt: skip
        for opt in reversed(opts):
            func = opt(func)
        return func

    return wrap


def _common_lists(o: dict[str, Any]) -> dict[str, Any]:
    from ..control import CONTROLLERS, PMPC_FORMULATIONS, STRATEGIES
    from ..models import CONFIGURATIONS, PRESETS

    return {
        "controllers": _choices(o["controllers"], "--controller", CONTROLLERS),
        "configurations": _choices(o["configurations"], "--config", list(CONFIGURATIONS)),
        "strategies": _choices(o["strategies"], "--strategy", STRATEGIES),
        "presets": _choices(o["presets"], "--preset", PRESETS),
        "betas": _numbers(o["betas"], "--beta", float, 0.0, exclusive=True),
        "formulations": _choices(o["formulations"], "--pmpc-formulation", PMPC_FORMULATIONS),
        "replicas": o["replicas"],
        "duration": o["duration"],
    }


# where and how, not what
_NOT_RESULTS = ("progress", "workers", "scheduler", "retry_failed", "save_runs", "allow_mixed")


def _command_line() -> str:
    """The command that reproduces this folder's records: every option not at its default."""
    ctx = click.get_current_context()
    words = ["pacro", *ctx.command_path.split()[1:]]  # e.g. pacro sweep setpoints, pacro judge
    for param in ctx.command.params:
        value = ctx.params.get(param.name)
        if param.name in _NOT_RESULTS or value is None or value == param.default:
            continue
        flag = param.opts[0]
        if param.multiple:
            words += [w for v in value for w in (flag, str(v))]
        elif param.is_flag:
            words.append(flag)
        else:
            words += [flag, str(value)]
    return " ".join(shlex.quote(w) for w in words)


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _run(specs: list, o: dict[str, Any]) -> None:
    from tqdm import tqdm

    from ..experiments import (
        DaskExecutor,
        LocalExecutor,
        ResultStore,
        execute,
        plan_sweep,
        run_sweep,
    )

    if o["workers"] is not None and o["scheduler"] is not None:
        raise click.UsageError("give --workers or --scheduler, not both")
    store = ResultStore(o["out_dir"])
    plan = plan_sweep(specs, store, o["retry_failed"], o["allow_mixed"])
    executor = DaskExecutor(o["scheduler"]) if o["scheduler"] else LocalExecutor(o["workers"])
    where = o["scheduler"] or f"{executor.workers} local worker(s)"
    click.echo(f"{len(plan.specs)} runs, {plan.skipped} already recorded, "
               f"{len(plan.pending)} to run on {where}", err=True)  # fmt: skip
    store.add_command(_command_line())
    counts = dict.fromkeys(("ok", "fell", "failed"), 0)
    signal.signal(signal.SIGTERM, _interrupt)  # a batch system's stop: like Ctrl-C
    start = time.perf_counter()
    try:
        with tqdm(total=len(plan.pending), disable=not o["progress"], file=sys.stderr,
                  unit="run", dynamic_ncols=True) as bar:  # fmt: skip
            fn = (functools.partial(execute, save_root=str(store.root / "runs"))
                  if o["save_runs"] else execute)  # fmt: skip
            for record in run_sweep(plan, store, executor, fn):
                counts[record["status"]] += 1
                bar.set_postfix(counts, refresh=False)
                bar.update()
    except KeyboardInterrupt:
        click.echo(f"interrupted: rerun the same command to resume ({store.root})", err=True)
        click.get_current_context().exit(130)
    finally:
        if isinstance(executor, DaskExecutor):
            executor.close()
        if sum(counts.values()):
            store.log_sweep({"command": _command_line(), "executor": where,
                             "runs": sum(counts.values()), **counts,
                             "wall_time_s": round(time.perf_counter() - start, 3),
                             "finished": datetime.now(UTC).isoformat(timespec="seconds")})
    _report(store)


def _report(store) -> None:
    from ..experiments import write_report
    from ..viz import write_run_page

    runs = store.root / "runs"
    for folder in sorted(runs.iterdir()) if runs.is_dir() else ():
        if (folder / "summary.json").is_file() and not (folder / "index.html").is_file():
            write_run_page(folder)
    for path in write_report(store):
        click.echo(f"wrote {path}")


@click.group("sweep")
def sweep() -> None:
    """Resumable grids of runs (local processes or a Dask cluster) and their reports."""


@sweep.command("setpoints")
@click.option("--task", "tasks", multiple=True, metavar="D,DIST,O",
              help="Setpoint (repeatable), e.g. x,0.1,-1 [default: the report's 18].")
@click.option("--horizon", "horizons", default=None,
              help="List of MPC horizons H [default: 5,10,20; holdout: 10,20].")
@click.option("--factor", "factors", default=None,
              help="List of integration factors f [default: 1,2,4; holdout: 2,4].")
@click.option("--grid", type=click.Choice(["report", "holdout"]), default="report",
              show_default=True,
              help="report: its 18 setpoints; holdout: per configuration 18 seeded random "
                   "reachable ones no rule was tuned on (directions on the sphere, "
                   "0.03-0.18 m).")
@click.option("--sample", type=click.IntRange(min=1), default=None, metavar="N",
              help="Only N cells per controller, stratified over configuration x H x f and "
                   "drawn with --sample-seed: the same cells for every strategy.")
@click.option("--sample-seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of --sample.")
@_common
@_handle_errors
def sweep_setpoints(tasks: tuple[str, ...], horizons: str | None, factors: str | None,
                    grid: str, sample: int | None, sample_seed: int,
                    **o: Any) -> None:  # fmt: skip
    """Setpoint grid (report experiment 1: 4 configurations x 18 tasks x H x f)."""
    from ..experiments import REPORT_SETPOINTS, setpoint_grid
    from ..experiments.grid import HOLDOUT_FACTORS, HOLDOUT_HORIZONS, holdout_grid

    holdout = grid == "holdout"
    if holdout and tasks:
        raise click.UsageError("give --task or --grid holdout, not both")
    default_h, default_f = ((",".join(map(str, HOLDOUT_HORIZONS)),
                             ",".join(map(str, HOLDOUT_FACTORS))) if holdout
                            else ("5,10,20", "1,2,4"))  # fmt: skip
    grid_of = holdout_grid if holdout else functools.partial(
        setpoint_grid, tasks=_setpoints(tasks) if tasks else REPORT_SETPOINTS)  # fmt: skip
    specs = grid_of(horizons=_numbers(horizons or default_h, "--horizon", int, 1),
                    factors=_numbers(factors or default_f, "--factor", int, 1),
                    **_common_lists(o))
    if sample is not None:
        from ..experiments.grid import sample_cells

        specs = sample_cells(specs, sample, sample_seed)
    _run(specs, o)


@sweep.command("paths")
@click.option("--shape", "shapes", default="circle,spiral,figure-eight", show_default=True,
              help="List of circle, spiral, figure-eight.")
@click.option("--plane", "planes", default="xz,xy,yz", show_default=True,
              help="List of planes.")
@click.option("--radius", "radii", default=None,
              help="List of radii [m] [default: each shape's run-command default].")
@click.option("--revolutions", default=None,
              help="List of revolutions per run [default: each shape's default].")
@click.option("--height", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Spiral height [m] [default: 0.12].")
@click.option("--horizon", "horizons", default="20", show_default=True,
              help="List of MPC horizons H.")
@click.option("--factor", "factors", default="4", show_default=True,
              help="List of integration factors f.")
@_common
@_handle_errors
def sweep_paths(shapes: str, planes: str, radii: str | None, revolutions: str | None,
                height: float | None, horizons: str, factors: str,
                **o: Any) -> None:  # fmt: skip
    """Path grid: circle, spiral and figure eight in several planes (report experiment 2)."""
    from ..experiments import PATH_SHAPES, PLANES, path_grid

    revs = _numbers(revolutions, "--revolutions", int) if revolutions else None
    if revs and 0 in revs:
        raise click.BadParameter("0 revolutions is no path", param_hint="--revolutions")
    specs = path_grid(
        shapes=_choices(shapes, "--shape", PATH_SHAPES),
        planes=_choices(planes, "--plane", PLANES),
        radii=_numbers(radii, "--radius", float, 0.0, exclusive=True) if radii else None,
        revolutions=revs,
        height=height,
        horizons=_numbers(horizons, "--horizon", int, 1),
        factors=_numbers(factors, "--factor", int, 1),
        **_common_lists(o),
    )
    _run(specs, o)


@sweep.command("survive")
@click.option("--plants", type=click.IntRange(min=1), default=24, show_default=True,
              help="Sampled plants (seeds); each seed takes one stress case in turn.")
@click.option("--controller", "controllers", default="pmpc,mpc,lqr", show_default=True,
              help="List of pmpc, mpc, lqr.")
@click.option("--task", "tasks", default="hold,headline,circle,spiral,eight",
              show_default=True, help="List of hold, headline, circle, spiral, eight.")
@click.option("--estimator-disturbance-rate", "disturbance_rate",
              type=click.FloatRange(min=0), default=None,
              help="The EKF's disturbance rate on every run, its own tuning [N m / s^0.5] "
                   "[default: the rig's].")
@click.option("--estimator-armature", "armature", type=click.FloatRange(min=0), default=None,
              help="The EKF learns the rotor inertia beyond its model on every run, its own "
                   "tuning [kg m^2] [default: the EKF's, 0.2].")
@execution_options()
@_handle_errors
def sweep_survive(plants: int, controllers: str, tasks: str, disturbance_rate: float | None,
                  armature: float | None, **o: Any) -> None:  # fmt: skip
    """The rig's tasks and the lab's eight by pacro's controllers, one stress case per seed."""
    from ..experiments import ResultStore
    from ..experiments.survive import SURVIVAL_CONTROLLERS, SURVIVAL_TASKS, survival_grid
    from ..experiments.survive_page import write_survival_page

    _run(survival_grid(plants, _choices(controllers, "--controller", SURVIVAL_CONTROLLERS),
                       _choices(tasks, "--task", SURVIVAL_TASKS),
                       {k: v for k, v in (("estimator_disturbance_rate", disturbance_rate),
                                          ("estimator_armature", armature)) if v is not None}),
         o)  # fmt: skip
    page = write_survival_page(ResultStore(o["out_dir"]))
    if page is not None:
        click.echo(f"wrote {page}")


@sweep.command("twin")
@click.option("--plants", type=click.IntRange(min=1), default=10, show_default=True,
              help="Sampled plants (seeds 0, 1, ...) per task and controller.")
@click.option("--controller", "controllers", default="lab-lqr", show_default=True,
              help="List of lab-lqr (with the lab's observer), pmpc, mpc, lqr (with the EKF).")
@click.option("--task", "tasks", default="hold,eight", show_default=True,
              help="List of the real logs' tasks: hold, eight.")
@click.option("--ablations", type=click.IntRange(min=0), default=3, show_default=True,
              help="Seeds of the lab's controller on the hold without one thing at a time "
                   "(exact state, no latency, the EKF, no joint friction, no draw; 0: none).")
@execution_options(save_runs=False)
@_handle_errors
def sweep_twin(plants: int, controllers: str, tasks: str, ablations: int, **o: Any) -> None:
    """The lab's real tasks under the rig, one sampled plant per seed (pacro twin reads it)."""
    from ..experiments.twin import (
        TWIN_CONTROLLERS,
        TWIN_TASKS,
        twin_ablation_grid,
        twin_grid,  # fmt: skip
    )

    specs = twin_grid(plants, _choices(controllers, "--controller", tuple(TWIN_CONTROLLERS)),
                      _choices(tasks, "--task", tuple(TWIN_TASKS)))  # fmt: skip
    if ablations:
        specs += [s for group in twin_ablation_grid(ablations).values() for s in group]
    _run(specs, {**o, "save_runs": True})  # the twin's figures need each run's arrays


@sweep.command("rig")
@click.option("--seeds", type=click.IntRange(min=1), default=3, show_default=True,
              help="Noise seeds of the latency and delay scans.")
@click.option("--controller", "controllers", default="mpc,pmpc,lqr", show_default=True,
              help="List of mpc, pmpc, lqr.")
@execution_options()
@_handle_errors
def sweep_rig(seeds: int, controllers: str, **o: Any) -> None:
    """The lab rig's conditions: latency and computation delay scans, experiment 1 at H 20 f 4."""
    from ..experiments import ResultStore
    from ..experiments.rig import RIG_CONTROLLERS, rig_grid
    from ..experiments.rig_page import write_rig_page

    _run(rig_grid(seeds, _choices(controllers, "--controller", RIG_CONTROLLERS)), o)
    page = write_rig_page(ResultStore(o["out_dir"]))
    if page is not None:
        click.echo(f"wrote {page}")


@sweep.command("robustness")
@click.option("--strategy", "strategies", default="fast", show_default=True,
              help="List of fast, baseline.")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=6.0,
              show_default=True, help="Simulated time of each run [s].")
@click.option("--push-max", type=click.FloatRange(min=0, min_open=True), default=0.4,
              show_default=True, help="Upper end of the push bisection [N s].")
@click.option("--push-iterations", type=click.IntRange(0, 20), default=6, show_default=True,
              help="Bisection steps per task and direction (0: no pushes).")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Results folder (a rerun resumes it).")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Local processes [default: cores].")
@click.option("--progress/--no-progress", default=True, show_default=True)
@_handle_errors
def sweep_robustness(strategies: str, duration: float, push_max: float, push_iterations: int,
                     out_dir: Path, workers: int | None, progress: bool) -> None:  # fmt: skip
    """Friction, pendulum mass/length errors, noise, delay, measurement rate/latency, pushes."""
    from tqdm import tqdm

    from .._io import write_atomic
    from ..control import STRATEGIES
    from ..experiments import (
        LocalExecutor,
        PushResult,
        ResultStore,
        plan_sweep,
        push_search,
        robustness_grid,
        robustness_markdown,
        robustness_tables,
        run_sweep,
    )

    chosen = _choices(strategies, "--strategy", STRATEGIES)
    store = ResultStore(out_dir)
    plan = plan_sweep(robustness_grid(chosen, duration), store)
    executor = LocalExecutor(workers)
    store.add_command(_command_line())
    click.echo(f"{len(plan.specs)} runs, {plan.skipped} already recorded, then the push "
               f"search ({push_iterations} bisection steps)", err=True)  # fmt: skip
    signal.signal(signal.SIGTERM, _interrupt)
    pushes: list[PushResult] = []
    try:
        with tqdm(total=len(plan.pending), disable=not progress, file=sys.stderr,
                  unit="run") as bar:  # fmt: skip
            for _ in run_sweep(plan, store, executor):
                bar.update()
        if push_iterations:
            for item in push_search(store, executor, chosen, duration, push_max,
                                    push_iterations):  # fmt: skip
                if isinstance(item, PushResult):
                    pushes.append(item)
    except KeyboardInterrupt:
        click.echo(f"interrupted: rerun the same command to resume ({store.root})", err=True)
        click.get_current_context().exit(130)
    from ..experiments.robustness import robustness_png

    frame = store.load()
    tables = robustness_tables(frame, pushes)
    write_atomic(store.root / "figures" / "mismatch.png", robustness_png(frame))
    page = store.root / "README.md"
    write_atomic(page, robustness_markdown(tables, store.commands()) + "\n")
    _report(store)
    click.echo(f"wrote {page}")


@sweep.command("claims")
@click.argument("root", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", "out_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Page to write [default: ROOT/README.md].")
@_handle_errors
def sweep_claims(root: Path, out_file: Path | None) -> None:
    """Check the report's claims on every sweep folder below ROOT; write a Markdown page."""
    from ..experiments.claims import write_claims

    click.echo(f"wrote {write_claims(root, out_file)}")


@sweep.command("report")
@click.argument("folder", type=click.Path(file_okay=False, path_type=Path))
@_handle_errors
def sweep_report(folder: Path) -> None:
    """Rebuild results.csv/.parquet, report.md and the heat maps of a results folder.

    A folder made by ``pacro sweep rig`` also gets its rig page (README.md).
    """
    from ..experiments import ResultStore
    from ..experiments.rig_page import write_rig_page

    store = ResultStore(folder)
    _report(store)
    if any(" sweep rig" in c for c in store.commands()):
        page = write_rig_page(store)
        if page is not None:
            click.echo(f"wrote {page}")


@sweep.command("compare")
@click.argument("folder_a", type=click.Path(file_okay=False, path_type=Path))
@click.argument("folder_b", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", "out_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Page to write [default: FOLDER_A/comparison.md].")
@_handle_errors
def sweep_compare(folder_a: Path, folder_b: Path, out_file: Path | None) -> None:
    """Compare two sweeps of the same grid cell by cell (falls, deadline misses, solver time).

    Runs are matched by their settings, all but the strategy; FOLDER_A is the candidate.
    """
    from .._io import check_writable_file
    from ..experiments.compare import write_comparison

    out = out_file or folder_a / "comparison.md"
    check_writable_file(out)
    words = ["pacro", "sweep", "compare", str(folder_a), str(folder_b)]
    if out_file is not None:
        words += ["--out", str(out_file)]
    c = write_comparison(folder_a, folder_b, out, " ".join(words))
    click.echo(f"{c.name_a}: {int(c.cells['falls_a'].sum())} falls, {c.name_b}: "
               f"{int(c.cells['falls_b'].sum())}; {c.name_a} worse in {len(c.worse_cells)} of "
               f"{len(c.cells)} cells; solver time ratio {c.solver_ratio:.1f}x")
    click.echo(f"wrote {out}")
