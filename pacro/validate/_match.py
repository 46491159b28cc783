"""Matching joints and frames of two files whose names differ.

Three steps, each only for what the previous left unmatched: the same name (or the user's map);
the same name after normalisation (case, separators, camelCase, tokens every name of a file
shares at its start or end such as a robot prefix or a ``_joint`` suffix, and the words joint /
jnt / link); the same place in the kinematic tree (the parent already matched, same joint type,
same world axis at the zero configuration up to sign). A joint with several candidates at a
step is ambiguous and refused, naming the candidates.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ..exceptions import JointMatchError

_STOP = {"joint", "jnt", "link"}
_CAMEL = re.compile(r"(?<=[a-z0-9])(?=[A-Z])")


def _tokens(name: str) -> list[str]:
    return [t for t in re.split(r"[\W_]+", _CAMEL.sub("_", name).lower()) if t]


def normalized(names: list[str]) -> dict[str, str]:
    """Each name -> its normalised key (within one file)."""
    tokens = {n: _tokens(n) for n in names}
    if len(names) > 1:
        # tokens that most names of the file carry at their start or end: prefix/suffix
        ends = Counter(t for toks in tokens.values() if toks for t in {toks[0], toks[-1]})
        common = {t for t, c in ends.items() if c > len(names) / 2}
    else:
        common = set()
    out = {}
    for n, toks in tokens.items():
        kept = list(toks)
        while len(kept) > 1 and (kept[0] in common or kept[0] in _STOP):
            kept.pop(0)
        while len(kept) > 1 and (kept[-1] in common or kept[-1] in _STOP):
            kept.pop()
        out[n] = "".join(kept)
    return out


@dataclass(frozen=True)
class _Joint:
    name: str
    index: int  # Pinocchio joint id or MuJoCo joint id
    kind: str
    parent: int  # index of the parent joint (-1: none)
    axis: np.ndarray


def pin_joints(pm: pin.Model, kind_of) -> list[_Joint]:
    """Pinocchio's 1-DOF joints with parent and world axis at the neutral configuration."""
    pd = pm.createData()
    pin.forwardKinematics(pm, pd, pin.neutral(pm))
    out = []
    for jid in range(1, pm.njoints):
        s = np.asarray(pd.joints[jid].S).ravel()
        kind = kind_of(pm, jid)
        local = s[3:] if kind == "revolute" else s[:3]
        parent = int(pm.parents[jid])
        out.append(_Joint(pm.names[jid], jid, kind, parent if parent > 0 else -1,
                          pd.oMi[jid].rotation @ local))  # fmt: skip
    return out


def mj_joints(mm: mujoco.MjModel, kinds: dict[int, str]) -> list[_Joint]:
    """MuJoCo's joints with parent joint (earlier joint of the body, else nearest ancestor's)."""
    md = mujoco.MjData(mm)
    mujoco.mj_kinematics(mm, md)
    out = []
    for j in range(mm.njnt):
        body = int(mm.jnt_bodyid[j])
        if j > mm.body_jntadr[body]:
            parent = j - 1
        else:
            parent, b = -1, int(mm.body_parentid[body])
            while b > 0 and parent < 0:
                if mm.body_jntnum[b]:
                    parent = int(mm.body_jntadr[b] + mm.body_jntnum[b] - 1)
                b = int(mm.body_parentid[b])
        out.append(_Joint(mm.joint(j).name or f"joint#{j}", j, kinds.get(int(mm.jnt_type[j]),
                                                                           "other"),
                          parent, md.xaxis[j].copy()))  # fmt: skip
    return out


def match_joints(pj: list[_Joint], mj: list[_Joint], joint_map: dict[str, str]
                 ) -> tuple[dict[int, int], list[str]]:  # fmt: skip
    """Pinocchio joint id -> MuJoCo joint id, and one note per matching step used.

    Raises:
        JointMatchError: Joints left over on either side, or ambiguous candidates.
    """
    by_name = {j.name: j for j in mj}
    match: dict[int, int] = {}
    how: dict[str, list[str]] = {"by name": [], "by normalised name": [], "by tree position": []}
    for j in pj:
        target = joint_map.get(j.name, j.name)
        if target in by_name:
            match[j.index] = by_name[target].index
            how["by name"].append(j.name)
    used = set(match.values())
    left_p = [j for j in pj if j.index not in match]
    left_m = [j for j in mj if j.index not in used]
    if left_p and left_m:
        kp = normalized([j.name for j in pj])
        km = normalized([j.name for j in mj])
        groups: dict[str, list[_Joint]] = {}
        for j in left_m:
            groups.setdefault(km[j.name], []).append(j)
        for j in left_p:
            cands = groups.get(kp[j.name], [])
            if len(cands) == 1 and cands[0].index not in match.values():
                match[j.index] = cands[0].index
                how["by normalised name"].append(f"{j.name}={cands[0].name}")
    ambiguous = []
    progress = True
    while progress:  # the tree, top-down: a joint's parent must be matched first
        progress = False
        used = set(match.values())
        for j in pj:
            if j.index in match or (j.parent >= 0 and j.parent not in match):
                continue
            parent_mj = match.get(j.parent, -1)
            cands = [m for m in mj if m.index not in used and m.parent == parent_mj
                     and m.kind == j.kind and abs(abs(float(np.dot(m.axis, j.axis))) - 1) < 1e-6]
            if len(cands) == 1:
                match[j.index] = cands[0].index
                how["by tree position"].append(f"{j.name}={cands[0].name}")
                used.add(cands[0].index)
                progress = True
            elif len(cands) > 1:
                text = f"{j.name} -> {' or '.join(c.name for c in cands)}"
                if text not in ambiguous:
                    ambiguous.append(text)
    only_p = [j.name for j in pj if j.index not in match]
    only_m = [m.name for m in mj if m.index not in set(match.values())]
    if only_p or only_m or ambiguous:
        raise JointMatchError(only_p, only_m, ambiguous=ambiguous if only_p else ())
    notes = []
    for step, names in how.items():
        if names and step == "by name":
            notes.append(f"joints {step}: {len(names)} of {len(pj)}")
        elif names:
            notes.append(f"joints {step}: {', '.join(names)}")
    return match, notes


def match_frames(pm: pin.Model, mm: mujoco.MjModel) -> tuple[list[tuple[str, str]], list[str]]:
    """Frames to compare when none are given.

    MJCF sites (else leaf bodies) paired with the URDF frame of the same (normalised) name.
    """
    sites = [mm.site(i).name for i in range(mm.nsite) if mm.site(i).name]
    children = Counter(int(mm.body_parentid[b]) for b in range(1, mm.nbody))
    leaves = [mm.body(b).name for b in range(1, mm.nbody) if not children[b] and mm.body(b).name]
    candidates = sites or leaves
    urdf = [f.name for f in pm.frames if f.type in (pin.FrameType.BODY, pin.FrameType.OP_FRAME)]
    ku, km = normalized(urdf), normalized(candidates)
    pairs, notes = [], []
    for c in candidates:
        same = [u for u in urdf if u == c] or [u for u in urdf if ku[u] == km[c]]
        if len(same) == 1:
            pairs.append((same[0], c))
    kind = "site" if sites else "leaf body"
    if pairs:
        notes.append("frames by name: " + ", ".join(
            f"{u}={c} ({kind})" if u != c else f"{u} ({kind})" for u, c in pairs))  # fmt: skip
    return pairs, notes
