"""The plant as best known: identified values within their intervals, stated ranges for the rest.

The real arm is not the planner's model, and not one other model either: it is any arm within
what was measured of it. :class:`PlantUncertainty` says what that is, and
:meth:`PlantUncertainty.sample` draws one such arm per seed (:class:`PlantSample`), which the
plant then is (:meth:`pacro.rig.PlantSettings.apply` and :func:`perturb_plant`); the
controller's model and the estimator never see it.

``lab`` (:func:`lab_uncertainty`): the real WAM's damping, Coulomb friction, armature and
torque offset, each uniform in its 95 % interval from ``pacro identify`` on the lab's
tracking log (``pacro/models/lab_wam_joints.json``, made by ``pacro identify example:eight
--test example:hold``, also the named parameters ``lab-wam`` of ``--friction``); for what
was never identified a stated range (each field's comment says why): the pendulum's mass and
centre of mass, the printed hinges' friction, where the markers sit on the pole, and
a tilt of the base. The markers' noise is a sensing setting (``--marker-noise``), varied by the
sweeps that need it, not drawn here.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from .._numbers import is_finite
from ..exceptions import ModelFileError, ParameterError, UnknownNameError
from ..models.joint_params import JointParams, is_params_file, read_joint_params
from ..models.options import LAB_JOINTS_FILE

JOINT_FIELDS: tuple[str, ...] = ("damping", "coulomb", "armature", "offset")
"""The identified per-joint parameters a sample draws (as :class:`JointParams` names them)."""

NO_UNCERTAINTY = "none"
_STREAM = 0x504C4E54  # the plant's own random stream, apart from the sensors' ("PLNT")

Interval = tuple[float, float]


def check_interval(name: str, interval: Interval, low: float | None = None) -> None:
    """Check ``(lo, hi)``: finite, ``lo <= hi``, both ``>= low`` when given.

    Raises:
        ParameterError: Not two finite numbers, inverted, or below ``low``.
    """
    ok = (len(interval) == 2 and all(is_finite(v) for v in interval)
          and interval[0] <= interval[1] and (low is None or interval[0] >= low))  # fmt: skip
    if not ok:
        bound = "" if low is None else f", both >= {low}"
        raise ParameterError(name, interval, f"an interval (low, high) with low <= high{bound}")


@dataclass(frozen=True)
class JointIntervals:
    """Per-joint intervals of the identified parameters (each a ``(lo, hi)`` per joint).

    Attributes:
        damping: Viscous friction [N m s/rad].
        coulomb: Coulomb friction [N m].
        armature: Rotor inertia [kg m^2].
        offset: Constant torque the commands carry beyond the model [N m].
        source: Where they come from (a file name).
    """

    damping: tuple[Interval, ...]
    coulomb: tuple[Interval, ...]
    armature: tuple[Interval, ...]
    offset: tuple[Interval, ...]
    source: str = ""

    def __post_init__(self) -> None:
        for name in JOINT_FIELDS:
            values = getattr(self, name)
            if len(values) != 4:
                raise ParameterError(name, values, "four intervals, one per arm joint")
            for j, iv in enumerate(values):
                check_interval(f"{name}[J{j + 1}]", tuple(iv), None if name == "offset" else 0.0)


def read_joint_intervals(path: str | Path) -> JointIntervals:
    """The 95 % intervals of a ``pacro identify`` file (its ``ci95``).

    Raises:
        ModelFileError: Missing, malformed, without intervals, a value negative or NaN, or
            an interval inverted.
    """
    read_joint_params(path)  # the values themselves: format, shape, finite, >= 0
    data = json.loads(Path(path).read_text())
    ci = data.get("ci95")
    if not isinstance(ci, dict) or any(k not in ci for k in JOINT_FIELDS):
        raise ModelFileError(str(path), "no 95 % intervals (ci95) for "
                             f"{', '.join(JOINT_FIELDS)}: pacro identify writes them")  # fmt: skip
    try:
        values = {k: tuple((float(lo), float(hi)) for lo, hi in ci[k]) for k in JOINT_FIELDS}
        return JointIntervals(**values, source=Path(path).name)
    except (TypeError, ValueError) as e:  # ParameterError included: name the file
        raise ModelFileError(str(path), f"bad ci95 field ({e})") from e


@dataclass(frozen=True)
class PlantSample:
    """One arm drawn from a :class:`PlantUncertainty`: what the plant is, resolved.

    Attributes:
        damping: J1..J4 viscous friction [N m s/rad].
        coulomb: J1..J4 Coulomb friction (MuJoCo ``frictionloss``) [N m].
        armature: J1..J4 rotor inertia [kg m^2].
        offset: J1..J4 torque the commands carry beyond the model; the plant applies the
            command minus it [N m].
        pendulum_mass_scale: Pendulum mass over the model's [-].
        pendulum_com_shift: Pendulum centre of mass moved along the pole [m].
        hinge_damping: Both hinges' viscous friction [N m s/rad].
        hinge_friction: Both hinges' Coulomb friction [N m].
        marker_offsets: Each marker's displacement from its nominal site, in the pole's frame
            (x, y, z per marker) [m]; empty for none.
        base_tilt: The base's tilt about the world x and y axes [rad].
        seed: The seed it was drawn with (``None``: not drawn).
        source: The uncertainty it was drawn from.
    """

    damping: tuple[float, ...] = (0.0,) * 4  # [N m s/rad]
    coulomb: tuple[float, ...] = (0.0,) * 4  # [N m]
    armature: tuple[float, ...] = (0.0,) * 4  # [kg m^2]
    offset: tuple[float, ...] = (0.0,) * 4  # [N m]
    pendulum_mass_scale: float = 1.0  # [-]
    pendulum_com_shift: float = 0.0  # [m]
    hinge_damping: float = 0.0  # [N m s/rad]
    hinge_friction: float = 0.0  # [N m]
    marker_offsets: tuple[tuple[float, float, float], ...] = ()  # [m]
    base_tilt: tuple[float, float] = (0.0, 0.0)  # [rad]
    seed: int | None = None
    source: str = ""

    def __post_init__(self) -> None:
        JointParams(damping=tuple(self.damping), coulomb=tuple(self.coulomb),
                    armature=tuple(self.armature), offset=tuple(self.offset))  # fmt: skip
        if not (is_finite(self.pendulum_mass_scale) and self.pendulum_mass_scale > 0):
            raise ParameterError("pendulum_mass_scale", self.pendulum_mass_scale, "> 0")
        for name in ("pendulum_com_shift", "hinge_damping", "hinge_friction"):
            value = getattr(self, name)
            if not is_finite(value) or (name != "pendulum_com_shift" and value < 0):
                raise ParameterError(name, value, "a finite number" +
                                     ("" if name == "pendulum_com_shift" else " >= 0"))  # fmt: skip
        for xyz in self.marker_offsets:
            if len(xyz) != 3 or not all(is_finite(v) for v in xyz):
                raise ParameterError("marker_offsets", self.marker_offsets,
                                     "three finite numbers per marker [m]")  # fmt: skip
        if len(self.base_tilt) != 2 or not all(is_finite(v) for v in self.base_tilt):
            raise ParameterError("base_tilt", self.base_tilt, "two finite angles [rad]")

    def text(self) -> str:
        """One line per group, for a run's log and page."""
        def four(v):
            return " / ".join(f"{x:.3g}" for x in v)
        tilt = math.degrees(math.hypot(*self.base_tilt))
        return (f"{self.source}, seed {self.seed}: damping {four(self.damping)} N m s/rad, "
                f"coulomb {four(self.coulomb)} N m, armature {four(self.armature)} kg m^2, "
                f"offset {four(self.offset)} N m; pendulum mass x{self.pendulum_mass_scale:.3f}, "
                f"COM {self.pendulum_com_shift * 1e3:+.1f} mm; hinges {self.hinge_damping:.2g} "
                f"N m s/rad, {self.hinge_friction:.2g} N m; base tilt {tilt:.2f} deg")


