"""Sampled comparison: kinematics and dynamics at random states."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair, unconstrained_copy
from ._precision import SAFETY
from .report import ValidationSettings


@dataclass(frozen=True)
class SampledErrors:
    """Absolute errors per sample for each sampled quantity.

    Attributes:
        errors: quantity -> array (samples, items) of absolute errors.
        scales: quantity -> magnitude of the quantity in each sample (samples,).
        items: quantity -> names of the items (joints or frames).
        allowances: quantity -> array (samples, items) of what the printed precision of the
            files allows (zeros for files printed at full precision).
    """

    errors: dict[str, np.ndarray]
    scales: dict[str, np.ndarray]
    items: dict[str, tuple[str, ...]]
    allowances: dict[str, np.ndarray]


def draw_states(pair: ModelPair, settings: ValidationSettings) -> dict[str, np.ndarray]:
    """Random states like the report's script: q within limits, dq, tau, ddq uniform."""
    rng = np.random.default_rng(settings.seed)
    n, nv = settings.samples, pair.nv
    lo, hi = pair.sampling_range()
    margin = 1e-3 * (hi - lo)  # stay clear of MuJoCo's limit constraints
    return {
        "q": rng.uniform(lo + margin, hi - margin, (n, nv)),
        "v": rng.uniform(-settings.velocity_range, settings.velocity_range, (n, nv)),
        "tau": rng.uniform(-settings.torque_range, settings.torque_range, (n, nv)),
        "a": rng.uniform(-settings.acceleration_range, settings.acceleration_range, (n, nv)),
    }


def _pin_side(pair: ModelPair, pm: pin.Model, pd: pin.Data, q_angles: np.ndarray,
              v: np.ndarray, a: np.ndarray, tau: np.ndarray) -> dict[str, np.ndarray]:
    """Every sampled quantity of the Pinocchio model at one state (matched joints/frames)."""
    pv = pair.pin_v_index
    q_pin, v_pin, a_pin = pair.to_pin_q(q_angles), pair.to_pin_v(v), pair.to_pin_v(a)
    damping = pm.damping[pv]
    zero_v = np.zeros(pm.nv)
    pin.framesForwardKinematics(pm, pd, q_pin)
    frames = [pd.oMf[f.pin_frame] for f in pair.frames]
    m_pin = pin.crba(pm, pd, q_pin)  # Pinocchio fills the upper triangle
    m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
    tau_pin = pair.to_pin_v(tau - damping * v)
    return {
        "frame position": np.array([f.translation for f in frames]).reshape(-1, 3),
        "frame orientation": np.array([f.rotation for f in frames]).reshape(-1, 3, 3),
        "mass matrix": m_pin[np.ix_(pv, pv)],
        "bias forces": pin.nle(pm, pd, q_pin, v_pin)[pv],
        "forward dynamics": pin.aba(pm, pd, q_pin, v_pin, tau_pin)[pv],
        "inverse dynamics": pin.rnea(pm, pd, q_pin, v_pin, a_pin)[pv] + damping * v,
        "gravity": pin.rnea(pm, pd, q_pin, zero_v, zero_v)[pv],
    }


