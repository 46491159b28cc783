"""pacro's own log format, for robots and tools other than the lab's.

An ``.npz`` with, one row per sample and in pacro's joint convention and world frame:

============= ======= ========================================================
array         shape   content
============= ======= ========================================================
``t``         n       time stamps [s], strictly increasing
``q``         n x 4   arm joint angles J1..J4 [rad]
``v``         n x 4   arm joint velocities [rad/s]
``tau``       n x 4   commanded arm torques [N m] (gravity included if it is)
``direction`` n x 3   the pole's unit vector, pivot to tip, in the world
============= ======= ========================================================

Rows holding NaN are reported and skipped. A reference for ``pacro log import --reference``
in this format is a CSV or NPY of (t, x, y, z) rows: tip offsets from the nominal tip [s, m].
"""

from __future__ import annotations

import os

from ..models import get_conventions
from ._base import RobotLog, build_log, npz_arrays

NAME = "pacro"


def read(path: str | os.PathLike) -> RobotLog:
    """Read a log in pacro's format.

    Raises:
        LogFileError: Missing file or array, wrong shapes, time going back, no usable rows.
    """
    path = str(path)
    a = npz_arrays(path, ("t", "q", "v", "tau", "direction"))
    return build_log(path, NAME, get_conventions(NAME), a["t"], a["q"], a["v"], a["tau"],
                     a["direction"])  # fmt: skip
