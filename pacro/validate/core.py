"""Validate that a URDF and an MJCF describe the same robot."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from ..models import FRAMES, MOUNTS, PRESETS, WamParams, generate, preset_params
from ._observe import mark_observable
from ._pair import ModelPair
from ._precision import FULL_PRECISION, SAFETY, perturbed_models, rounding_unit
from ._rollout import SUPPORTED_INTEGRATORS, agreement_horizon, rollout
from ._sampled import compare_sampled
from ._static import UNITS, compare_static, difference, pin_values
from .plausibility import check_mj_model
from .report import Finding, QuantityResult, ValidationReport, ValidationSettings

BUILTIN_FRAMES: tuple[tuple[str, str], ...] = tuple((f, f) for f in FRAMES)
"""Frame pairs of pacro's own models: URDF link name = MJCF site name."""

_UNITS = {
    "frame position": "m", "frame orientation": "rad", "mass matrix": "kg m^2",
    "bias forces": "N m", "gravity": "N m", "inverse dynamics": "N m",
    "forward dynamics": "rad/s^2", **UNITS,
}  # fmt: skip


def _judge(pair: ModelPair, findings: list[Finding], settings: ValidationSettings,
           perturbed: list, unit: float) -> list[Finding]:  # fmt: skip
    """Set each finding's allowance (printed precision) and tolerance."""
    tol = settings.tolerances
    nominal = pin_values(pair)
    variants = [pin_values(pair, m) for m in perturbed]
    mj_axes = {f.item: f.mjcf_value for f in findings if f.quantity == "joint axis"}
    kinds = {j.name: j.kind for j in pair.joints}
    out = []
    for f in findings:
        key = (f.quantity, f.item)
        axis = mj_axes.get(f.item) if kinds.get(f.item) == "revolute" else None
        moved = max((difference(f.quantity, v[key], nominal[key],
                                axis if f.quantity == "joint placement" else None)[0]
                     for v in variants), default=0.0)  # fmt: skip
        # at least `unit` of the value itself (a printed number is rounded where it stands)
        allowance = SAFETY * (moved + unit * f.scale) if variants else 0.0
        out.append(replace(f, allowance=float(allowance),
                           tolerance=float(tol.bound(f.scale) + allowance)))  # fmt: skip
    return out


def _static_results(findings: list[Finding]) -> list[QuantityResult]:
    results = []
    by_quantity: dict[str, list[Finding]] = {}
    for f in findings:
        by_quantity.setdefault(f.quantity, []).append(f)
    for quantity, rows in by_quantity.items():
        ratios = [r.error / r.tolerance if r.tolerance > 0 else (0 if r.error == 0 else np.inf)
                  for r in rows]  # fmt: skip
        worst = rows[int(np.argmax(ratios))]
        passed = all(r.passed for r in rows)
        results.append(QuantityResult(
            quantity=quantity, group="static", unit=_UNITS[quantity],
            max_error=max(r.error for r in rows),
            mean_error=float(np.mean([r.error for r in rows])), tolerance=worst.tolerance,
            worst_item=worst.item, worst_sample=None, per_item={r.item: r.error for r in rows},
            passed=passed, detail="" if passed else worst.description,
        ))  # fmt: skip
    return results


def _sampled_results(sampled, settings: ValidationSettings) -> list[QuantityResult]:
    out = []
    for quantity, err in sampled.errors.items():
        if err.size == 0:
            continue
        items = sampled.items[quantity]
        # Each sample is judged against its own magnitude (states near a singularity have
        # huge accelerations; they must not loosen the test of every other sample).
        bounds = settings.tolerances.bound(sampled.scales[quantity])[:, None] + \
            sampled.allowances[quantity]  # fmt: skip
        ratio = err / np.maximum(bounds, 1e-300)
        sample, item = divmod(int(np.argmax(ratio)), err.shape[1])
        out.append(QuantityResult(
            quantity=quantity, group="sampled", unit=_UNITS[quantity],
            max_error=float(err.max()), mean_error=float(err.mean()),
            tolerance=float(bounds[sample, item]), worst_item=items[item], worst_sample=sample,
            per_item={n: float(err[:, i].max()) for i, n in enumerate(items)},
            passed=bool(ratio.max() <= 1.0),
            detail=f"worst relative to its tolerance: sample {sample}, error "
                   f"{err[sample, item]:.3g}",
        ))  # fmt: skip
    return out


