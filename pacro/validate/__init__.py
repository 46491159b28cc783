"""Validation: prove that a URDF and an MJCF describe the same robot, and say where they differ."""

from ._pair import FramePair, MatchedJoint, ModelPair
from .convert import mjcf_from_urdf
from .core import BUILTIN_FRAMES, builtin_setups, validate_builtin, validate_files, validate_pair
from .plausibility import (
    COM_TOLERANCE,
    BodyPlausibility,
    PlausibilityReport,
    check_mj_model,
    check_mjcf,
    check_urdf,
)
from .report import Finding, QuantityResult, Tolerances, ValidationReport, ValidationSettings

__all__ = [
    "BUILTIN_FRAMES",
    "BodyPlausibility",
    "Finding",
    "PlausibilityReport",
    "COM_TOLERANCE",
    "check_mj_model",
    "check_mjcf",
    "check_urdf",
    "FramePair",
    "MatchedJoint",
    "ModelPair",
    "QuantityResult",
    "Tolerances",
    "ValidationReport",
    "ValidationSettings",
    "builtin_setups",
    "mjcf_from_urdf",
    "validate_builtin",
    "validate_files",
    "validate_pair",
]
