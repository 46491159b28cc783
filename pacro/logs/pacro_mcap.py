"""A wall-clock run's MCAP (``pacro robot --out DIR``: ``messages.mcap``) as a robot log.

The robot side's record of every message: its joint readings (``/pacro/joint_states``: the
encoders' positions and the torques acting, stamped when read) and the motion capture's
frames (``/pacro/markers``: the markers as measured, stamped when taken). The log's samples
are the joint readings; velocities are their finite differences; the pole's direction at a
reading is the line through the latest frame's markers taken by then (lowest marker to
highest, the pivot's side first). A reading sent twice (the first reading is repeated until
the controller answers) counts once.
"""

from __future__ import annotations

import os

import numpy as np

from ..exceptions import LogFileError
from ..models import get_conventions
from ..wire import JointReading, MarkerFrame
from ..wire.mcap import read_mcap
from ._base import RobotLog, build_log

NAME = "pacro-mcap"


def _direction(frame: MarkerFrame) -> np.ndarray:
    """The markers' line, pointing from the lowest-numbered marker to the highest."""
    order = np.argsort(frame.ids)
    points = frame.markers[order]
    centred = points - points.mean(axis=0)
    d = np.linalg.svd(centred, full_matrices=False)[2][0]
    return d if np.dot(points[-1] - points[0], d) >= 0 else -d


def read(path: str | os.PathLike) -> RobotLog:
    """Read the joint readings and frames of a wall-clock run's MCAP.

    Raises:
        LogFileError: Missing or malformed file, no joint readings or no frames.
    """
    path = str(path)
    messages = read_mcap(path)
    readings, seen = [], set()
    for topic, _, m in messages:  # a reading sent again (the first before a subscriber) once
        if topic == "joint_states" and isinstance(m, JointReading) and m.stamp not in seen:
            seen.add(m.stamp)
            readings.append(m)
    frames = sorted((m for topic, _, m in messages if topic == "markers"
                     and isinstance(m, MarkerFrame)), key=lambda f: f.stamp)  # fmt: skip
    if len(readings) < 2:
        raise LogFileError(path, f"{len(readings)} joint readings on /pacro/joint_states")
    if not frames:
        raise LogFileError(path, "no motion-capture frame on /pacro/markers")
    t = np.array([r.stamp for r in readings])
    q = np.array([r.q for r in readings])
    tau = np.array([r.tau for r in readings])
    v = np.gradient(q, t, axis=0)
    taken = np.array([f.stamp for f in frames])
    directions = np.array([_direction(f) for f in frames])
    latest = np.clip(np.searchsorted(taken, t, side="right") - 1, 0, len(frames) - 1)
    return build_log(path, NAME, get_conventions("pacro"), t, q, v, tau, directions[latest])
