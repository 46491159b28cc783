"""``pacro benchmark``: benchmarks that print and record figures."""

from __future__ import annotations

from pathlib import Path

import click

from ._errors import _handle_errors


def _int_list(value: str, option: str) -> list[int]:
    try:
        items = [int(v) for v in value.split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"{value!r} is not a comma-separated list of integers",
                                 param_hint=option) from None  # fmt: skip
    if not items or min(items) < 1:
        raise click.BadParameter(f"{value!r}: give integers >= 1", param_hint=option)
    return items


@click.group()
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

    from .._io import write_atomic
    from ..experiments.speed import run_speed_benchmark, speed_cases, speed_markdown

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