def _rollout_results(roll, settings: ValidationSettings, pair: ModelPair) -> list[QuantityResult]:
    tol = settings.tolerances
    out = []
    for quantity, err, allow, items in (
        ("rollout joints", roll.joint_error, roll.joint_allowance, [j.name for j in pair.joints]),
        ("rollout frames", roll.frame_error, roll.frame_allowance, [f.name for f in pair.frames]),
    ):
        if err.size == 0:
            continue
        excess = err - allow  # what rounding of the printed numbers does not explain
        per_item_h = {n: agreement_horizon(roll.t, excess[:, i], tol.rollout_atol)
                      for i, n in enumerate(items)}  # fmt: skip
        horizon = min(per_item_h.values())
        window = roll.t <= tol.rollout_horizon + 1e-12
        in_window = err[window] if window.any() else err[:1]
        step, item = divmod(int(np.argmax(in_window)), err.shape[1])
        passed = horizon >= min(tol.rollout_horizon, float(roll.t[-1])) - 1e-12
        explained = " beyond what rounding explains" if np.any(allow > 0) else ""
        detail = (f"{roll.integrator}: agree within {tol.rollout_atol:g}{explained} for "
                  f"{horizon:.3f} s (required {tol.rollout_horizon:g} s); after "
                  f"{roll.t[-1]:.2f} s the largest divergence is {float(err[-1].max()):.3g}")
        out.append(QuantityResult(
            quantity=quantity, group="rollout", unit="rad" if quantity == "rollout joints" else "m",
            max_error=float(in_window.max()), mean_error=float(in_window.mean()),
            tolerance=tol.rollout_atol + float(allow[window].max() if window.any() else 0.0),
            worst_item=items[item], worst_sample=step, per_item=per_item_h, passed=passed,
            detail=detail,
        ))  # fmt: skip
    return out


