"""The ``pacro`` command line: thin commands that parse, call the library, print and write.

One module per command group: :mod:`.models` (build-models), :mod:`.validate`
(validate-models), :mod:`.run` (run-*), :mod:`.sweep` (sweep ...), :mod:`.viz` (render,
view), :mod:`.logs` (log import, validate-log, identify) and :mod:`.benchmark`
(benchmark ...), :mod:`.judge` (judge) and :mod:`.twin` (twin).
"""

from __future__ import annotations

import logging
import signal
import sys

import click

from .benchmark import benchmark
from .judge import judge_command
from .logs import identify_command, log_group, validate_log
from .models import build_models
from .realtime import robot_command, serve_command
from .run import run_circle, run_figure_eight, run_setpoint, run_spiral, run_trajectory
from .sweep import sweep
from .twin import twin_command
from .validate import validate_models
from .viz import render, view

__all__ = ["main"]


def _exit_on_sigterm(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--verbose", "-v", is_flag=True, help="Log progress and show tracebacks.")
@click.version_option(package_name="pacro")
def main(verbose: bool) -> None:
    """Pendulum acrobatics: a Barrett WAM balancing a spherical pendulum."""
    if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
        # SIGTERM unwinds like Ctrl-C: the commands' cleanup runs (a sweep kills its runs in
        # flight, multiprocessing stops its forkserver) instead of leaving them orphaned.
        signal.signal(signal.SIGTERM, _exit_on_sigterm)
    logging.basicConfig(
        level=logging.INFO if verbose else logging.WARNING, format="%(levelname)s %(message)s"
    )


for _command in (build_models, validate_models, run_setpoint, run_circle, run_spiral,
                 run_figure_eight, run_trajectory, benchmark, sweep, render, view, log_group,
                 validate_log, identify_command, judge_command, twin_command, robot_command,
                 serve_command):  # fmt: skip
    main.add_command(_command)

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
