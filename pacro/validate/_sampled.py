"""Sampled comparison: kinematics and dynamics at random states."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair, unconstrained_copy
from .report import ValidationSettings


@dataclass(frozen=True)
class SampledErrors:
    """Absolute errors per sample for each sampled quantity.

    Attributes:
        errors: quantity -> array (samples, items) of absolute errors.
        scales: quantity -> magnitude of the quantity in each sample (samples,).
        items: quantity -> names of the items (joints or frames).
    """

    errors: dict[str, np.ndarray]
    scales: dict[str, np.ndarray]
    items: dict[str, tuple[str, ...]]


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


def compare_sampled(pair: ModelPair, settings: ValidationSettings) -> SampledErrors:
    """Forward kinematics, mass matrix, bias, gravity, inverse and forward dynamics per sample.

    Damping and armature enter both sides (Pinocchio: armature in CRBA/RNEA/ABA, damping added
    as -D v). MuJoCo's frictionloss is a soft constraint with no Pinocchio counterpart, so it is
    switched off for the sampled dynamics and compared statically.
    """
    pm, mm = pair.pin_model, pair.mj_model
    pd = pm.createData()
    mm_local = unconstrained_copy(mm)
    md = mujoco.MjData(mm_local)
    states = draw_states(pair, settings)
    n, nv = settings.samples, pair.nv
    pv, mv = pair.pin_v_index, pair.mj_v_index
    damping = pm.damping[pv]
    nf = len(pair.frames)
    full_m = np.zeros((mm.nv, mm.nv))
    err = {k: np.zeros((n, nv)) for k in ("mass matrix", "bias forces", "gravity",
                                          "inverse dynamics", "forward dynamics")}  # fmt: skip
    err["frame position"] = np.zeros((n, nf))
    err["frame orientation"] = np.zeros((n, nf))
    scale = {key: np.zeros(n) for key in err}
    zero_v = np.zeros(pm.nv)
    for k in range(n):
        q_pin = pair.to_pin_q(states["q"][k])
        v_pin = pair.to_pin_v(states["v"][k])
        a_pin = pair.to_pin_v(states["a"][k])
        tau = states["tau"][k]
        md.qpos[:] = pair.to_mj_q(states["q"][k])
        md.qvel[:] = pair.to_mj_v(states["v"][k])
        md.qfrc_applied[:] = pair.to_mj_v(tau)
        md.ctrl[:] = 0.0
        mujoco.mj_forward(mm_local, md)
        # kinematics
        pin.framesForwardKinematics(pm, pd, q_pin)
        for i, f in enumerate(pair.frames):
            if f.mj_type == "site":
                mpos, mrot = md.site_xpos[f.mj_id], md.site_xmat[f.mj_id].reshape(3, 3)
            else:
                mpos, mrot = md.xpos[f.mj_id], md.xmat[f.mj_id].reshape(3, 3)
            placement = pd.oMf[f.pin_frame]
            err["frame position"][k, i] = np.linalg.norm(placement.translation - mpos)
            err["frame orientation"][k, i] = np.linalg.norm(pin.log3(placement.rotation.T @ mrot))
            scale["frame position"][k] = max(scale["frame position"][k], np.abs(mpos).max())
        scale["frame orientation"][k] = np.pi
        # mass matrix (Pinocchio fills the upper triangle)
        m_pin = pin.crba(pm, pd, q_pin)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        mujoco.mj_fullM(mm_local, md, full_m)
        e = np.abs(m_pin[np.ix_(pv, pv)] - full_m[np.ix_(mv, mv)])
        err["mass matrix"][k] = e.max(axis=1)
        scale["mass matrix"][k] = np.abs(full_m).max()
        # bias forces and forward dynamics at the sampled velocity
        _store(err, scale, "bias forces", k, pin.nle(pm, pd, q_pin, v_pin)[pv], md.qfrc_bias[mv])
        tau_pin = pair.to_pin_v(tau - damping * states["v"][k])
        _store(err, scale, "forward dynamics", k, pin.aba(pm, pd, q_pin, v_pin, tau_pin)[pv],
               md.qacc[mv])  # fmt: skip
        # inverse dynamics: MuJoCo's qfrc_inverse = M a + bias - passive
        md.qacc[:] = pair.to_mj_v(states["a"][k])
        mujoco.mj_inverse(mm_local, md)
        tau_id = pin.rnea(pm, pd, q_pin, v_pin, a_pin)[pv] + damping * states["v"][k]
        _store(err, scale, "inverse dynamics", k, tau_id, md.qfrc_inverse[mv])
        # gravity alone
        md.qvel[:] = 0.0
        mujoco.mj_forward(mm_local, md)
        g_pin = pin.rnea(pm, pd, q_pin, zero_v, zero_v)[pv]
        _store(err, scale, "gravity", k, g_pin, md.qfrc_bias[mv])
    names = tuple(j.name for j in pair.joints)
    frames = tuple(f.name for f in pair.frames)
    items = {k: (frames if k.startswith("frame") else names) for k in err}
    return SampledErrors(err, scale, items)


def _store(err: dict, scale: dict, key: str, k: int, a: np.ndarray, b: np.ndarray) -> None:
    err[key][k] = np.abs(a - b)
    scale[key][k] = np.abs(b).max()
