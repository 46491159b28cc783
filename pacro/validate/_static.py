"""Static comparison: body mass properties and joint data, in a common (world) frame at q = 0."""

from __future__ import annotations

from collections.abc import Iterator

import mujoco
import numpy as np
import pinocchio as pin

from ._pair import ModelPair
from .report import Finding

Value = float | tuple[float, ...] | None
Key = tuple[str, str]  # (quantity, item)

UNITS = {
    "body mass": "kg", "body COM": "m", "body inertia": "kg m^2", "joint axis": "-",
    "joint placement": "m", "position limits": "rad", "torque limit": "N m",
    "damping": "N m s/rad", "friction": "N m", "armature": "kg m^2",
}  # fmt: skip
STATIC_QUANTITIES = tuple(UNITS)


def fmt_pair(a: Value, b: Value) -> tuple[str, str]:
    """Both values with as many significant digits as it takes to show that they differ."""
    if a is None or b is None:
        return ("none" if a is None else _fmt(a, 10)), ("none" if b is None else _fmt(b, 10))
    for digits in range(6, 18):
        ta, tb = _fmt(a, digits), _fmt(b, digits)
        if ta != tb:
            return ta, tb
    return ta, tb


def _fmt(x: Value, digits: int) -> str:
    arr = np.atleast_1d(np.asarray(x, dtype=float)).ravel()
    text = " ".join(f"{v:.{digits}g}" for v in arr)
    return text if arr.size == 1 else f"({text})"


def _mj_groups(mm: mujoco.MjModel) -> list[tuple[int, list[int]]]:
    """MuJoCo bodies that carry joints, with their welded (jointless) descendants."""
    owner = np.full(mm.nbody, -1)
    for b in range(1, mm.nbody):
        if mm.body_jntnum[b] > 0:
            owner[b] = b
        else:
            owner[b] = owner[mm.body_parentid[b]] if mm.body_parentid[b] > 0 else -1
    return [(b, [c for c in range(mm.nbody) if owner[c] == b])
            for b in range(1, mm.nbody) if mm.body_jntnum[b] > 0]  # fmt: skip


def _inertia_values(inertia: pin.Inertia) -> tuple[float, tuple, tuple]:
    i = np.asarray(inertia.inertia)
    return (float(inertia.mass), tuple(np.asarray(inertia.lever, dtype=float)),
            (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]))  # fmt: skip


def body_joints(pair: ModelPair) -> Iterator[tuple[str, int, list]]:
    """(MuJoCo body name, body id, matched joints) per MuJoCo body carrying joints, in order."""
    mm = pair.mj_model
    by_mj_joint = {j.mj_id: j for j in pair.joints}
    for body, _ in _mj_groups(mm):
        joints = [by_mj_joint[mm.body_jntadr[body] + k] for k in range(mm.body_jntnum[body])]
        yield mm.body(body).name or f"body#{body}", body, joints


def pin_values(pair: ModelPair, pm: pin.Model | None = None) -> dict[Key, Value]:
    """The URDF side (Pinocchio) of every static quantity, in chain order.

    Args:
        pair: The matched pair.
        pm: A variant of the pair's Pinocchio model (e.g. one perturbed within its printed
            precision); default the pair's own.
    """
    pm = pm or pair.pin_model
    pd = pm.createData()
    pin.forwardKinematics(pm, pd, pair.to_pin_q(np.zeros(pair.nv)))
    out: dict[Key, Value] = {}
    for name, _, joints in body_joints(pair):
        for j in joints:
            s = np.asarray(pd.joints[j.pin_id].S).ravel()  # motion subspace, local frame
            local = s[3:] if j.kind == "revolute" else s[:3]
            out["joint axis", j.name] = tuple(pd.oMi[j.pin_id].rotation @ local)
            out["joint placement", j.name] = tuple(pd.oMi[j.pin_id].translation)
            if j.pin_nq == 1 and pair.mj_model.jnt_limited[j.mj_id]:
                out["position limits", j.name] = (float(pm.lowerPositionLimit[j.pin_q]),
                                                  float(pm.upperPositionLimit[j.pin_q]))
            out["torque limit", j.name] = float(pm.effortLimit[j.pin_v])
            out["damping", j.name] = float(pm.damping[j.pin_v])
            out["friction", j.name] = float(pm.friction[j.pin_v])
            out["armature", j.name] = float(pm.armature[j.pin_v])
        total = pin.Inertia.Zero()
        for j in joints:
            total += pd.oMi[j.pin_id].act(pm.inertias[j.pin_id])
        m, c, inertia = _inertia_values(total)
        out["body mass", name], out["body COM", name], out["body inertia", name] = m, c, inertia
    return out


