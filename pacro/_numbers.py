"""Numeric checks shared by the parameter classes (layer 0)."""

from __future__ import annotations

import math
import numbers


def is_finite(value: object) -> bool:
    """Whether ``value`` is a finite real number.

    Unlike :func:`math.isfinite` it answers False, instead of raising ``TypeError``, for what
    is not a number (a string from a config file, ``None``), so a parameter class can report
    the field by name; a bool is not taken for 0 or 1.
    """
    return (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and math.isfinite(value))  # fmt: skip
