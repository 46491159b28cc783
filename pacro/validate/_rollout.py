"""Open-loop rollout: the same torques in MuJoCo and in a Pinocchio replica of its integrator."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair, unconstrained_copy
from ._precision import SAFETY
from .report import ValidationSettings

SUPPORTED_INTEGRATORS = ("Euler", "RK4")


@dataclass(frozen=True)
class RolloutErrors:
    """Divergence of the two rollouts over time.

    Attributes:
        t: Time of each step [s].
        joint_error: |q_pin - q_mj| per step and joint [rad or m].
        frame_error: Position divergence per step and frame [m].
        integrator: MuJoCo integrator that Pinocchio replicated.
        joint_allowance: Divergence the printed precision of the files explains, per step and
            joint (Pinocchio rollouts of the URDF perturbed within that precision).
        frame_allowance: The same for the frames.
    """

    t: np.ndarray
    joint_error: np.ndarray
    frame_error: np.ndarray
    integrator: str
    joint_allowance: np.ndarray
    frame_allowance: np.ndarray


def _integrator_name(mm: mujoco.MjModel) -> str:
    return {
        int(mujoco.mjtIntegrator.mjINT_EULER): "Euler",
        int(mujoco.mjtIntegrator.mjINT_RK4): "RK4",
        int(mujoco.mjtIntegrator.mjINT_IMPLICIT): "implicit",
        int(mujoco.mjtIntegrator.mjINT_IMPLICITFAST): "implicitfast",
    }.get(int(mm.opt.integrator), str(mm.opt.integrator))


def rollout(pair: ModelPair, settings: ValidationSettings,
            perturbed: Sequence[pin.Model] = ()) -> RolloutErrors | None:  # fmt: skip
    """Apply one seeded torque sequence open loop from the same state in both simulators.

    The start state is the MJCF's first keyframe, else ``qpos0``, at rest. The rollout stops
    early if either simulator produces a non-finite state (an unstable system can blow up).

    The sequence is MuJoCo's gravity compensation at the start state plus a smooth random torque
    per joint (a sine of random frequency and phase whose amplitude accelerates that joint by
    about 10 % of ``acceleration_range``), held for each step. Pinocchio integrates
    with the MJCF's own timestep and integrator: semi-implicit Euler with MuJoCo's implicit joint
    damping, (M + h D) a = tau - b - D v, or classic RK4.

    Returns:
        The divergence, or ``None`` if the MJCF's integrator is not replicated here.
    """
    pm, mm = pair.pin_model, pair.mj_model
    name = _integrator_name(mm)
    if name not in SUPPORTED_INTEGRATORS or settings.rollout_time <= 0:
        return None
    # Pinocchio has no contacts, joint-limit or friction-loss constraints: compare without them.
    mm_local = unconstrained_copy(mm, mujoco.mjtDisableBit.mjDSBL_CONTACT,
                                  mujoco.mjtDisableBit.mjDSBL_LIMIT)  # fmt: skip
    md = mujoco.MjData(mm_local)
    h = float(mm.opt.timestep)
    steps = max(1, int(round(settings.rollout_time / h)))
    # Start from the MJCF's first keyframe (a named configuration) if it has one.
    start = mm.key_qpos[0] if mm.nkey else mm.qpos0
    angles0 = np.asarray(start)[[j.mj_q for j in pair.joints]].copy()
    md.qpos[:] = pair.to_mj_q(angles0)
    mujoco.mj_forward(mm_local, md)
    g0 = md.qfrc_bias[pair.mj_v_index].copy()
    full_m = np.zeros((mm.nv, mm.nv))
    mujoco.mj_fullM(mm_local, md, full_m)
    rng = np.random.default_rng(settings.seed)
    # Torques that accelerate each joint by ~10 % of acceleration_range, whatever its inertia.
    amp = 0.1 * settings.acceleration_range * np.diag(full_m)[pair.mj_v_index]
    amp *= rng.uniform(0.5, 1.0, pair.nv)
    freq = rng.uniform(0.5, 3.0, pair.nv)
    phase = rng.uniform(0.0, 2 * np.pi, pair.nv)
    t = np.arange(steps) * h
    taus = g0 + amp * np.sin(2 * np.pi * freq * t[:, None] + phase)

    ours = _pin_trajectory(pair, pm, angles0, taus, h, name)
    mj_q_index = [j.mj_q for j in pair.joints]
    mj_angles = np.full((steps, pair.nv), np.nan)
    mj_frames = np.full((steps, len(pair.frames), 3), np.nan)
    for k in range(steps):
        md.qfrc_applied[:] = pair.to_mj_v(taus[k])
        mujoco.mj_step(mm_local, md)
        mujoco.mj_kinematics(mm_local, md)  # mj_step leaves positions of the pre-step state
        if not np.all(np.isfinite(md.qpos)):
            break
        mj_angles[k] = md.qpos[mj_q_index]
        for i, f in enumerate(pair.frames):
            mj_frames[k, i] = md.site_xpos[f.mj_id] if f.mj_type == "site" else md.xpos[f.mj_id]
    joint_err, frame_err = _divergence(ours, (mj_angles, mj_frames))
    joint_allow, frame_allow = np.zeros_like(joint_err), np.zeros_like(frame_err)
    for model in perturbed:  # the envelope that rounding of the printed numbers can explain
        ja, fa = _divergence(_pin_trajectory(pair, model, angles0, taus, h, name), ours)
        joint_allow, frame_allow = np.maximum(joint_allow, ja), np.maximum(frame_allow, fa)
    return RolloutErrors((np.arange(steps) + 1) * h, joint_err, frame_err, name,
                         SAFETY * joint_allow, SAFETY * frame_allow)  # fmt: skip


def _divergence(a: tuple[np.ndarray, np.ndarray],
                b: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Joint and frame divergence of two trajectories (inf once either is not finite)."""
    joint = np.abs(a[0] - b[0])
    frame = np.linalg.norm(a[1] - b[1], axis=2) if a[1].size else np.zeros(joint.shape[:1] + (0,))
    bad = ~(np.all(np.isfinite(joint), axis=1) & np.all(np.isfinite(frame), axis=1))
    if bad.any():
        first = int(np.argmax(bad))
        joint[first:], frame[first:] = np.inf, np.inf
    return joint, frame


