"""``pacro robot`` and ``pacro serve``: the robot stand-in and the controller, two processes."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from ..wire.transport import CALLBACKS
from ._errors import EXIT_FAILED, _handle_errors

TASKS = ("hold", "headline", "circle", "spiral")
SERVED = ("lqr", "mpc", "pmpc")
"""Controllers ``pacro serve`` runs on the wall clock (MPC and PMPC with their solver in a
process of its own)."""


def _run_options(func: Callable[..., Any]) -> Callable[..., Any]:
    options = [
        click.option("--task", type=click.Choice(TASKS), default="hold", show_default=True,
                     help="The rig sweep's task (hold: a setpoint at distance 0)."),
        click.option("--settings", "settings_file", type=click.Path(path_type=Path),
                     default=None, help="A run's resolved settings (pacro run-* "
                     "--show-settings, a summary.json) instead of --task and --rig."),
        click.option("--rig", type=click.Choice(["lab"]), default="lab", show_default=True,
                     help="The rig preset (the robot sends what a rig measures: joint "
                     "positions and marker frames, so the controller side needs an estimator)."),
        click.option("--controller", type=click.Choice(SERVED), default="lqr",
                     show_default=True, help="The controller."),
        click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
                     help="The plant's draw and the sensors' noise."),
        click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=6.0,
                     show_default=True, help="Run length [s]."),
        click.option("--host", default="127.0.0.1", show_default=True,
                     help="Address the robot listens on (loopback unless asked)."),
        click.option("--port", type=int, default=7447, show_default=True,
                     help="The robot's TCP port."),
        click.option("--rt-priority", type=click.IntRange(0, 99), default=10,
                     show_default=True, help="SCHED_FIFO priority of the loop's thread where "
                     "the OS allows it, the middleware's threads one below (0: the normal "
                     "scheduler)."),
        click.option("--callbacks", type=click.Choice(CALLBACKS), default=CALLBACKS[0],
                     show_default=True, help="Where received messages are handed over: "
                     "Zenoh's receive thread, or a Python thread of zenoh-python's own at the "
                     "normal scheduler (its default; busy processes then delay every message)."),
    ]
    for option in reversed(options):
        func = option(func)
    return func


def _prepared(o: dict[str, Any]):
    """The run both sides build: the same models, task and rig options."""
    from ..control import load_settings, prepare, resolve_run

    if o["settings_file"] is not None:
        task, settings = load_settings(o["settings_file"])
        if settings.controller not in SERVED:
            raise click.BadParameter(f"{o['settings_file']} holds a {settings.controller} run;"
                                     f" served: {', '.join(SERVED)}", param_hint="--settings")
        if settings.sensing.resolved_estimator == "none" or not settings.sensing.markers:
            raise click.BadParameter(f"{o['settings_file']} runs on the exact state; the robot "
                                     "sends joint positions and marker frames: give a run "
                                     "with markers and an estimator (--rig lab)",
                                     param_hint="--settings")  # fmt: skip
        return task, prepare(task, settings)
    from ..experiments.grid import RunSpec
    from ..experiments.rig import rig_fields, rig_tasks

    fields = rig_fields(o["rig"])
    task = dict(rig_tasks()[o["task"]])
    if o["task"] == "circle":  # looped: the rig sweep's speed (4 turns in 6 s), whatever long
        task["revolutions"] = max(1, round(task["revolutions"] * o["duration"] / 6.0))
    spec = RunSpec(controller=o["controller"], **task, **fields, noise_seed=o["seed"],
                   duration=o["duration"])  # fmt: skip
    task = spec.build_task()
    return task, prepare(task, resolve_run(task, spec.run_config()))


def _stop_on_signals() -> threading.Event:
    """An event that SIGINT and SIGTERM set: the loops end cleanly and write their records."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    return stop


@click.command("robot")
@_run_options
@click.option("--watchdog", type=click.FloatRange(min=0, min_open=True), default=0.010,
              show_default=True, help="No command for this long: safe hold [s].")
@click.option("--no-resume", is_flag=True, help="End the run when commands come back after "
              "a safe hold instead of handing control back.")
@click.option("--wait", "start_timeout", type=click.FloatRange(min=0, min_open=True),
              default=60.0, show_default=True, help="Wait this long for a controller [s].")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="Write the run folder here, as pacro run-* does (summary.json "
              "with the wall clock's figures, run.npz, plots, index.html), with wall_clock.npz "
              "and messages.mcap (every message sent and received).")
