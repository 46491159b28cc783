"""``pacro twin``: calibrate the twin on the real hold, judge it on the eight, predict."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ._errors import _handle_errors
from .sweep import execution_options


@click.command("twin")
@click.option("--plants", type=click.IntRange(min=1), default=10, show_default=True,
              help="Sampled plants (seeds) of the validation and the predictions.")
@click.option("--calibration-seeds", type=click.IntRange(min=1), default=3, show_default=True,
              help="Sampled plants per candidate of the unknowns on the hold.")
@click.option("--controller", "controllers", default="lab-lqr,pmpc,mpc,lqr",
              show_default=True, help="List of lab-lqr (the validation), pmpc, mpc, lqr.")
@click.option("--page", "page_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Write the page here instead of OUT/README.md.")
@execution_options(save_runs=False)
@_handle_errors
def twin_command(plants: int, calibration_seeds: int, controllers: str, page_file: Path | None,
                 **o: Any) -> None:  # fmt: skip
    """Calibrate the twin's unknowns on the real hold, judge it on the eight, predict.

    1. The lab's LQR and observer on the hold for each candidate of the unknowns (frame
    latency x marker noise); the candidate closest to the real hold wins. 2. With it, the lab's
    controller on both real tasks and pacro's controllers on the same plants, and the lab's
    controller on the hold without one thing at a time. 3. The page.
    """
    from ..experiments.twin import TWIN_CONTROLLERS, calibration_grid, twin_ablation_grid, twin_grid
    from ..twin.calibrate import best
    from ..twin.page import write_twin_page
    from .sweep import _choices, _command_line, _run

    chosen = _choices(controllers, "--controller", tuple(TWIN_CONTROLLERS))
    if page_file is not None and page_file.exists() and page_file.is_dir():
        raise click.BadParameter(f"{page_file} is a directory", param_hint="--page")
    run = {**o, "save_runs": True}
    _run([s for group in calibration_grid(calibration_seeds).values() for s in group], run)
    winner = best(o["out_dir"], calibration_seeds)
    click.echo(f"calibrated on the hold: {winner.unknowns.text()} (score {winner.score:.3g}, "
               f"{winner.failed} of {winner.runs} failed)", err=True)  # fmt: skip
    specs = twin_grid(plants, chosen, unknowns=winner.unknowns)
    specs += [s for g in twin_ablation_grid(3, winner.unknowns).values() for s in g]
    _run(specs, run)
    path = write_twin_page(o["out_dir"], plants, page_file, _command_line(),
                           calibration_seeds=calibration_seeds)  # fmt: skip
    click.echo(f"wrote {path}")
