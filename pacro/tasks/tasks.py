"""Task descriptions: what the tip should do, independent of the controller."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..exceptions import ParameterError, UnknownNameError
from . import trajectories as tr
from .references import REFERENCE_FORMATS, load_reference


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

    def build(self, p0: np.ndarray, duration: float, dt: float, lookahead: float = 0.0
              ) -> tr.Trajectory:  # fmt: skip
        """The target from the initial tip ``p0`` (held beyond the end: ``lookahead`` unused)."""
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

    def build(self, p0: np.ndarray, duration: float, dt: float, lookahead: float = 0.0
              ) -> tr.Trajectory:  # fmt: skip
        """The target from the initial tip ``p0``, going on ``lookahead`` s beyond the end."""
        return tr.circle(p0, self.radius, self.omega, duration, dt, self.plane, self.ramp_time,
                         lookahead)  # fmt: skip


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

    def build(self, p0: np.ndarray, duration: float, dt: float, lookahead: float = 0.0
              ) -> tr.Trajectory:  # fmt: skip
        """The target from the initial tip ``p0``, going on ``lookahead`` s beyond the end."""
        return tr.spiral(p0, self.radius, self.height, self.omega, duration, dt, self.plane,
                         self.ramp_time, lookahead)  # fmt: skip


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

    def build(self, p0: np.ndarray, duration: float, dt: float, lookahead: float = 0.0
              ) -> tr.Trajectory:  # fmt: skip
        """The target from the initial tip ``p0``, going on ``lookahead`` s beyond the end."""
        return tr.figure_eight(p0, self.radius, self.omega, duration, dt, self.plane,
                               self.ramp_time, lookahead)  # fmt: skip


@dataclass(frozen=True)
class FileTask:
    """A user trajectory from a file: (t, x, y, z) rows, or a lab reference.

    Attributes:
        path: The file.
        relative: Positions are offsets from the initial tip (else absolute world positions);
            a ``lab-wam`` reference is always relative.
        kind: ``"path"``.
        format: ``"rows"`` (CSV or NPY rows) or ``"lab-wam"`` (the lab's reference npz:
            column 0, 8 ms, played ``loops`` times as on the rig).
        loops: Plays of a ``lab-wam`` reference.
    """

    path: str
    relative: bool = False
    kind: str = "path"
    format: str = "rows"
    loops: int = 4

    def __post_init__(self) -> None:
        if self.format not in tuple(REFERENCE_FORMATS):
            raise UnknownNameError("trajectory format", self.format, tuple(REFERENCE_FORMATS))
        if not (isinstance(self.loops, int) and self.loops >= 1):
            raise ParameterError("loops", self.loops, "an integer >= 1")

    def build(self, p0: np.ndarray, duration: float | None, dt: float, lookahead: float = 0.0
              ) -> tr.Trajectory:  # fmt: skip
        """The trajectory read from the file, resampled to ``dt``.

        ``duration`` is the file's; nothing is known beyond its end, where it is held
        (``lookahead`` unused).
        """
        if self.format == "rows":
            return tr.load_trajectory(Path(self.path), p0 if self.relative else None, dt)
        t_in, offsets = load_reference(self.path, self.format, self.loops)
        t = np.arange(int(round(t_in[-1] / dt)) + 1) * dt
        p = np.column_stack([np.interp(t, t_in, offsets[:, i]) for i in range(3)])
        return tr.Trajectory(f"{self.format} reference {Path(self.path).name}", t,
                             np.asarray(p0) + p)  # fmt: skip


Task = SetpointTask | CircleTask | SpiralTask | FigureEightTask | FileTask


def task_name(task: Task) -> str:
    """The name a summary stores for a task (``setpoint``, ``circle``, ``figureeight`` ...)."""
    return type(task).__name__.removesuffix("Task").lower()