@dataclass(frozen=True)
class PlantUncertainty:
    """What is known of the real arm: identified intervals and stated ranges.

    Attributes:
        joints: The arm joints' identified 95 % intervals (drawn uniformly within).
        pendulum_mass_scale: Range of the pendulum's mass over the model's [-].
        pendulum_com_shift: Range of its centre of mass along the pole [m].
        hinge_damping: Range of the hinges' viscous friction [N m s/rad].
        hinge_friction: Range of the hinges' Coulomb friction [N m].
        marker_offset: Largest displacement of a marker from its nominal site, in a uniform
            random direction [m].
        base_tilt: Largest tilt of the base, about a uniform random horizontal axis [rad].
        name: Its name (``--plant-uncertainty``).
    """

    joints: JointIntervals
    # Never weighed with its printed hinge parts: +-10 %.
    pendulum_mass_scale: Interval = (0.9, 1.1)  # [-]
    # Where the cap and the markers' mounts put the COM: +-2 cm along the pole.
    pendulum_com_shift: Interval = (-0.02, 0.02)  # [m]
    # Printed hinges on small bearings: up to a millinewton-metre, never measured.
    hinge_damping: Interval = (0.0, 1e-3)  # [N m s/rad]
    hinge_friction: Interval = (0.0, 1e-3)  # [N m]
    # Markers glued by hand: up to 3 mm from where the model puts them.
    marker_offset: float = 3e-3  # [m]
    # The base's level was never checked: up to 1 degree.
    base_tilt: float = math.radians(1.0)  # [rad]
    name: str = ""

    def __post_init__(self) -> None:
        check_interval("pendulum_mass_scale", self.pendulum_mass_scale, 0.0)
        if self.pendulum_mass_scale[0] <= 0:
            raise ParameterError("pendulum_mass_scale", self.pendulum_mass_scale, "above 0")
        check_interval("pendulum_com_shift", self.pendulum_com_shift)
        check_interval("hinge_damping", self.hinge_damping, 0.0)
        check_interval("hinge_friction", self.hinge_friction, 0.0)
        for name in ("marker_offset", "base_tilt"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")

    def sample(self, seed: int, markers: int = 0) -> PlantSample:
        """The arm of ``seed`` (the same seed, the same arm), with ``markers`` marker offsets."""
        rng = np.random.default_rng([_STREAM, int(seed)])

        def draw(interval: Interval) -> float:
            return float(rng.uniform(*interval))

        joints = {k: tuple(draw(iv) for iv in getattr(self.joints, k)) for k in JOINT_FIELDS}
        scalars = {k: draw(getattr(self, k)) for k in (
            "pendulum_mass_scale", "pendulum_com_shift", "hinge_damping", "hinge_friction")}
        offsets = []
        for _ in range(markers):
            d = rng.normal(size=3)
            d *= self.marker_offset * float(rng.uniform()) / max(float(np.linalg.norm(d)), 1e-12)
            offsets.append(tuple(float(v) for v in d))
        axis = float(rng.uniform(0.0, 2.0 * math.pi))
        tilt = self.base_tilt * float(rng.uniform())
        return PlantSample(**joints, **scalars, marker_offsets=tuple(offsets),
                           base_tilt=(tilt * math.cos(axis), tilt * math.sin(axis)),
                           seed=int(seed), source=self.name)  # fmt: skip


def lab_uncertainty() -> PlantUncertainty:
    """The lab's WAM (:data:`~pacro.models.options.LAB_JOINTS_FILE` and the stated ranges)."""
    return PlantUncertainty(read_joint_intervals(LAB_JOINTS_FILE), name="lab")


UNCERTAINTIES = {"lab": lab_uncertainty}
"""Named uncertainties (``--plant-uncertainty NAME``; also ``none`` or a ``pacro identify``
file)."""


def uncertainty_choices() -> tuple[str, ...]:
    """The names ``--plant-uncertainty`` takes (beside a ``PARAMS.json``)."""
    return (NO_UNCERTAINTY, *UNCERTAINTIES)


def check_uncertainty_name(value: str | None) -> None:
    """Check ``--plant-uncertainty``: ``None``, a name, or a readable file with intervals.

    Raises:
        UnknownNameError: Neither (lists the names).
        ModelFileError: A file that is missing, malformed or without intervals.
    """
    if value is None or value in uncertainty_choices():
        return
    if is_params_file(value):
        read_joint_intervals(value)
        return
    raise UnknownNameError("plant uncertainty", value, (*uncertainty_choices(), "PARAMS.json"))


def get_uncertainty(value: str) -> PlantUncertainty | None:
    """The uncertainty ``value`` names (``None`` for ``none``)."""
    check_uncertainty_name(value)
    if value == NO_UNCERTAINTY:
        return None
    if is_params_file(value):
        return PlantUncertainty(read_joint_intervals(value), name=Path(value).name)
    return UNCERTAINTIES[value]()


@dataclass(frozen=True)
class _Ids:
    """The plant model's elements a sample changes (found by name once)."""

    pendulum: int
    hinges: tuple[int, ...]
    markers: tuple[int, ...]


def _ids(m: mujoco.MjModel) -> _Ids:
    def find(kind, name):
        return mujoco.mj_name2id(m, kind, name)
    markers = []
    while (i := find(mujoco.mjtObj.mjOBJ_SITE, f"marker_{len(markers)}")) >= 0:
        markers.append(i)
    hinges = tuple(m.jnt_dofadr[find(mujoco.mjtObj.mjOBJ_JOINT, n)]
                   for n in ("pendulum_x", "pendulum_y"))  # fmt: skip
    return _Ids(find(mujoco.mjtObj.mjOBJ_BODY, "pendulum"), hinges, tuple(markers))


def perturb_plant(m: mujoco.MjModel, sample: PlantSample) -> mujoco.MjModel:
    """What the generated model has no field for, set on the plant's MuJoCo model (in place).

    The hinges' friction, the pendulum's centre of mass along the pole (its inertia about the
    COM kept), the markers' sites and the base's tilt (gravity turned by it). The arm's joint
    parameters and the pendulum's mass go through :class:`~pacro.models.WamParams` instead.
    """
    ids = _ids(m)
    for dof in ids.hinges:
        m.dof_damping[dof] = sample.hinge_damping
        m.dof_frictionloss[dof] = sample.hinge_friction
    m.body_ipos[ids.pendulum, 2] += sample.pendulum_com_shift
    for site, xyz in zip(ids.markers, sample.marker_offsets, strict=False):
        m.site_pos[site] += xyz
    ax, ay = sample.base_tilt
    if ax or ay:
        rot = np.empty(9)
        quat = np.empty(4)
        mujoco.mju_axisAngle2Quat(quat, np.array([1.0, 0.0, 0.0]), ax)
        qy = np.empty(4)
        mujoco.mju_axisAngle2Quat(qy, np.array([0.0, 1.0, 0.0]), ay)
        mujoco.mju_mulQuat(quat, qy, quat)
        mujoco.mju_quat2Mat(rot, quat)
        # A base tilted by R sees gravity turned by R^T in its own frame.
        m.opt.gravity[:] = rot.reshape(3, 3).T @ np.array(m.opt.gravity)
    return m
