"""Validate that a URDF and an MJCF describe the same robot."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence

import numpy as np

from ..models import FRAMES, MOUNTS, PRESETS, WamParams, generate, preset_params
from ._pair import ModelPair
from ._rollout import SUPPORTED_INTEGRATORS, agreement_horizon, rollout
from ._sampled import compare_sampled
from ._static import compare_static
from .report import QuantityResult, ValidationReport, ValidationSettings

BUILTIN_FRAMES: tuple[tuple[str, str], ...] = tuple((f, f) for f in FRAMES)
"""Frame pairs of pacro's own models: URDF link name = MJCF site name."""

_UNITS = {
    "frame position": "m", "frame orientation": "rad", "mass matrix": "kg m^2",
    "bias forces": "N m", "gravity": "N m", "inverse dynamics": "N m",
    "forward dynamics": "rad/s^2", "body mass": "kg", "body COM": "m", "body inertia": "kg m^2",
    "joint axis": "-", "joint placement": "m", "position limits": "rad", "torque limit": "N m",
    "damping": "N m s/rad", "friction": "N m", "armature": "kg m^2",
}  # fmt: skip


def _static_results(findings, settings: ValidationSettings):
    tol = settings.tolerances
    results, first_bad = [], None
    by_quantity: dict[str, list] = {}
    for f in findings:
        by_quantity.setdefault(f[0], []).append(f)
        quantity, _, err, scale, desc = f
        if first_bad is None and not err <= tol.bound(scale):
            first_bad = desc
    for quantity, rows in by_quantity.items():
        errs = np.array([r[2] for r in rows])
        scale = max(r[3] for r in rows)
        worst = int(np.argmax(errs))
        bound = tol.bound(scale)
        passed = all(r[2] <= tol.bound(r[3]) for r in rows)
        results.append(QuantityResult(
            quantity, "static", _UNITS[quantity], float(errs.max()), float(errs.mean()), bound,
            rows[worst][1], None, {r[1]: r[2] for r in rows}, passed,
            "" if passed else rows[worst][4],
        ))  # fmt: skip
    return results, first_bad


def _sampled_results(sampled, settings: ValidationSettings) -> list[QuantityResult]:
    out = []
    for quantity, err in sampled.errors.items():
        if err.size == 0:
            continue
        items = sampled.items[quantity]
        # Each sample is judged against its own magnitude (states near a singularity have
        # huge accelerations; they must not loosen the test of every other sample).
        bounds = settings.tolerances.bound(sampled.scales[quantity])
        ratio = err / np.maximum(bounds, 1e-300)[:, None]
        sample, item = divmod(int(np.argmax(ratio)), err.shape[1])
        out.append(QuantityResult(
            quantity, "sampled", _UNITS[quantity], float(err.max()), float(err.mean()),
            float(bounds[sample]), items[item], sample,
            {n: float(err[:, i].max()) for i, n in enumerate(items)}, bool(ratio.max() <= 1.0),
            f"worst relative to its tolerance: sample {sample}, error {err[sample, item]:.3g}",
        ))  # fmt: skip
    return out


def _rollout_results(roll, settings: ValidationSettings, pair: ModelPair) -> list[QuantityResult]:
    tol = settings.tolerances
    out = []
    for quantity, err, items in (
        ("rollout joints", roll.joint_error, [j.name for j in pair.joints]),
        ("rollout frames", roll.frame_error, [f.name for f in pair.frames]),
    ):
        if err.size == 0:
            continue
        per_item_h = {n: agreement_horizon(roll.t, err[:, i], tol.rollout_atol)
                      for i, n in enumerate(items)}  # fmt: skip
        horizon = min(per_item_h.values())
        window = roll.t <= tol.rollout_horizon + 1e-12
        in_window = err[window] if window.any() else err[:1]
        flat = int(np.argmax(in_window))
        step, item = divmod(flat, err.shape[1])
        passed = horizon >= min(tol.rollout_horizon, float(roll.t[-1])) - 1e-12
        detail = (f"{roll.integrator}: agree within {tol.rollout_atol:g} for {horizon:.3f} s "
                  f"(required {tol.rollout_horizon:g} s); after {roll.t[-1]:.2f} s the largest "
                  f"divergence is {float(err[-1].max()):.3g}")  # fmt: skip
        out.append(QuantityResult(
            quantity, "rollout", "rad" if quantity == "rollout joints" else "m",
            float(in_window.max()), float(in_window.mean()), tol.rollout_atol, items[item], step,
            per_item_h, passed, detail,
        ))  # fmt: skip
    return out


def validate_pair(pair: ModelPair, settings: ValidationSettings | None = None) -> ValidationReport:
    """Compare the two models of ``pair`` statically, at random states and in a rollout.

    Args:
        pair: The loaded and matched models.
        settings: Sample count, seed, tolerances.

    Returns:
        The report; ``report.passed`` says whether every quantity is within tolerance and
        ``report.diagnosis`` names the first body or joint (in chain order) that differs.
    """
    settings = settings or ValidationSettings()
    timings: dict[str, float] = {}
    notes: list[str] = []
    t0 = time.perf_counter()
    findings = compare_static(pair)
    results, diagnosis = _static_results(findings, settings)
    for missing in pair.missing_frames:
        results.append(
            QuantityResult(
                "frames present",
                "static",
                "-",
                np.inf,
                np.inf,
                0.0,
                missing.split(":")[0][6:],
                None,
                {},
                False,
                missing,
            )
        )
        diagnosis = diagnosis or missing
    timings["static_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sampled = compare_sampled(pair, settings)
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
    roll = rollout(pair, settings)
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
    static_rel = [f[2] / f[3] for f in findings if f[3] > 0 and np.isfinite(f[2])]
    if static_rel and 1e-8 < max(static_rel) < 1e-5:
        notes.append(
            f"the largest static difference is {max(static_rel):.2g} relative: the level of "
            "MuJoCo's XML writer (6 significant digits), as in an MJCF saved by MuJoCo's URDF "
            "importer; accept it with rtol 1e-5"
        )
    return ValidationReport(pair.urdf_source, pair.mjcf_source,
                            tuple(j.name for j in pair.joints), tuple(f.name for f in pair.frames),
                            settings, tuple(results), diagnosis, tuple(notes), timings)  # fmt: skip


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
