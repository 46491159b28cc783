"""Open-loop rollout: the same torques in MuJoCo and in a Pinocchio replica of its integrator."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair, unconstrained_copy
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
    """

    t: np.ndarray
    joint_error: np.ndarray
    frame_error: np.ndarray
    integrator: str


def _integrator_name(mm: mujoco.MjModel) -> str:
    return {
        int(mujoco.mjtIntegrator.mjINT_EULER): "Euler",
        int(mujoco.mjtIntegrator.mjINT_RK4): "RK4",
        int(mujoco.mjtIntegrator.mjINT_IMPLICIT): "implicit",
        int(mujoco.mjtIntegrator.mjINT_IMPLICITFAST): "implicitfast",
    }.get(int(mm.opt.integrator), str(mm.opt.integrator))


def rollout(pair: ModelPair, settings: ValidationSettings) -> RolloutErrors | None:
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

    pd = pm.createData()
    damping = pm.damping.copy()
    q, v = pair.to_pin_q(angles0), np.zeros(pm.nv)
    joint_err = np.zeros((steps, pair.nv))
    frame_err = np.zeros((steps, len(pair.frames)))
    mj_q_index = [j.mj_q for j in pair.joints]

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
        md.qfrc_applied[:] = pair.to_mj_v(taus[k])
        mujoco.mj_step(mm_local, md)
        mujoco.mj_kinematics(mm_local, md)  # mj_step leaves positions of the pre-step state
        pin_angles = _angles(pair, q)
        joint_err[k] = np.abs(pin_angles - md.qpos[mj_q_index])
        if not (np.all(np.isfinite(joint_err[k])) and np.all(np.isfinite(v))):
            joint_err[k:], frame_err[k:] = np.inf, np.inf
            break
        pin.framesForwardKinematics(pm, pd, q)
        for i, f in enumerate(pair.frames):
            mpos = md.site_xpos[f.mj_id] if f.mj_type == "site" else md.xpos[f.mj_id]
            frame_err[k, i] = np.linalg.norm(pd.oMf[f.pin_frame].translation - mpos)
    return RolloutErrors((np.arange(steps) + 1) * h, joint_err, frame_err, name)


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