@_handle_errors
def robot_command(watchdog: float, no_resume: bool, start_timeout: float, out_dir: Path | None,
                  **o: Any) -> None:  # fmt: skip
    """A robot stand-in: MuJoCo on the wall clock at 500 Hz, behind the rig's sensors.

    Listens on --host:--port (Eclipse Zenoh, loopback by default), waits for `pacro serve`,
    then sends encoder readings every 2 ms and motion-capture frames as the capture system
    delivers them, applying the latest torques it received.
    """
    from .._io import check_writable_dir
    from ..realtime import RobotSettings, RobotStandIn
    from ..realtime.clock import RunClock
    from ..realtime.report import robot_summary, write_robot_record
    from ..wire import Link, LinkSettings
    from ..wire.mcap import McapRecorder

    link_settings = LinkSettings(host=o["host"], port=o["port"], listen=True,
                                 callbacks=o["callbacks"])
    settings = RobotSettings(watchdog_s=watchdog, resume=not no_resume,
                             start_timeout_s=start_timeout,
                             priority=o["rt_priority"] or None)  # fmt: skip
    if out_dir is not None:
        check_writable_dir(out_dir)
    task, prepared = _prepared(o)
    stop = _stop_on_signals()
    recorder = McapRecorder(link_settings.namespace) if out_dir is not None else None
    link = Link(link_settings, RunClock(), ("joint_states", "markers", "status"), recorder)
    try:
        click.echo(f"robot: listening on {link_settings.endpoint}; waiting for pacro serve")
        record = RobotStandIn(prepared, link, settings, stop).run()
    finally:
        link.close()
    click.echo(robot_summary(record, prepared))
    if out_dir is not None:
        for path in write_robot_record(record, task, prepared, out_dir):
            click.echo(f"wrote {path}")
        click.echo(f"wrote {recorder.write(out_dir / 'messages.mcap')}")
    if record.fell or not record.t.size:
        click.get_current_context().exit(EXIT_FAILED)


@click.command("serve")
@_run_options
@click.option("--peer", default=None, help="The robot's HOST:PORT [default: --host:--port].")
@click.option("--watchdog", type=click.FloatRange(min=0, min_open=True), default=0.020,
              show_default=True, help="No joint reading for this long: stop commanding [s].")
@click.option("--wait", "start_timeout", type=click.FloatRange(min=0, min_open=True),
              default=60.0, show_default=True, help="Wait this long for the robot [s].")
@click.option("--solver-threads", type=click.IntRange(min=1), default=1, show_default=True,
              help="Crocoddyl's threads in MPC's and PMPC's solver process (1: two threads "
              "on the core the loop shares wait on each other; docs/realtime.md).")
@click.option("--standby", is_flag=True, help="Stand by beside the active controller: estimate, "
              "send nothing, take over when the robot holds safe (its commands stopped).")
@click.option("--keep-serving", is_flag=True, help="After a run, wait for the next (a robot "
              "restarted): records go to OUT/run-1, OUT/run-2, ...; SIGINT or SIGTERM ends.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="Write the controller's record here.")
@_handle_errors
def serve_command(peer: str | None, watchdog: float, start_timeout: float, solver_threads: int,
                  standby: bool, keep_serving: bool, out_dir: Path | None,
                  **o: Any) -> None:  # fmt: skip
    """The controller as a process: estimator and policy at every reading the robot sends.

    Connects to the robot (--peer, or --host:--port), says it is ready, and answers every
    joint reading with torques; stops commanding when readings stop for --watchdog.
    """
    from .._io import check_writable_dir
    from ..realtime import ControllerServer, ServeSettings
    from ..realtime.clock import RunClock
    from ..realtime.report import serve_summary, write_serve_record
    from ..wire import Link, LinkSettings

    link_settings = LinkSettings(host=o["host"], port=o["port"], listen=False, peer=peer,
                                 callbacks=o["callbacks"])
    settings = ServeSettings(watchdog_s=watchdog, start_timeout_s=start_timeout,
                             priority=o["rt_priority"] or None,
                             standby=standby)  # fmt: skip
    if out_dir is not None:
        check_writable_dir(out_dir)
    task, prepared = _prepared(o)
    stop = _stop_on_signals()
    solver = None
    if prepared.config.controller in ("mpc", "pmpc"):
        from ..realtime.solver import SolverProcess

        solver = SolverProcess(task, prepared.config, prepared.config.mpc.horizon,
                               solver_threads)
    link = Link(link_settings, RunClock(), ("joint_commands", "status"))
    runs = 0
    try:
        click.echo(f"serve: {prepared.config.controller} on {link_settings.endpoint}"
                   + (" (standby)" if standby else ""))
        server = ControllerServer(prepared, link, settings, stop, solver)
        while True:
            record = server.run()
            runs += 1
            click.echo(serve_summary(record))
            if out_dir is not None:
                folder = out_dir / f"run-{runs}" if keep_serving else out_dir
                for path in write_serve_record(record, folder):
                    click.echo(f"wrote {path}")
            if not keep_serving or stop.is_set() or not record.t.size:
                break
    finally:
        link.close()
        if solver is not None:
            solver.close()
    if "robot ended" not in record.reason and not (keep_serving and stop.is_set()):
        click.get_current_context().exit(EXIT_FAILED)
