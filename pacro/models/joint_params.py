"""Identified joint parameters: the file ``pacro identify`` writes and ``--friction`` reads.

The file is JSON::

    {"format": "pacro-joint-params", "version": 1,
     "damping": [4 x N m s/rad], "coulomb": [4 x N m], "armature": [4 x kg m^2],
     "offset": [4 x N m], "ci95": {"damping": [[lo, hi] x 4], ...}, ...}

``damping``, ``coulomb`` and ``armature`` go into the model (URDF/MJCF ``damping``,
``frictionloss``, ``armature``); ``offset`` is recorded, not modelled (a constant torque the
commands carry beyond the model, e.g. a gravity error: no model file has a field for it).
Anything else in the file (fit figures, confidence intervals) is kept for people.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from .._numbers import is_finite
from ..exceptions import ModelFileError, ParameterError

FILE_FORMAT = "pacro-joint-params"


@dataclass(frozen=True)
class JointParams:
    """Per-joint parameters of J1..J4.

    Attributes:
        damping: Viscous friction [N m s/rad].
        coulomb: Coulomb friction [N m].
        armature: Rotor inertia [kg m^2].
        offset: Constant torque offset [N m] (recorded only).
    """

    damping: tuple[float, float, float, float] = (0.0,) * 4  # [N m s/rad]
    coulomb: tuple[float, float, float, float] = (0.0,) * 4  # [N m]
    armature: tuple[float, float, float, float] = (0.0,) * 4  # [kg m^2]
    offset: tuple[float, float, float, float] = (0.0,) * 4  # [N m]

    def __post_init__(self) -> None:
        for name in ("damping", "coulomb", "armature", "offset"):
            values = getattr(self, name)
            if len(values) != 4 or not all(is_finite(v) for v in values):
                raise ParameterError(name, values, "four finite numbers, one per arm joint")
            if name != "offset" and min(values) < 0:
                raise ParameterError(name, values, "numbers >= 0 (a model cannot take a "
                                                   "negative value)")  # fmt: skip


def is_params_file(value: str | None) -> bool:
    """``value`` names a parameter file (``*.json``) rather than a friction name."""
    return isinstance(value, str) and value.lower().endswith(".json")


def read_joint_params(path: str | os.PathLike) -> JointParams:
    """Read a file written by ``pacro identify``.

    Raises:
        ModelFileError: Missing, not JSON, not this format, or a field of the wrong shape.
    """
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(str(path), "no such parameter file (pacro identify --out writes one)")
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ModelFileError(str(path), f"not a JSON file ({e})") from e
    if not isinstance(data, dict) or data.get("format") != FILE_FORMAT:
        raise ModelFileError(str(path), f"not a {FILE_FORMAT} file (written by pacro identify)")
    try:
        return JointParams(**{k: tuple(float(v) for v in data[k])
                              for k in ("damping", "coulomb", "armature", "offset")})  # fmt: skip
    except (KeyError, TypeError, ValueError) as e:
        raise ModelFileError(str(path), f"bad field ({e})") from e


def joint_params_document(params: JointParams, **extra: object) -> dict:
    """The JSON document of ``params`` with ``extra`` entries (figures, intervals)."""
    return {"format": FILE_FORMAT, "version": 1,
            **{k: list(getattr(params, k)) for k in ("damping", "coulomb", "armature", "offset")},
            **extra}  # fmt: skip


def dumps(params: JointParams, **extra: object) -> str:
    """``params`` as the file's text."""
    return json.dumps(joint_params_document(params, **extra), indent=2) + "\n"
