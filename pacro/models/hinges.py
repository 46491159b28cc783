"""The pendulum's two passive hinges: the angles that point the pole along a direction."""

from __future__ import annotations

import math

import numpy as np


def hinge_angles(direction_local: np.ndarray) -> tuple[float, float]:
    """The two hinge angles [rad] that point the pole along ``direction_local``.

    ``direction_local`` is the pole's unit direction in the frame the first hinge turns in
    (hinge x, then hinge y; the pole along z at zero): d = Rx(a) Ry(b) e_z =
    (sin b, -sin a cos b, cos a cos b).
    """
    b = math.asin(max(-1.0, min(1.0, float(direction_local[0]))))
    a = math.atan2(-float(direction_local[1]), float(direction_local[2]))
    return a, b
