"""``pacro validate-models``: URDF vs MJCF, and one file's plausibility."""

from __future__ import annotations

from pathlib import Path

import click

from ._errors import EXIT_FAILED, _handle_errors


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
    for line in report.plausibility:
        click.echo(f"  plausibility: {line}")
    for note in report.notes:
        click.echo(f"  note: {note}")
    click.echo(f"  time: static {report.timings['static_s']:.3f} s, "
               f"{report.settings.samples} samples {report.timings['sampled_s']:.2f} s, "
               f"rollout {report.timings['rollout_s']:.2f} s")  # fmt: skip


def _plausibility(urdf: Path | None, mjcf: Path | None, json_path: Path | None) -> None:
    import json
    from dataclasses import asdict

    from .._io import write_atomic
    from ..validate import check_mjcf, check_urdf

    report = check_urdf(urdf) if urdf is not None else check_mjcf(mjcf)
    from ..validate import COM_TOLERANCE

    click.echo(f"{report.source}: {'PLAUSIBLE' if report.passed else 'IMPLAUSIBLE'} (flagged: "
               f"a principal moment above {report.tolerance:g} x the largest its geometry "
               f"allows, a COM more than {COM_TOLERANCE:g} m outside it)")  # fmt: skip
    click.echo(f"  {'body':<22} {'mass [kg]':>10} {'moment/bound':>12} {'COM outside [m]':>16}"
               "  status")  # fmt: skip
    for b in report.bodies:
        click.echo(f"  {b.body:<22} {b.mass:>10.4g} {b.ratio:>12.3g} {b.com_outside_m:>16.3g}"
                   f"  {'ok' if b.plausible else 'IMPLAUSIBLE'}")  # fmt: skip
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


@click.command("validate-models")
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

    from .._io import check_writable_file, write_atomic
    from ..validate import (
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