def mj_values(pair: ModelPair) -> dict[Key, Value]:
    """The MJCF side (MuJoCo) of every static quantity, keyed like :func:`pin_values`."""
    mm = pair.mj_model
    md = mujoco.MjData(mm)
    md.qpos[:] = pair.to_mj_q(np.zeros(pair.nv))
    mujoco.mj_kinematics(mm, md)
    mujoco.mj_comPos(mm, md)
    groups = dict(_mj_groups(mm))
    out: dict[Key, Value] = {}
    for name, body, joints in body_joints(pair):
        for j in joints:
            out["joint axis", j.name] = tuple(md.xaxis[j.mj_id])
            out["joint placement", j.name] = tuple(md.xanchor[j.mj_id])
            if j.pin_nq == 1 and mm.jnt_limited[j.mj_id]:
                out["position limits", j.name] = tuple(float(v) for v in mm.jnt_range[j.mj_id])
            limit = mj_torque_limit(mm, j.mj_id)
            out["torque limit", j.name] = None if np.isinf(limit) else limit
            out["damping", j.name] = float(mm.dof_damping[j.mj_v])
            out["friction", j.name] = float(mm.dof_frictionloss[j.mj_v])
            out["armature", j.name] = float(mm.dof_armature[j.mj_v])
        total = pin.Inertia.Zero()
        for b in groups[body]:
            rot = md.ximat[b].reshape(3, 3)
            total += pin.Inertia(float(mm.body_mass[b]), md.xipos[b].copy(),
                                 rot @ np.diag(mm.body_inertia[b]) @ rot.T)  # fmt: skip
        m, c, inertia = _inertia_values(total)
        out["body mass", name], out["body COM", name], out["body inertia", name] = m, c, inertia
    return out


def difference(quantity: str, a: Value, b: Value, axis: Value = None) -> tuple[float, float]:
    """(absolute error, scale) of one quantity; a missing value on one side is an infinite error.

    A revolute joint's anchor is defined up to a shift along its axis: its error is the distance
    of one anchor from the other's axis line.
    """
    if a is None and b is None:
        return 0.0, 0.0
    if a is None or b is None:
        return float("inf"), float(np.max(np.abs(a if b is None else b)))
    va, vb = np.atleast_1d(np.asarray(a, dtype=float)), np.atleast_1d(np.asarray(b, dtype=float))
    scale = float(np.max(np.abs(vb))) if vb.size else 0.0
    if quantity == "joint axis":
        scale = 1.0
    if quantity == "joint placement" and axis is not None:
        delta = va - vb
        ax = np.asarray(axis, dtype=float)
        return float(np.linalg.norm(delta - np.dot(delta, ax) * ax)), scale
    return float(np.max(np.abs(va - vb))), scale


def _describe(quantity: str, item: str, a: Value, b: Value, unit: str, error: float) -> str:
    kind = "body" if quantity.startswith("body") else "joint"
    ta, tb = fmt_pair(a, b)
    label = {"body mass": "mass", "body COM": "COM", "joint axis": "axis",
             "joint placement": "anchor", "position limits": "limits",
             "torque limit": "torque limit"}.get(quantity, quantity)  # fmt: skip
    if quantity == "body inertia":
        return (f"body {item}: inertia about the COM (xx yy zz xy xz yz) {ta} vs {tb} {unit} "
                f"(differs by {error:.3g})")  # fmt: skip
    frame = " (world frame)" if quantity in ("joint axis", "joint placement") else ""
    if a is None or b is None:  # "limit 1500 N m vs none"
        ta, tb = (ta if a is None else f"{ta} {unit}"), (tb if b is None else f"{tb} {unit}")
        return f"{kind} {item}: {label} {ta} vs {tb}{frame}"
    return f"{kind} {item}: {label} {ta} vs {tb} {unit}{frame}"


def compare_static(pair: ModelPair) -> list[Finding]:
    """Compare bodies and joints at the zero configuration, in chain order.

    Bodies are compared per MuJoCo body that carries joints (with its welded children) against
    the sum of the Pinocchio joint bodies of those joints, all in the world frame, so that how
    the two files split links into frames does not matter. The findings are not yet judged
    (``tolerance`` 0); see :func:`judge`.
    """
    pv, mv = pin_values(pair), mj_values(pair)
    findings = []
    for key, a in pv.items():
        quantity, item = key
        if key not in mv:
            continue
        b = mv[key]
        axis = mv.get(("joint axis", item)) if quantity == "joint placement" else None
        kind = next((j.kind for j in pair.joints if j.name == item), None)
        err, scale = difference(quantity, a, b, axis if kind == "revolute" else None)
        findings.append(Finding(quantity, item, a, b, UNITS[quantity], err, scale,
                                description=_describe(quantity, item, a, b, UNITS[quantity],
                                                      err)))  # fmt: skip
    return findings


def mj_torque_limit(mm: mujoco.MjModel, jnt: int) -> float:
    """Largest torque the MJCF lets actuators apply at a joint (0: no actuator; inf: unlimited)."""
    limit = 0.0
    for a in range(mm.nu):
        if mm.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT or mm.actuator_trnid[a, 0] != jnt:
            continue
        if not mm.actuator_ctrllimited[a] and not mm.actuator_forcelimited[a]:
            limit = np.inf
            continue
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
        limit = frc if limit in (0.0, np.inf) else min(limit, frc)
    return limit