def _pin_trajectory(pair: ModelPair, pm: pin.Model, angles0: np.ndarray, taus: np.ndarray,
                    h: float, name: str) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Joint angles and frame positions after each step of Pinocchio's replica integrator."""
    pd = pm.createData()
    damping = pm.damping.copy()
    q, v = pair.to_pin_q(angles0), np.zeros(pm.nv)
    steps = taus.shape[0]
    angles = np.full((steps, pair.nv), np.nan)
    frames = np.full((steps, len(pair.frames), 3), np.nan)

    def accel(qc: np.ndarray, vc: np.ndarray, tau_pin: np.ndarray) -> np.ndarray:
        return pin.aba(pm, pd, qc, vc, tau_pin - damping * vc)

    for k in range(steps):
        tau_pin = pair.to_pin_v(taus[k])
        if name == "Euler":
            m = pin.crba(pm, pd, q)
            m = np.triu(m) + np.triu(m, 1).T + h * np.diag(damping)
            a = np.linalg.solve(m, tau_pin - pin.nle(pm, pd, q, v) - damping * v)
            v = v + h * a
            q = pin.integrate(pm, q, h * v)
        else:
            k1v, k1a = v, accel(q, v, tau_pin)
            q2 = pin.integrate(pm, q, 0.5 * h * k1v)
            k2v = v + 0.5 * h * k1a
            k2a = accel(q2, k2v, tau_pin)
            q3 = pin.integrate(pm, q, 0.5 * h * k2v)
            k3v = v + 0.5 * h * k2a
            k3a = accel(q3, k3v, tau_pin)
            q4 = pin.integrate(pm, q, h * k3v)
            k4v = v + h * k3a
            k4a = accel(q4, k4v, tau_pin)
            q = pin.integrate(pm, q, h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v))
            v = v + h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            break
        angles[k] = _angles(pair, q)
        pin.framesForwardKinematics(pm, pd, q)
        for i, f in enumerate(pair.frames):
            frames[k, i] = pd.oMf[f.pin_frame].translation
    return angles, frames


def _angles(pair: ModelPair, q: np.ndarray) -> np.ndarray:
    out = np.empty(pair.nv)
    for i, j in enumerate(pair.joints):
        if j.pin_nq == 2:
            out[i] = np.arctan2(q[j.pin_q + 1], q[j.pin_q])
        else:
            out[i] = q[j.pin_q]
    return out


def agreement_horizon(t: np.ndarray, error: np.ndarray, tol: float) -> float:
    """Time until ``error`` first exceeds ``tol`` (the full duration if it never does)."""
    over = np.nonzero(~(error <= tol))[0]  # NaN counts as over
    return float(t[over[0]] - (t[1] - t[0] if len(t) > 1 else t[0])) if over.size else float(t[-1])
