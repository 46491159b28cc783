"""Static comparison: body mass properties and joint data, in a common (world) frame at q = 0."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair

Finding = tuple[str, str, float, float, str]
"""(quantity, item, error, scale, description) of one static comparison."""


def _fmt(x: np.ndarray | float) -> str:
    arr = np.atleast_1d(np.asarray(x, dtype=float)).ravel()
    text = " ".join(f"{v:.10g}" for v in arr)
    return text if arr.size == 1 else f"({text})"


def _mj_groups(pair: ModelPair) -> list[tuple[int, list[int]]]:
    """MuJoCo bodies that carry joints, with their welded (jointless) descendants."""
    mm = pair.mj_model
    owner = np.full(mm.nbody, -1)
    for b in range(1, mm.nbody):
        if mm.body_jntnum[b] > 0:
            owner[b] = b
        else:
            owner[b] = owner[mm.body_parentid[b]] if mm.body_parentid[b] > 0 else -1
    return [(b, [c for c in range(mm.nbody) if owner[c] == b])
            for b in range(1, mm.nbody) if mm.body_jntnum[b] > 0]  # fmt: skip


def _world_inertia_mj(mm: mujoco.MjModel, md: mujoco.MjData, bodies: list[int]) -> pin.Inertia:
    total = pin.Inertia.Zero()
    for b in bodies:
        rot = md.ximat[b].reshape(3, 3)
        inertia = rot @ np.diag(mm.body_inertia[b]) @ rot.T
        total += pin.Inertia(float(mm.body_mass[b]), md.xipos[b].copy(), inertia)
    return total


def compare_static(pair: ModelPair) -> list[Finding]:
    """Compare bodies and joints at the zero configuration.

    Bodies are compared per MuJoCo body that carries joints (with its welded children) against
    the sum of the Pinocchio joint bodies of those joints, all expressed in the world frame, so
    that differences in how the two files split links into frames do not matter.

    Returns:
        Findings in chain order: (quantity, item, absolute error, magnitude, description).
    """
    pm, mm = pair.pin_model, pair.mj_model
    pd, md = pm.createData(), mujoco.MjData(mm)
    angles = np.zeros(pair.nv)
    pin.forwardKinematics(pm, pd, pair.to_pin_q(angles))
    md.qpos[:] = pair.to_mj_q(angles)
    mujoco.mj_kinematics(mm, md)
    mujoco.mj_comPos(mm, md)
    by_mj_joint = {j.mj_id: j for j in pair.joints}
    findings: list[Finding] = []
    for body, group in _mj_groups(pair):
        joints = [by_mj_joint[mm.body_jntadr[body] + k] for k in range(mm.body_jntnum[body])]
        name = mm.body(body).name or f"body#{body}"
        pin_total = pin.Inertia.Zero()
        for j in joints:
            pin_total += pd.oMi[j.pin_id].act(pm.inertias[j.pin_id])
        mj_total = _world_inertia_mj(mm, md, group)
        # Joints first: a misplaced joint also moves its body, but the joint is the cause.
        for j in joints:
            findings += _compare_joint(pair, pd, md, j)
        for quantity, a, b, unit in (
            ("body mass", pin_total.mass, mj_total.mass, "kg"),
            ("body COM", pin_total.lever, mj_total.lever, "m"),
            ("body inertia", pin_total.inertia, mj_total.inertia, "kg m^2"),
        ):
            err = float(np.max(np.abs(np.asarray(a) - np.asarray(b))))
            scale = float(np.max(np.abs(b))) if np.size(b) else 0.0
            desc = f"body {name}: {quantity.split()[1]} {_fmt(a)} vs {_fmt(b)} {unit}"
            if quantity == "body inertia":
                desc = f"body {name}: inertia about the COM differs by {err:.3g} {unit}"
            findings.append((quantity, name, err, scale, desc))
    return findings


def _compare_joint(pair: ModelPair, pd: pin.Data, md: mujoco.MjData, j) -> list[Finding]:
    pm, mm = pair.pin_model, pair.mj_model
    out: list[Finding] = []
    # Axis and placement in the world frame: Pinocchio's joint frame vs MuJoCo's anchor/axis.
    s = np.asarray(pd.joints[j.pin_id].S).ravel()  # motion subspace, local frame
    local = s[3:] if j.kind == "revolute" else s[:3]
    pin_axis = pd.oMi[j.pin_id].rotation @ local
    mj_axis = md.xaxis[j.mj_id]
    err = float(np.max(np.abs(pin_axis - mj_axis)))
    out.append(
        (
            "joint axis",
            j.name,
            err,
            1.0,
            f"joint {j.name}: axis {_fmt(pin_axis)} vs {_fmt(mj_axis)} (world frame)",
        )
    )
    # A revolute joint's anchor is defined up to a shift along its axis: compare distances
    # of each anchor from the other's axis line.
    pa, ma = pd.oMi[j.pin_id].translation, md.xanchor[j.mj_id]
    delta = pa - ma
    if j.kind == "revolute":
        delta = delta - np.dot(delta, mj_axis) * mj_axis
    err = float(np.linalg.norm(delta))
    out.append(
        (
            "joint placement",
            j.name,
            err,
            float(np.max(np.abs(ma))) if ma.size else 0.0,
            f"joint {j.name}: anchor {_fmt(pa)} vs {_fmt(ma)} m (world frame)",
        )
    )
    if mm.jnt_limited[j.mj_id] and j.pin_nq == 1:
        lo, hi = pm.lowerPositionLimit[j.pin_q], pm.upperPositionLimit[j.pin_q]
        mlo, mhi = mm.jnt_range[j.mj_id]
        err = float(max(abs(lo - mlo), abs(hi - mhi)))
        out.append(
            (
                "position limits",
                j.name,
                err,
                float(max(abs(mlo), abs(mhi))),
                f"joint {j.name}: limits [{lo:.6g}, {hi:.6g}] vs [{mlo:.6g}, {mhi:.6g}]",
            )
        )
    tau_mj = _mj_torque_limit(mm, j.mj_id)
    tau_pin = float(pm.effortLimit[j.pin_v])
    err = abs(tau_pin - tau_mj) if np.isfinite(tau_mj) else np.inf
    out.append(
        (
            "torque limit",
            j.name,
            float(err),
            tau_pin,
            f"joint {j.name}: torque limit {tau_pin:.6g} vs {tau_mj:.6g} N m",
        )
    )
    for quantity, a, b, unit in (
        ("damping", pm.damping[j.pin_v], mm.dof_damping[j.mj_v], "N m s/rad"),
        ("friction", pm.friction[j.pin_v], mm.dof_frictionloss[j.mj_v], "N m"),
        ("armature", pm.armature[j.pin_v], mm.dof_armature[j.mj_v], "kg m^2"),
    ):
        out.append(
            (
                quantity,
                j.name,
                float(abs(a - b)),
                float(max(abs(a), abs(b))),
                f"joint {j.name}: {quantity} {a:.6g} vs {b:.6g} {unit}",
            )
        )
    return out  # fmt: skip


def _mj_torque_limit(mm: mujoco.MjModel, jnt: int) -> float:
    """Largest torque the MJCF lets actuators apply at a joint (0 without actuator)."""
    limit = 0.0
    for a in range(mm.nu):
        if mm.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT or mm.actuator_trnid[a, 0] != jnt:
            continue
        if not mm.actuator_ctrllimited[a] and not mm.actuator_forcelimited[a]:
            return np.inf
        gain = abs(mm.actuator_gear[a, 0] * mm.actuator_gainprm[a, 0])
        bound = np.inf
        if mm.actuator_ctrllimited[a]:
            bound = gain * float(np.max(np.abs(mm.actuator_ctrlrange[a])))
        if mm.actuator_forcelimited[a]:
            bound = min(bound, abs(mm.actuator_gear[a, 0])
                        * float(np.max(np.abs(mm.actuator_forcerange[a]))))  # fmt: skip
        limit += bound
    if mm.jnt_actfrclimited[jnt]:
        frc = float(np.max(np.abs(mm.jnt_actfrcrange[jnt])))
        limit = frc if limit == 0.0 else min(limit, frc)
    return limit
