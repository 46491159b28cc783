"""Whether the dynamics of a chain can observe a static difference of one body.

A body's inertia enters the dynamics only through the directions its chain can move it in: the
product of inertia of a link that only rotates about one axis changes nothing that a joint
torque or acceleration shows, yet the file is wrong, and a later change of the chain would
expose it. The test is direct: give the URDF's body the MJCF's value of that one quantity and
compare mass matrix, gravity and inverse dynamics at random states.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ._pair import ModelPair
from ._static import body_joints
from .report import Finding

STATES = 24
"""Random states of the observability test."""
NOISE = 1e-10
"""Relative change below which a difference counts as unseen (float noise of the algorithms)."""


def _inertia(mass: float, com, six) -> pin.Inertia:
    xx, yy, zz, xy, xz, yz = six
    matrix = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)
    return pin.Inertia(float(mass), np.asarray(com, dtype=float), matrix)


def _dynamics(pair: ModelPair, pm: pin.Model, states: np.ndarray) -> np.ndarray:
    pd = pm.createData()
    out = []
    for q_angles, v, a in states:
        q = pair.to_pin_q(q_angles)
        vp, ap = pair.to_pin_v(v), pair.to_pin_v(a)
        out.append(np.concatenate([pin.crba(pm, pd, q).ravel(), pin.computeGeneralizedGravity(
            pm, pd, q), pin.rnea(pm, pd, q, vp, ap)]))  # fmt: skip
    return np.array(out)


def mark_observable(pair: ModelPair, findings: list[Finding], seed: int = 0) -> list[Finding]:
    """Fill ``observable`` of the failing findings (bodies: tested; joints: by quantity)."""
    from dataclasses import replace

    rng = np.random.default_rng(seed)
    lo, hi = pair.sampling_range()
    states = np.stack([np.stack([rng.uniform(lo, hi), rng.uniform(-1, 1, pair.nv),
                                 rng.uniform(-1, 1, pair.nv)]) for _ in range(STATES)])  # fmt: skip
    base = None
    values = {(f.quantity, f.item): f for f in findings}
    bodies = {name: joints for name, _, joints in body_joints(pair)}
    out = []
    for f in findings:
        if f.passed or f.observable is not None:
            out.append(f)
            continue
        if f.quantity.startswith("body") and f.item in bodies:
            if base is None:
                base = _dynamics(pair, pair.pin_model, states)
            mixed = {q: values[q, f.item].urdf_value for q in ("body mass", "body COM",
                                                              "body inertia")}  # fmt: skip
            mixed[f.quantity] = f.mjcf_value
            changed = _with_body(pair, bodies[f.item], _inertia(*mixed.values()))
            delta = np.abs(_dynamics(pair, changed, states) - base).max()
            seen = bool(delta > NOISE * max(1.0, float(np.abs(base).max())))
        elif f.quantity in ("position limits", "torque limit", "friction"):
            seen = None  # free dynamics never see limits; frictionloss is a constraint
        else:
            seen = True  # axes, anchors, damping and armature enter every dynamics term
        out.append(replace(f, observable=seen))
    return out


def _with_body(pair: ModelPair, joints: list, world: pin.Inertia) -> pin.Model:
    """A copy of the Pinocchio model whose bodies of ``joints`` add up to ``world`` (at q = 0)."""
    pm = pair.pin_model
    pd = pm.createData()
    pin.forwardKinematics(pm, pd, pair.to_pin_q(np.zeros(pair.nv)))
    last = joints[-1].pin_id
    others = pin.Inertia.Zero()
    for j in joints[:-1]:
        others += pd.oMi[j.pin_id].act(pm.inertias[j.pin_id])
    # Dynamic parameters are linear in the body: the last joint takes the remainder.
    target = (pd.oMi[last].actInv(world).toDynamicParameters()
              - pd.oMi[last].actInv(others).toDynamicParameters())  # fmt: skip
    model = pin.Model(pm)
    model.inertias[last] = pin.Inertia.FromDynamicParameters(target)
    return model
