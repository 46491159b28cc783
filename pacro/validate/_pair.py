"""A URDF (Pinocchio) and an MJCF (MuJoCo) model with their joints and frames matched by name."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from ..exceptions import JointMatchError, ModelFileError, ParameterError
from ..models import load_mujoco_xml, load_pinocchio_urdf
from ._match import match_frames, match_joints, mj_joints, pin_joints
from ._precision import FULL_PRECISION, printed_digits


def _pin_kind(model: pin.Model, jid: int) -> str:
    short = model.joints[jid].shortname()
    if "Revolute" in short or short.startswith("JointModelR"):
        return "revolute"
    if "Prismatic" in short or short.startswith("JointModelP"):
        return "prismatic"
    return short


def unconstrained_copy(mm: mujoco.MjModel, *extra: mujoco.mjtDisableBit) -> mujoco.MjModel:
    """A copy of ``mm`` without the MuJoCo constraints that Pinocchio has no counterpart for.

    Friction loss (a soft constraint) and equality constraints (e.g. from URDF ``<mimic>``) are
    always switched off; ``extra`` flags (contacts, joint limits) as the comparison needs.
    """
    local = mm.__copy__()
    for flag in (mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS, mujoco.mjtDisableBit.mjDSBL_EQUALITY,
                 *extra):  # fmt: skip
        local.opt.disableflags |= int(flag)
    return local


_MJ_KIND = {
    int(mujoco.mjtJoint.mjJNT_HINGE): "revolute",
    int(mujoco.mjtJoint.mjJNT_SLIDE): "prismatic",
}


@dataclass(frozen=True)
class FramePair:
    """A frame in both models.

    Attributes:
        name: Display name (the URDF frame name).
        pin_frame: Pinocchio frame id.
        mj_type: ``"site"`` or ``"body"``.
        mj_id: MuJoCo site or body id.
    """

    name: str
    pin_frame: int
    mj_type: str
    mj_id: int


@dataclass(frozen=True)
class MatchedJoint:
    """One 1-DOF joint in both models.

    Attributes:
        name: URDF joint name.
        mj_name: MJCF joint name.
        kind: ``"revolute"`` or ``"prismatic"``.
        pin_id: Pinocchio joint id.
        pin_q: Index of its first coordinate in Pinocchio's q.
        pin_nq: 1, or 2 for a continuous (cos, sin) joint.
        pin_v: Index in Pinocchio's v.
        mj_id: MuJoCo joint id.
        mj_q: Index in MuJoCo's qpos.
        mj_v: Index in MuJoCo's qvel.
    """

    name: str
    mj_name: str
    kind: str
    pin_id: int
    pin_q: int
    pin_nq: int
    pin_v: int
    mj_id: int
    mj_q: int
    mj_v: int


class ModelPair:
    """Both models, their joints matched by name and the frames to compare.

    Build with :meth:`load` (files or text). The order of :attr:`joints` is Pinocchio's, i.e. the
    URDF's depth-first chain order; :meth:`to_pin_q` and friends convert between the two
    coordinate vectors.
    """

    def __init__(
        self,
        pin_model: pin.Model,
        mj_model: mujoco.MjModel,
        joint_map: Mapping[str, str] | None = None,
        frames: Sequence[tuple[str, str]] = (),
        urdf_source: str = "<urdf>",
        mjcf_source: str = "<mjcf>",
        urdf_digits: int = FULL_PRECISION,
        mjcf_digits: int = FULL_PRECISION,
        auto_frames: bool = True,
    ) -> None:
        self.pin_model = pin_model
        self.mj_model = mj_model
        self.urdf_source = urdf_source
        self.mjcf_source = mjcf_source
        self.urdf_digits = urdf_digits
        self.mjcf_digits = mjcf_digits
        self.matching: list[str] = []
        self._auto_frames = auto_frames
        self.joints = self._match_joints(dict(joint_map or {}))
        self.frames, self.missing_frames = self._match_frames(frames)
        self.pin_v_index = np.array([j.pin_v for j in self.joints], dtype=int)
        self.mj_v_index = np.array([j.mj_v for j in self.joints], dtype=int)

    @classmethod
    def load(
        cls,
        urdf: str | os.PathLike,
        mjcf: str | os.PathLike,
        *,
        is_text: bool = False,
        mjcf_assets: Mapping[str, bytes] | None = None,
        joint_map: Mapping[str, str] | None = None,
        frames: Sequence[tuple[str, str]] = (),
    ) -> ModelPair:
        """Load a URDF into Pinocchio and an MJCF into MuJoCo and match them.

        Args:
            urdf: URDF path (or text with ``is_text``).
            mjcf: MJCF path (or text with ``is_text``).
            is_text: Whether ``urdf`` and ``mjcf`` are documents rather than paths.
            mjcf_assets: Files the MJCF text includes, by name.
            joint_map: URDF joint name -> MJCF joint name, where the names differ.
            frames: (URDF frame, MJCF site or body) pairs to compare.

        Raises:
            ModelFileError: A file is missing, malformed or rejected.
            JointMatchError: The joint sets cannot be matched.
        """
        pin_model = load_pinocchio_urdf(urdf, is_text=is_text)
        mj_model = load_mujoco_xml(mjcf, is_text=is_text, assets=mjcf_assets)
        urdf_text = str(urdf) if is_text else Path(urdf).read_text(errors="replace")
        mjcf_text = str(mjcf) if is_text else Path(mjcf).read_text(errors="replace")
        return cls(
            pin_model,
            mj_model,
            joint_map,
            frames,
            "<urdf text>" if is_text else str(urdf),
            "<mjcf text>" if is_text else str(mjcf),
            printed_digits(urdf_text),
            printed_digits(mjcf_text),
        )

    # -- matching ---------------------------------------------------------------------------
    def _match_joints(self, joint_map: dict[str, str]) -> tuple[MatchedJoint, ...]:
        pm, mm = self.pin_model, self.mj_model
        unsupported = [
            mm.joint(i).name or f"#{i}"
            for i in range(mm.njnt)
            if int(mm.jnt_type[i]) not in _MJ_KIND
        ]
        if unsupported:
            raise ModelFileError(
                self.mjcf_source,
                f"only hinge and slide joints are supported (fixed base); found {unsupported}",
            )
        unknown_map = [k for k in joint_map if not pm.existJointName(k)]
        if unknown_map:
            raise ParameterError("joint_map", unknown_map, "URDF joint names")
        pj, mjs = pin_joints(pm, _pin_kind), mj_joints(mm, _MJ_KIND)
        match, notes = match_joints(pj, mjs, joint_map)
        self.matching += notes
        matched, mismatch = [], []
        for jid in range(1, pm.njoints):
            name, mid = pm.names[jid], match[jid]
            kind, mj_kind = _pin_kind(pm, jid), _MJ_KIND[int(mm.jnt_type[mid])]
            if kind != mj_kind or pm.nvs[jid] != 1:
                mismatch.append(f"{name} ({kind} vs {mj_kind})")
                continue
            matched.append(
                MatchedJoint(
                    name, mm.joint(mid).name, kind, jid, pm.idx_qs[jid], pm.nqs[jid],
                    pm.idx_vs[jid], mid, int(mm.jnt_qposadr[mid]), int(mm.jnt_dofadr[mid]),
                )
            )  # fmt: skip
        if mismatch:
            raise JointMatchError((), (), mismatch)
        return tuple(matched)

    def _match_frames(
        self, frames: Sequence[tuple[str, str]]
    ) -> tuple[tuple[FramePair, ...], tuple[str, ...]]:
        pm, mm = self.pin_model, self.mj_model
        pairs, missing = [], []
        if not frames and self._auto_frames:
            frames, notes = match_frames(pm, mm)
            self.matching += notes
        for urdf_name, mj_name in frames:
            problems = []
            if not pm.existFrame(urdf_name):
                problems.append(f"{urdf_name!r} not in URDF")
            sid = mujoco.mj_name2id(mm, mujoco.mjtObj.mjOBJ_SITE, mj_name)
            bid = mujoco.mj_name2id(mm, mujoco.mjtObj.mjOBJ_BODY, mj_name)
            if sid < 0 and bid < 0:
                problems.append(f"{mj_name!r} is no site or body of the MJCF")
            if problems:
                missing.append(f"frame {urdf_name}: " + "; ".join(problems))
                continue
            mj_type, mj_id = ("site", sid) if sid >= 0 else ("body", bid)
            pairs.append(FramePair(urdf_name, pm.getFrameId(urdf_name), mj_type, mj_id))
        return tuple(pairs), tuple(missing)

    # -- coordinates ------------------------------------------------------------------------
    @property
    def nv(self) -> int:
        """Number of matched degrees of freedom."""
        return len(self.joints)

    def to_pin_q(self, angles: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of joint positions given in :attr:`joints` order."""
        q = pin.neutral(self.pin_model)
        for j, a in zip(self.joints, angles, strict=True):
            if j.pin_nq == 2:  # continuous joint: (cos, sin)
                q[j.pin_q : j.pin_q + 2] = (np.cos(a), np.sin(a))
            else:
                q[j.pin_q] = a
        return q

    def to_mj_q(self, angles: np.ndarray) -> np.ndarray:
        """MuJoCo qpos of joint positions given in :attr:`joints` order."""
        q = self.mj_model.qpos0.copy()
        q[[j.mj_q for j in self.joints]] = angles
        return q

    def to_pin_v(self, v: np.ndarray) -> np.ndarray:
        """Pinocchio velocity-space vector of values in :attr:`joints` order."""
        out = np.zeros(self.pin_model.nv)
        out[self.pin_v_index] = v
        return out

    def to_mj_v(self, v: np.ndarray) -> np.ndarray:
        """MuJoCo dof-space vector of values in :attr:`joints` order."""
        out = np.zeros(self.mj_model.nv)
        out[self.mj_v_index] = v
        return out

    def sampling_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper sampling bounds per joint: the limits, or +-pi where unlimited."""
        lo, hi = np.empty(self.nv), np.empty(self.nv)
        for i, j in enumerate(self.joints):
            mm = self.mj_model
            if mm.jnt_limited[j.mj_id]:
                lo[i], hi[i] = mm.jnt_range[j.mj_id]
            elif j.pin_nq == 1 and np.isfinite(self.pin_model.lowerPositionLimit[j.pin_q]):
                lo[i] = max(self.pin_model.lowerPositionLimit[j.pin_q], -np.pi)
                hi[i] = min(self.pin_model.upperPositionLimit[j.pin_q], np.pi)
            else:
                lo[i], hi[i] = -np.pi, np.pi
            if hi[i] <= lo[i]:
                lo[i], hi[i] = -np.pi, np.pi
        return lo, hi
