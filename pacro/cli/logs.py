"""``pacro log import``, ``validate-log`` and ``identify``: thin commands over pacro.logs."""

from __future__ import annotations

import json
from pathlib import Path

import click

from ._choices import RegistryChoice, names_of
from ._errors import _handle_errors
from ._paths import LOG_PATH, REFERENCE_PATH


def _format_option(func):
    return click.option("--format", "fmt", type=RegistryChoice(names_of("logs", "FORMATS")),
                        default="lab-wam",
                        show_default=True, help="The log's format (pacro.logs readers).")(func)


def _model_options(func):
    from ..models import LAB_PENDULUM

    for option in reversed((
        click.option("--config", "configuration", default="lab", show_default=True,
                     help="Named configuration: the mount and the nominal (hold) posture."),
        click.option("--pendulum-length", type=float, default=LAB_PENDULUM["pendulum_length"],
                     show_default=True, help="Hinges to tip [m] (the lab's model: 0.0935 m "
                                             "mount + its 0.374 m pole)."),
        click.option("--pendulum-mass", type=float, default=LAB_PENDULUM["pendulum_mass"],
                     show_default=True, help="Pendulum mass [kg]."),
    )):  # fmt: skip
        func = option(func)
    return func


def _log_model(configuration: str, pendulum_length: float, pendulum_mass: float):
    from ..logs import LogModel

    return LogModel(configuration=configuration, pendulum_length=pendulum_length,
                    pendulum_mass=pendulum_mass)  # fmt: skip


@click.group("log")
def log_group() -> None:
    """Real robot logs: import one as a run folder."""


@log_group.command("import")
@click.argument("log_file", metavar="[LOG]", type=LOG_PATH, required=False)
@click.option("--example", type=RegistryChoice(names_of("logs", "EXAMPLES")), default=None,
              help="One of the lab's real logs pacro ships (hold: 40 s balancing; eight: 65 s "
                   "tracking the figure eight, with its reference) instead of LOG.")
@_format_option
@click.option("--reference", type=REFERENCE_PATH, default=None,
              help="Reference of tip offsets from the nominal tip (a tracking log).")
@click.option("--reference-format", type=RegistryChoice(names_of("tasks", "REFERENCE_FORMATS")),
              default=None,
              help="Its format [default: lab-wam for a lab-wam log, else rows (t, x, y, z)].")
@click.option("--reference-start", type=float, default=None, metavar="S",
              help="When the reference starts in the log [s] [default: the best-fitting lag].")
@click.option("--loops", type=click.IntRange(1), default=None,
              help="Plays of the reference [default: as many as the log holds].")
@_model_options
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              required=True, help="Run folder to write (as pacro run-* --out).")
@click.option("--plots/--no-plots", default=True, show_default=True)
@_handle_errors
def log_import(log_file: Path | None, example: str | None, fmt: str, reference: Path | None,
               reference_format: str | None,
               reference_start: float | None, loops: int | None, configuration: str,
               pendulum_length: float, pendulum_mass: float, out_dir: Path,
               plots: bool) -> None:  # fmt: skip
    """Read a real log and write it as a run folder: tip, target, errors, torques, plots.

    LOG is a file, or example:hold / example:eight (the lab's logs, shipped with pacro).
    """
    from .._io import check_writable_dir
    from ..logs import ImportSettings, format_log_run, measure_log, read_log, save_log_run

    if (log_file is None) == (example is None):
        raise click.UsageError("give the log as LOG or as --example NAME, not both")
    if example is not None:
        from ..logs import example as shipped

        log_file = shipped(example).log
        if reference is None:
            reference = shipped(example).reference

    settings = ImportSettings(model=_log_model(configuration, pendulum_length, pendulum_mass),
                              reference=None if reference is None else str(reference),
                              reference_format=reference_format,
                              reference_start=reference_start, loops=loops)  # fmt: skip
    log = read_log(log_file, fmt)
    if reference is not None:
        from ..tasks import load_reference

        load_reference(reference, settings.resolved_format(fmt), 1)  # before any work
    check_writable_dir(out_dir)
    run = measure_log(log, settings)
    click.echo(format_log_run(run))
    written = save_log_run(run, out_dir, plots=plots)
    click.echo(f"wrote {len(written)} files to {out_dir}")


