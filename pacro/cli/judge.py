"""``pacro judge``: run the pre-registered judge set and judge it against a reference."""

from __future__ import annotations

from pathlib import Path

import click

from ._choices import RegistryChoice, names_of
from ._errors import EXIT_FAILED, _handle_errors


@click.command("judge")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Judge folder for this code's records (a rerun resumes it).")
@click.option("--against", "reference", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="A reference judge folder made at another code version (e.g. "
                                 "benchmarks/results/judge/fast); without it: only run.")
@click.option("--slice", "slices", multiple=True, metavar="NAME",
              help="Judge only this slice (repeatable) [default: all].")
@click.option("--strategy", type=RegistryChoice(names_of("control", "STRATEGIES")),
              default="fast", show_default=True, help="The strategy judged.")
@click.option("--set", "set_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Another judge set file [default: the pre-registered one].")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Local processes, one run each, pinned [default: cores].")
@click.option("--progress/--no-progress", default=True, show_default=True,
              help="Progress bar on stderr.")
@_handle_errors
def judge_command(out_dir: Path, reference: Path | None, slices: tuple[str, ...],
                  strategy: str, set_file: Path | None, workers: int | None,
                  progress: bool) -> None:  # fmt: skip
    """Run the judge set at this code version; with --against, judge it run by run.

    Per slice: falls and crashes (exact McNemar test on the discordant pairs), the paired tip
    error and torque rate ratios with bootstrap 95 % intervals, solve times beside the host
    probes. One verdict line; exit 1 on a regression beyond the pre-registered thresholds.
    """
    from .._io import write_atomic
    from .._registry import lookup
    from ..experiments.judge import (
        SET_FILE,
        judge,
        load_judge_set,
        load_thresholds,
        prepare_folder,
        read_judge,
        verdict_markdown,
    )
    from .sweep import _command_line, _run

    judge_set = load_judge_set(set_file or SET_FILE)
    thresholds = load_thresholds()
    for name in slices:
        lookup(judge_set.slices, "judge slice", name)
    if reference is not None:  # every check before any run
        meta, _ = read_judge(reference, judge_set)
        if meta["strategy"] != strategy:
            raise click.BadParameter(f"{reference} judges the {meta['strategy']} strategy, "
                                     f"not {strategy}", param_hint="--strategy")
    prepare_folder(out_dir, judge_set, strategy, slices)
    specs = judge_set.specs(slices or None, strategy)
    _run(specs, {"out_dir": out_dir, "workers": workers, "scheduler": None,
                 "retry_failed": False, "allow_mixed": False, "save_runs": False,
                 "progress": progress})  # fmt: skip
    if reference is None:
        click.echo(f"judge folder {out_dir}: set {judge_set.digest}, {strategy}, "
                   f"{len(specs)} runs")
        return
    verdict = judge(reference, out_dir, judge_set, thresholds, slices or None)
    page = out_dir / "verdict.md"
    write_atomic(page, verdict_markdown(verdict, _command_line()))
    for s in verdict.slices:
        click.echo(f"{s.name}: {s.paired} paired, {s.identical} identical, failed "
                   f"{s.failures[0]} -> {s.failures[1]}, tip error x{s.error_ratio[0]:.4g}")
    click.echo(f"wrote {page}")
    click.echo(verdict.line())
    if verdict.regression:
        click.get_current_context().exit(EXIT_FAILED)
