"""Number formatting shared by the URDF and MJCF writers."""

from __future__ import annotations

from collections.abc import Iterable


def num(x: float) -> str:
    """Shortest text that round-trips the float; tiny round-off (|x| < 1e-15) is written as 0."""
    x = float(x)
    if abs(x) < 1e-15:
        return "0"
    text = repr(x)
    return text[:-2] if text.endswith(".0") else text


def vec(values: Iterable[float]) -> str:
    """Space-separated :func:`num` of each value."""
    return " ".join(num(v) for v in values)
