"""The lab's logs of the real WAM (``Flo-Wo/IP2-Pendulum-Acrobatics``, ``eval_real_system``).

An ``.npz`` with ``ts`` (n) [s], ``pos`` (n x 7): J1..J4 [rad] and the pole's unit direction in
the lab's world frame, ``vel`` (n x 4) [rad/s] and ``torques`` (n x 4), the commanded torques
[N m]. The lab's J1 turns the other way from pacro's and its world is pacro's rotated +90 deg
about z (:data:`pacro.models.CONVENTIONS` ``["lab-wam"]``); the reader converts both.
"""

from __future__ import annotations

import os

from ..exceptions import LogFileError
from ..models import get_conventions
from ._base import RobotLog, build_log, npz_arrays

NAME = "lab-wam"


def read(path: str | os.PathLike) -> RobotLog:
    """Read one of the lab's ``achieved_trajectory_*.npz`` logs.

    Raises:
        LogFileError: Missing file or array, wrong shapes, time going back, no usable rows.
    """
    path = str(path)
    a = npz_arrays(path, ("ts", "pos", "vel", "torques"))
    pos = a["pos"]
    if pos.ndim != 2 or pos.shape[1] != 7:
        raise LogFileError(path, f"'pos' must be n x 7 (4 joints, then the pole's direction), "
                                 f"got shape {pos.shape}")  # fmt: skip
    return build_log(path, NAME, get_conventions(NAME), a["ts"], pos[:, :4], a["vel"],
                     a["torques"], pos[:, 4:7])  # fmt: skip