@click.command("validate-log")
@click.argument("log_file", metavar="LOG", type=LOG_PATH)
@_format_option
@click.option("--friction", "frictions", multiple=True, default=("none", "identified"),
              show_default=True, metavar="NAME|PARAMS.json",
              help="Friction of the model (repeat to compare several).")
@click.option("--cutoff", type=float, default=4.0, show_default=True,
              help="Zero-lag low-pass cutoff of the signals [Hz].")
@_model_options
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Also write the comparison as JSON.")
@_handle_errors
def validate_log(log_file: Path, fmt: str, frictions: tuple[str, ...], cutoff: float,
                 configuration: str, pendulum_length: float, pendulum_mass: float,
                 json_path: Path | None) -> None:  # fmt: skip
    """Along a log: the torques pacro's model needs against the logged ones, per joint."""
    from dataclasses import asdict

    from .._io import check_writable_file, write_atomic
    from ..logs import read_log
    from ..logs.dynamics import compare, format_comparison
    from ..models.options import check_friction_name

    for friction in frictions:
        check_friction_name(friction, "friction")
    if json_path is not None:
        check_writable_file(json_path)
    log = read_log(log_file, fmt)
    model = _log_model(configuration, pendulum_length, pendulum_mass)
    results = []
    for friction in frictions:
        result = compare(log, model, friction, cutoff)
        click.echo(format_comparison(result))
        results.append(asdict(result))
    if json_path is not None:
        write_atomic(json_path, json.dumps({"log": str(log_file), "format": fmt,
                                            "comparisons": results}, indent=2) + "\n")
        click.echo(f"wrote {json_path}")


@click.command("identify")
@click.argument("log_files", metavar="LOG...", nargs=-1, required=True, type=LOG_PATH)
@_format_option
@click.option("--test", "test_files", multiple=True, metavar="LOG", type=LOG_PATH,
              help="Held-out log to test the fit on (repeatable).")
@click.option("--cutoff", type=float, default=4.0, show_default=True,
              help="Zero-lag low-pass cutoff of the signals [Hz].")
@click.option("--corrections", is_flag=True,
              help="Also fit a base tilt and a wrist payload, cross-validated (recorded, not "
                   "applied).")
@_model_options
@click.option("--out", "out_file", type=click.Path(dir_okay=False, path_type=Path),
              required=True, help="PARAMS.json to write (--friction / --plant-friction read it).")
@_handle_errors
def identify_command(log_files: tuple[Path, ...], fmt: str, test_files: tuple[Path, ...],
                     cutoff: float, corrections: bool, configuration: str,
                     pendulum_length: float, pendulum_mass: float,
                     out_file: Path) -> None:  # fmt: skip
    """Fit per-joint viscous and Coulomb friction, armature and torque offset to logs."""
    from .._io import check_writable_file, write_atomic
    from ..logs import read_log
    from ..logs.identify import format_identification, identify, residual_rms

    if out_file.suffix.lower() != ".json":
        raise click.BadParameter(f"{out_file}: give a PARAMS.json", param_hint="--out")
    check_writable_file(out_file)
    fits = [read_log(f, fmt) for f in log_files]
    tests = [read_log(f, fmt) for f in test_files]
    model = _log_model(configuration, pendulum_length, pendulum_mass)
    ident = identify(fits, model, cutoff)
    click.echo(format_identification(ident))
    figures = {}
    for log in tests:
        rows = {}
        for name, friction in (("default (no friction)", "none"),
                               ("lab's identified friction", "identified"),
                               ("these parameters", ident.params)):  # fmt: skip
            total, per = residual_rms(log, friction, model, cutoff)
            rows[name] = {"rms_nm": total, "per_joint_nm": list(per)}
        base, mine = rows["default (no friction)"]["rms_nm"], rows["these parameters"]["rms_nm"]
        click.echo(f"held out {log.path}: RMS residual " + ", ".join(
            f"{k} {v['rms_nm']:.3g}" for k, v in rows.items())
            + f" N m; {base / mine:.2f}x below the default")  # fmt: skip
        figures[log.path] = {**rows, "ratio_default_over_these": base / mine}
    extra = {}
    if corrections:
        from dataclasses import asdict

        from ..logs.corrections import check_corrections, format_corrections

        found = check_corrections(fits, model, cutoff)
        click.echo(format_corrections(found))
        extra = {"corrections": asdict(found)}
    write_atomic(out_file, ident.document(tests=figures, **extra))
    click.echo(f"wrote {out_file}")
