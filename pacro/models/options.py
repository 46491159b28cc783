"""User-level model options (those of ``pacro build-models``), applied to any preset."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .._numbers import is_finite
from .._vocabulary import option
from ..exceptions import ParameterError, UnknownNameError
from .joint_params import JointParams, is_params_file, read_joint_params
from .wam import IDENTIFIED_FRICTION, TORQUE_LIMITS, PendulumParams, WamParams

FRICTIONS: tuple[str, ...] = ("none", "identified", "lab-wam")
"""Named joint parameters: none; the lab's published damping and Coulomb friction; pacro's
identification of the lab's arm (:data:`LAB_JOINTS_FILE`: damping, Coulomb friction and
armature)."""

LAB_JOINTS_FILE = Path(__file__).with_name("lab_wam_joints.json")
"""``pacro identify example:eight --test example:hold --out ...``: the real arm's damping,
Coulomb friction, armature and offsets with their 95 % intervals."""


def marker_fractions(n: int) -> tuple[float, ...]:
    """``n`` marker positions evenly from 40 % to 100 % of the pendulum's length."""
    return tuple(float(f) for f in np.linspace(0.4, 1.0, n))


def check_friction_name(value: str | None, what: str) -> None:
    """Check a friction option: ``None``, a name of :data:`FRICTIONS` or a readable ``*.json``.

    Raises:
        UnknownNameError: Neither a name nor a ``.json`` path (lists the names).
        ModelFileError: A parameter file that is missing or malformed.
    """
    if value is None or value in FRICTIONS:
        return
    if is_params_file(value):
        read_joint_params(value)
        return
    raise UnknownNameError(what, value, (*FRICTIONS, "PARAMS.json"))


def carries_armature(value: str | None) -> bool:
    """The friction option names a parameter set with an armature (``lab-wam`` or a file)."""
    return value == "lab-wam" or is_params_file(value)


def friction_params(value: str) -> JointParams:
    """The joint parameters a friction option names.

    ``none``: zeros; ``identified``: the lab's damping and Coulomb friction; ``lab-wam``
    (:data:`LAB_JOINTS_FILE`) or a ``pacro identify`` file: all its parameters.

    Raises:
        UnknownNameError: Neither a name nor a ``.json`` path.
        ModelFileError: A parameter file that is missing or malformed.
    """
    check_friction_name(value, "friction")
    if value == "identified":
        return JointParams(damping=IDENTIFIED_FRICTION["damping"],
                           coulomb=IDENTIFIED_FRICTION["coulomb"])  # fmt: skip
    if value == "lab-wam":
        return read_joint_params(LAB_JOINTS_FILE)
    return read_joint_params(value) if is_params_file(value) else JointParams()


@dataclass(frozen=True)
class ModelOptions:
    """Changes to a preset's model; ``None`` keeps the preset's value.

    ``friction`` names the lab's viscous and Coulomb friction (``identified``) or a
    ``*.json`` file of ``pacro identify`` (its damping, Coulomb friction and armature per
    joint). The entries below are also the run commands' ``--help``.

    Attributes:
        pendulum_length: Pendulum length [m].
        pendulum_mass: Pendulum mass [kg].
        pendulum_radius: Pendulum radius [m].
        torque_limits: Source of the J1..J4 torque limits [default: the preset's].
        friction: Joint friction of planner and plant: none, identified or a file of pacro
            identify [default: the preset's].
        armature: Rotor inertia added on each arm joint [kg m^2].
        markers: Motion-capture marker sites on the pendulum, evenly from 40 % to 100 % of
            its length (``None``: the preset's, none).
    """

    pendulum_length: float | None = field(default=None,  # [m]
                     metadata=option(low=0, low_open=True))
    pendulum_mass: float | None = field(default=None,  # [kg]
                   metadata=option(low=0, low_open=True))
    pendulum_radius: float | None = field(default=None,  # [m]
                     metadata=option(low=0, low_open=True))
    torque_limits: str | None = field(default=None,
                                      metadata=option(choices=lambda: sorted(TORQUE_LIMITS)))
    friction: str | None = field(default=None, metadata=option(metavar="NAME|PARAMS.json"))
    armature: float | None = field(default=None, metadata=option(cli=False))  # [kg m^2]
    markers: int | None = field(default=None, metadata=option(cli=False))

    def __post_init__(self) -> None:
        if self.markers is not None and not (isinstance(self.markers, int)
                                             and self.markers >= 2):  # fmt: skip
            raise ParameterError("markers", self.markers, "an integer >= 2")
        for name in ("pendulum_length", "pendulum_mass", "pendulum_radius"):
            value = getattr(self, name)
            if value is not None and not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        if self.armature is not None and not (is_finite(self.armature)
                                              and self.armature >= 0):  # fmt: skip
            raise ParameterError("armature", self.armature, "a finite number >= 0 [kg m^2]")
        if self.torque_limits is not None and self.torque_limits not in TORQUE_LIMITS:
            raise UnknownNameError("torque limits", self.torque_limits, sorted(TORQUE_LIMITS))
        check_friction_name(self.friction, "friction")

    def apply(self, params: WamParams) -> WamParams:
        """``params`` with these options applied."""
        pend = params.pendulum
        given = (("length", self.pendulum_length), ("mass", self.pendulum_mass),
                 ("radius", self.pendulum_radius))  # fmt: skip
        changes = {k: v for k, v in given if v is not None}
        if changes:
            params = replace(params, pendulum=PendulumParams(**{**pend.__dict__, **changes}))
        if self.torque_limits is not None:
            params = replace(params, torque_limits=TORQUE_LIMITS[self.torque_limits])
        if self.friction is not None:
            jp = friction_params(self.friction)
            params = replace(params, damping=jp.damping, friction=jp.coulomb)
            if carries_armature(self.friction):  # a file also carries the armature
                params = replace(params, armature=jp.armature)
        if self.armature is not None:
            params = replace(params, armature=(float(self.armature),) * 4)
        if self.markers is not None:
            params = replace(params, markers=marker_fractions(self.markers))
        return params

    def merged(self, other: ModelOptions) -> ModelOptions:
        """These options with ``other``'s non-``None`` values on top."""
        return replace(self, **{k: v for k, v in other.__dict__.items() if v is not None})