def validate_pair(pair: ModelPair, settings: ValidationSettings | None = None) -> ValidationReport:
    """Compare the two models of ``pair`` statically, at random states and in a rollout.

    Unless ``settings.strict``, each quantity is judged against its tolerances plus what the
    precision the two files are printed with allows (see :mod:`pacro.validate._precision`).

    Args:
        pair: The loaded and matched models.
        settings: Sample count, seed, tolerances.

    Returns:
        The report; ``report.passed`` says whether every quantity is within tolerance,
        ``report.discrepancies`` lists every static difference in chain order and
        ``report.diagnosis`` names the first.
    """
    settings = settings or ValidationSettings()
    timings: dict[str, float] = {}
    notes: list[str] = []
    unit = 0.0 if settings.strict else (rounding_unit(pair.urdf_digits)
                                        + rounding_unit(pair.mjcf_digits))  # fmt: skip
    perturbed = perturbed_models(pair.pin_model, unit, settings.seed)
    t0 = time.perf_counter()
    findings = _judge(pair, compare_static(pair), settings, perturbed, unit)
    findings = mark_observable(pair, findings, settings.seed)
    results = _static_results(findings)
    discrepancies = [f for f in findings if not f.passed]
    diagnosis = discrepancies[0].description if discrepancies else None
    for missing in pair.missing_frames:
        results.append(QuantityResult(
            quantity="frames present", group="static", unit="-", max_error=np.inf,
            mean_error=np.inf, tolerance=0.0, worst_item=missing.split(":")[0][6:],
            worst_sample=None, per_item={}, passed=False, detail=missing))  # fmt: skip
        diagnosis = diagnosis or missing
    timings["static_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sampled = compare_sampled(pair, settings, perturbed, unit)
    results += _sampled_results(sampled, settings)
    timings["sampled_s"] = time.perf_counter() - t0
    if np.any(pair.mj_model.dof_frictionloss > 0):
        notes.append(
            "MuJoCo frictionloss is a soft constraint with no Pinocchio counterpart: "
            "compared statically, excluded from sampled dynamics and the rollout"
        )
    if pair.mj_model.neq:
        notes.append(
            f"the MJCF has {pair.mj_model.neq} equality constraint(s) (MuJoCo's URDF "
            "importer makes them from <mimic> joints) that the Pinocchio model lacks: "
            "excluded from the sampled dynamics and the rollout"
        )
    t0 = time.perf_counter()
    roll = rollout(pair, settings, perturbed)
    if roll is None and settings.rollout_time > 0:
        notes.append(
            "rollout skipped: Pinocchio replicates only the MJCF integrators "
            f"{', '.join(SUPPORTED_INTEGRATORS)}"
        )
    elif roll is not None:
        results += _rollout_results(roll, settings, pair)
    timings["rollout_s"] = time.perf_counter() - t0
    if diagnosis is None:
        failing = [r for r in results if not r.passed]
        if failing:
            r = failing[0]
            diagnosis = (
                f"no static difference found; {r.quantity} differs most at "
                f"{r.worst_item} ({r.max_error:.3g} {r.unit} > {r.tolerance:.3g})"
            )
    notes += _precision_notes(pair, findings, settings, unit)
    plausible = check_mj_model(pair.mj_model, pair.mjcf_source)
    flags = tuple(b.description for b in plausible.bodies if not b.plausible)
    return ValidationReport(pair.urdf_source, pair.mjcf_source,
                            tuple(j.name for j in pair.joints), tuple(f.name for f in pair.frames),
                            settings, tuple(results), diagnosis, tuple(notes), timings,
                            tuple(discrepancies), tuple(pair.matching), flags)  # fmt: skip


def _precision_notes(pair: ModelPair, findings: list[Finding], settings: ValidationSettings,
                     unit: float) -> list[str]:  # fmt: skip
    notes = []
    digits = f"URDF {pair.urdf_digits}, MJCF {pair.mjcf_digits} significant digits"
    if unit > 0:
        rounded = [f for f in findings if f.passed and f.error > settings.tolerances.bound(
            f.scale)]  # fmt: skip
        notes.append(f"printed precision: {digits}; each quantity is allowed what rounding "
                     f"to that precision can change ({len(rounded)} static value(s) differ "
                     "only by rounding); --strict judges against the tolerances alone")
    elif settings.strict and min(pair.urdf_digits, pair.mjcf_digits) < FULL_PRECISION:
        notes.append(f"strict: printed precision ({digits}) not taken into account")
    return notes


def validate_files(
    urdf: str,
    mjcf: str,
    *,
    frames: Sequence[tuple[str, str]] = (),
    joint_map: Mapping[str, str] | None = None,
    settings: ValidationSettings | None = None,
) -> ValidationReport:
    """Load a URDF and an MJCF file and validate them against each other.

    Raises:
        ModelFileError: A file is missing, malformed or rejected.
        JointMatchError: The joints cannot be matched.
    """
    pair = ModelPair.load(urdf, mjcf, joint_map=joint_map, frames=frames)
    return validate_pair(pair, settings)


def validate_builtin(
    params: WamParams | None = None, settings: ValidationSettings | None = None
) -> ValidationReport:
    """Validate pacro's own generated URDF/MJCF pair of a setup (in memory)."""
    files = generate(params)
    pair = ModelPair.load(files.urdf, files.mjcf, is_text=True, frames=BUILTIN_FRAMES)
    pair.urdf_source, pair.mjcf_source = files.urdf_filename, files.mjcf_filename
    return validate_pair(pair, settings)


def builtin_setups() -> list[WamParams]:
    """Every built-in model: both mounts, each preset."""
    return [preset_params(p, m) for p in PRESETS for m in MOUNTS]
