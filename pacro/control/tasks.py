"""Task descriptions: what the tip should do, independent of the controller."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import trajectories as tr


@dataclass(frozen=True)
class SetpointTask:
    """The report's setpoint reach (direction, distance, orientation) from the initial tip.

    Attributes:
        direction: ``"x"``, ``"y"``, ``"z"`` or a unit vector ``"ux/uy/uz"``.
        distance: Step length [m].
        orientation: -1 or +1.
    """

    direction: str = "x"
    distance: float = 0.1  # [m]
    orientation: int = -1
    kind: str = "setpoint"

    def __post_init__(self) -> None:
        tr.setpoint(np.zeros(3), self.direction, self.distance, self.orientation, 0.004, 0.002)

    def build(self, p0: np.ndarray, duration: float, dt: float) -> tr.Trajectory:
        """The target trajectory from the initial tip position ``p0``."""
        return tr.setpoint(p0, self.direction, self.distance, self.orientation, duration, dt)


@dataclass(frozen=True)
class CircleTask:
    """A circle through the initial tip (its lowest point); see :func:`trajectories.circle`.

    Attributes:
        radius: Radius [m].
        omega: Revolutions over the run (sign: direction).
        plane: ``"xz"``, ``"xy"`` or ``"yz"``.
        ramp_time: Smooth ramp-in time [s] (0: none, as in the headline figures).
    """

    radius: float = 0.1  # [m]
    omega: int = 4
    plane: str = "xz"
    ramp_time: float = 0.0  # [s]
    kind: str = "path"

    def __post_init__(self) -> None:
        tr.circle(np.zeros(3), self.radius, self.omega, 0.004, 0.002, self.plane)

    def build(self, p0: np.ndarray, duration: float, dt: float) -> tr.Trajectory:
        """The target trajectory from the initial tip position ``p0``."""
        return tr.circle(p0, self.radius, self.omega, duration, dt, self.plane, self.ramp_time)


@dataclass(frozen=True)
class SpiralTask:
    """A spiral through the initial tip; see :func:`trajectories.spiral`.

    Attributes:
        radius: Radius [m].
        height: Peak height reached at half time [m].
        omega: Revolutions over the run (sign: direction).
        plane: Plane of the revolutions; the height is along its normal.
        ramp_time: Smooth ramp-in time [s].
    """

    radius: float = 0.1  # [m]
    height: float = 0.12  # [m]
    omega: int = 2
    plane: str = "xy"
    ramp_time: float = 0.0  # [s]
    kind: str = "path"

    def __post_init__(self) -> None:
        tr.spiral(np.zeros(3), self.radius, self.height, self.omega, 0.004, 0.002, self.plane)

    def build(self, p0: np.ndarray, duration: float, dt: float) -> tr.Trajectory:
        """The target trajectory from the initial tip position ``p0``."""
        return tr.spiral(p0, self.radius, self.height, self.omega, duration, dt, self.plane,
                         self.ramp_time)  # fmt: skip


@dataclass(frozen=True)
class FigureEightTask:
    """A figure eight through the initial tip; see :func:`trajectories.figure_eight`.

    Attributes:
        radius: Half width [m].
        omega: Loops over the run.
        plane: Plane of the figure.
        ramp_time: Smooth ramp-in time [s].
    """

    radius: float = 0.1  # [m]
    omega: int = 2
    plane: str = "xz"
    ramp_time: float = 0.0  # [s]
    kind: str = "path"

    def __post_init__(self) -> None:
        tr.figure_eight(np.zeros(3), self.radius, self.omega, 0.004, 0.002, self.plane)

    def build(self, p0: np.ndarray, duration: float, dt: float) -> tr.Trajectory:
        """The target trajectory from the initial tip position ``p0``."""
        return tr.figure_eight(p0, self.radius, self.omega, duration, dt, self.plane,
                               self.ramp_time)  # fmt: skip


@dataclass(frozen=True)
class FileTask:
    """A user trajectory from a CSV or NPY file of (t, x, y, z) rows.

    Attributes:
        path: The file.
        relative: Positions are offsets from the initial tip (else absolute world positions).
    """

    path: str
    relative: bool = False
    kind: str = "path"

    def build(self, p0: np.ndarray, duration: float | None, dt: float) -> tr.Trajectory:
        """The trajectory read from the file, resampled to ``dt`` (``duration`` is the file's)."""
        return tr.load_trajectory(Path(self.path), p0 if self.relative else None, dt)


Task = SetpointTask | CircleTask | SpiralTask | FigureEightTask | FileTask


def task_name(task: Task) -> str:
    """The name a summary stores for a task (``setpoint``, ``circle``, ``figureeight`` ...)."""
    return type(task).__name__.removesuffix("Task").lower()