def _per_item(quantity: str, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Absolute error per joint or frame."""
    if quantity == "frame position":
        return np.linalg.norm(a - b, axis=1)
    if quantity == "frame orientation":
        return np.array([np.linalg.norm(pin.log3(x.T @ y)) for x, y in zip(a, b, strict=True)])
    if quantity == "mass matrix":
        return np.abs(a - b).max(axis=1)
    return np.abs(a - b)


def compare_sampled(
    pair: ModelPair,
    settings: ValidationSettings,
    perturbed: Sequence[pin.Model] = (),
    unit: float = 0.0,
) -> SampledErrors:
    """Forward kinematics, mass matrix, bias, gravity, inverse and forward dynamics per sample.

    Damping and armature enter both sides (Pinocchio: armature in CRBA/RNEA/ABA, damping added
    as -D v). MuJoCo's frictionloss is a soft constraint with no Pinocchio counterpart, so it is
    switched off for the sampled dynamics and compared statically. ``perturbed`` models (the
    URDF within its printed precision, relative size ``unit``) give the allowance of every
    sample: the largest change rounding can make there plus ``unit`` of the quantity's
    magnitude, times :data:`~pacro.validate._precision.SAFETY`.
    """
    pm, mm = pair.pin_model, pair.mj_model
    pd = pm.createData()
    pds = [m.createData() for m in perturbed]
    mm_local = unconstrained_copy(mm)
    md = mujoco.MjData(mm_local)
    states = draw_states(pair, settings)
    n, nv, nf = settings.samples, pair.nv, len(pair.frames)
    mv = pair.mj_v_index
    full_m = np.zeros((mm.nv, mm.nv))
    keys = ("frame position", "frame orientation", "mass matrix", "bias forces", "gravity",
            "inverse dynamics", "forward dynamics")  # fmt: skip
    width = {k: (nf if k.startswith("frame") else nv) for k in keys}
    err = {k: np.zeros((n, width[k])) for k in keys}
    allow = {k: np.zeros((n, width[k])) for k in keys}
    scale = {k: np.zeros(n) for k in keys}
    for k in range(n):
        q, v, a, tau = (states[x][k] for x in ("q", "v", "a", "tau"))
        md.qpos[:] = pair.to_mj_q(q)
        md.qvel[:] = pair.to_mj_v(v)
        md.qfrc_applied[:] = pair.to_mj_v(tau)
        md.ctrl[:] = 0.0
        mujoco.mj_forward(mm_local, md)
        mj: dict[str, np.ndarray] = {}
        mj["frame position"] = np.array(
            [md.site_xpos[f.mj_id] if f.mj_type == "site" else md.xpos[f.mj_id]
             for f in pair.frames]).reshape(-1, 3)  # fmt: skip
        mj["frame orientation"] = np.array(
            [(md.site_xmat[f.mj_id] if f.mj_type == "site" else md.xmat[f.mj_id]).reshape(3, 3)
             for f in pair.frames]).reshape(-1, 3, 3)  # fmt: skip
        mujoco.mj_fullM(mm_local, md, full_m)
        mj["mass matrix"] = full_m[np.ix_(mv, mv)].copy()
        mj["bias forces"] = md.qfrc_bias[mv].copy()
        mj["forward dynamics"] = md.qacc[mv].copy()
        md.qacc[:] = pair.to_mj_v(a)  # inverse dynamics: qfrc_inverse = M a + bias - passive
        mujoco.mj_inverse(mm_local, md)
        mj["inverse dynamics"] = md.qfrc_inverse[mv].copy()
        md.qvel[:] = 0.0  # gravity alone
        mujoco.mj_forward(mm_local, md)
        mj["gravity"] = md.qfrc_bias[mv].copy()
        ours = _pin_side(pair, pm, pd, q, v, a, tau)
        for key in keys:
            err[key][k] = _per_item(key, ours[key], mj[key])
            scale[key][k] = np.pi if key == "frame orientation" else float(
                np.abs(mj[key]).max()) if mj[key].size else 0.0  # fmt: skip
        for model, data in zip(perturbed, pds, strict=True):
            other = _pin_side(pair, model, data, q, v, a, tau)
            for key in keys:
                allow[key][k] = np.maximum(allow[key][k], _per_item(key, other[key], ours[key]))
    names = tuple(j.name for j in pair.joints)
    frames = tuple(f.name for f in pair.frames)
    items = {k: (frames if k.startswith("frame") else names) for k in err}
    # Rounding moves a quantity by ~unit of its magnitude at least (the floor), more where the
    # algorithm amplifies it (what the perturbed models show).
    allowances = {k: SAFETY * (v + (unit * scale[k][:, None] if perturbed else 0.0))
                  for k, v in allow.items()}  # fmt: skip
    return SampledErrors(err, scale, items, allowances)
