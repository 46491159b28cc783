"""Tip trajectories: setpoints, circle, spiral, figure eight and user files.

Every generator returns offsets from the initial tip position sampled on the simulation grid;
:meth:`Trajectory.at` evaluates the absolute target, holding the last point after the end.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError, TrajectoryFileError, UnknownNameError

DIRECTIONS = {"x": 0, "y": 1, "z": 2}
"""World axes a setpoint can step along; any unit vector can be written ``"ux/uy/uz"``."""


def direction_vector(direction: str) -> np.ndarray:
    """The unit vector of a setpoint direction: ``x``, ``y``, ``z`` or ``"ux/uy/uz"``.

    Raises:
        UnknownNameError: Neither an axis nor three numbers.
        ParameterError: Three numbers that are not a unit vector (to 1e-5).
    """
    if direction in DIRECTIONS:
        unit = np.zeros(3)
        unit[DIRECTIONS[direction]] = 1.0
        return unit
    try:
        unit = np.array([float(v) for v in str(direction).split("/")])
    except ValueError:
        unit = np.zeros(0)
    if unit.shape != (3,):
        raise UnknownNameError("direction", str(direction), [*DIRECTIONS, "ux/uy/uz"])
    if not (np.all(np.isfinite(unit)) and abs(np.linalg.norm(unit) - 1.0) <= 1e-5):
        raise ParameterError("direction", direction, "a unit vector ux/uy/uz (norm 1)")
    return unit / np.linalg.norm(unit)
PLANES = ("xz", "xy", "yz")


@dataclass(frozen=True)
class Trajectory:
    """Tip targets on a uniform time grid.

    Attributes:
        name: What it is (e.g. ``"circle"``).
        t: Sample times, uniform, starting at 0 [s].
        p: Absolute target positions, one row per sample [m].
        kind: ``"setpoint"`` (errors over the last 300 steps) or ``"path"`` (whole run).
    """

    name: str
    t: np.ndarray  # [s]
    p: np.ndarray  # [m]
    kind: str = "path"

    def __post_init__(self) -> None:
        if self.t.ndim != 1 or self.p.shape != (self.t.size, 3) or self.t.size < 2:
            raise ParameterError("trajectory", (self.t.shape, self.p.shape),
                                 "t of shape (N,), p of shape (N, 3), N >= 2")  # fmt: skip
        if not (np.all(np.isfinite(self.t)) and np.all(np.isfinite(self.p))):
            raise ParameterError("trajectory", "non-finite values", "finite numbers")

    @property
    def dt(self) -> float:
        """Sample period [s]."""
        return float(self.t[1] - self.t[0])

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])

    def at(self, times: np.ndarray | float) -> np.ndarray:
        """Targets at ``times`` (linear interpolation; the last point is held after the end)."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.empty((times.size, 3))
        for i in range(3):
            out[:, i] = np.interp(times, self.t, self.p[:, i])
        return out

    def cropped(self, step: int) -> Trajectory:
        """The trajectory with every sample from ``step`` on replaced by sample ``step``."""
        if not 0 <= step < self.t.size:
            raise ParameterError("crop step", step, f"in [0, {self.t.size - 1}]")
        p = self.p.copy()
        p[step:] = p[step]
        return Trajectory(self.name, self.t, p, self.kind)


def _grid(duration: float, dt: float) -> np.ndarray:
    if not (is_finite(duration) and duration > 0):
        raise ParameterError("duration", duration, "a finite number > 0")
    if not (is_finite(dt) and 0 < dt <= duration):
        raise ParameterError("dt", dt, f"in (0, duration = {duration}]")
    n = int(round(duration / dt))
    return np.arange(n + 1) * dt


def _ramp(t: np.ndarray, ramp_time: float) -> np.ndarray:
    """Smoothstep from 0 to 1 over ``ramp_time`` (1 everywhere when ramp_time is 0)."""
    if ramp_time <= 0:
        return np.ones_like(t)
    s = np.clip(t / ramp_time, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def _check_shape(radius: float, omega: int) -> None:
    if not (is_finite(radius) and radius > 0):
        raise ParameterError("radius", radius, "a finite number > 0 [m]")
    if not isinstance(omega, int) or omega == 0:
        raise ParameterError("omega", omega, "a non-zero integer (revolutions; sign = direction)")


def _planar(radius: float, omega: int, duration: float, dt: float, plane: str,
            lookahead: float = 0.0):  # fmt: skip
    """Validated grid, phase omega * 2 pi t / duration, zero offsets and the plane's axes.

    The grid runs ``lookahead`` seconds beyond ``duration``, the motion going on at its speed.
    """
    _check_shape(radius, omega)
    if not (is_finite(lookahead) and lookahead >= 0):
        raise ParameterError("lookahead", lookahead, "a finite number >= 0 [s]")
    _grid(duration, dt)  # the run's own grid must be valid
    t = _grid(duration + lookahead, dt)
    axes = _plane_axes(plane)
    return t, omega * 2.0 * np.pi * t / duration, np.zeros((t.size, 3)), axes


def _plane_axes(plane: str) -> tuple[int, int, int]:
    """Indices of the (first, second, normal) axes of a plane name."""
    if plane not in PLANES:
        raise UnknownNameError("plane", plane, PLANES)
    a, b = DIRECTIONS[plane[0]], DIRECTIONS[plane[1]]
    return a, b, 3 - a - b


def setpoint(
    p0: np.ndarray,
    direction: str = "x",
    distance: float = 0.1,
    orientation: int = -1,
    duration: float = 6.0,
    dt: float = 0.002,
) -> Trajectory:
    """A step of ``orientation * distance`` along ``direction`` from the initial tip ``p0``.

    ``direction`` is a world axis (``x``, ``y``, ``z``: only that coordinate changes) or a unit
    vector ``"ux/uy/uz"``.
    """
    unit = direction_vector(direction)
    if orientation not in (-1, 1):
        raise ParameterError("orientation", orientation, "-1 or 1")
    if not (is_finite(distance) and distance >= 0):
        raise ParameterError("distance", distance, "a finite number >= 0 [m]")
    t = _grid(duration, dt)
    target = np.asarray(p0, dtype=float).copy()
    if direction in DIRECTIONS:  # exactly the report's: one coordinate changes
        target[DIRECTIONS[direction]] += orientation * distance
    else:
        target += orientation * distance * unit
    name = f"setpoint ({direction}, {distance:g}, {orientation:+d})"
    return Trajectory(name, t, np.tile(target, (t.size, 1)), "setpoint")  # fmt: skip


def circle(
    p0: np.ndarray,
    radius: float = 0.1,
    omega: int = 4,
    duration: float = 6.0,
    dt: float = 0.002,
    plane: str = "xz",
    ramp_time: float = 0.0,
    lookahead: float = 0.0,
) -> Trajectory:
    """|omega| revolutions in ``duration``, starting at the lowest point, which is ``p0``.

    The offset is ``r (sin(omega theta), 1 - cos(omega theta))`` in the plane's two axes, with
    ``theta = 2 pi t / duration``; the sign of ``omega`` sets the direction. ``lookahead``
    [s] goes on beyond the end (what a controller's horizon sees there).
    """
    t, phase, offset, (a, b, _) = _planar(radius, omega, duration, dt, plane, lookahead)
    offset[:, a] = radius * np.sin(phase)
    offset[:, b] = radius * (1.0 - np.cos(phase))
    offset *= _ramp(t, ramp_time)[:, None]
    return Trajectory(f"circle r={radius:g} omega={omega}", t, np.asarray(p0) + offset)


def spiral(
    p0: np.ndarray,
    radius: float = 0.1,
    height: float = 0.12,
    omega: int = 2,
    duration: float = 6.0,
    dt: float = 0.002,
    plane: str = "xy",
    ramp_time: float = 0.0,
    lookahead: float = 0.0,
) -> Trajectory:
    """|omega| revolutions in the plane while the height rises to ``height`` and returns.

    The height rises linearly over the first half and returns over the second; the trajectory
    starts at ``p0``. ``lookahead`` [s] goes on beyond the end.
    """
    if not is_finite(height):
        raise ParameterError("height", height, "a finite number [m]")
    t, phase, offset, (a, b, n) = _planar(radius, omega, duration, dt, plane, lookahead)
    offset[:, a] = radius * np.sin(phase)
    offset[:, b] = radius * (np.cos(phase) - 1.0)
    half = duration / 2.0
    offset[:, n] = height * np.minimum(t / half, 2.0 - t / half)
    offset *= _ramp(t, ramp_time)[:, None]
    return Trajectory(f"spiral r={radius:g} h={height:g} omega={omega}", t,
                      np.asarray(p0) + offset)  # fmt: skip


def figure_eight(
    p0: np.ndarray,
    radius: float = 0.1,
    omega: int = 2,
    duration: float = 6.0,
    dt: float = 0.002,
    plane: str = "xz",
    ramp_time: float = 0.0,
    lookahead: float = 0.0,
) -> Trajectory:
    """A lemniscate of Gerono through ``p0``: (r sin(w theta), r/2 sin(2 w theta)).

    ``lookahead`` [s] goes on beyond the end.
    """
    t, phase, offset, (a, b, _) = _planar(radius, omega, duration, dt, plane, lookahead)
    offset[:, a] = radius * np.sin(phase)
    offset[:, b] = 0.5 * radius * np.sin(2.0 * phase)
    offset *= _ramp(t, ramp_time)[:, None]
    return Trajectory(f"figure-eight r={radius:g} omega={omega}", t, np.asarray(p0) + offset)


def load_trajectory(path: str | Path, p0: np.ndarray | None = None, dt: float = 0.002
                    ) -> Trajectory:  # fmt: skip
    """Read (t, x, y, z) rows from a CSV (header allowed) or NPY file, resampled to ``dt``.

    Args:
        path: The file.
        p0: If given, the positions are offsets from this initial tip position; otherwise they
            are absolute world positions.
        dt: Output sample period [s].

    Raises:
        TrajectoryFileError: Missing file, wrong shape, NaN, or non-increasing time (naming the
            row, 1-based among the data rows).
    """
    path = Path(path)
    if not path.is_file():
        raise TrajectoryFileError(str(path), "no such file")
    try:
        if path.suffix.lower() == ".npy":
            data = np.load(path, allow_pickle=False)
        else:
            data = _read_csv(path)
    except ValueError as e:
        raise TrajectoryFileError(str(path), f"cannot read it: {e}") from e
    data = np.asarray(data, dtype=float)
    if data.ndim != 2 or data.shape[1] != 4:
        raise TrajectoryFileError(str(path), f"expected 4 columns t, x, y, z; got shape "
                                             f"{data.shape}")  # fmt: skip
    if data.shape[0] < 2:
        raise TrajectoryFileError(str(path), "needs at least 2 rows")
    bad = np.nonzero(~np.all(np.isfinite(data), axis=1))[0]
    if bad.size:
        raise TrajectoryFileError(str(path), "NaN or infinite value", int(bad[0]) + 1)
    steps = np.nonzero(np.diff(data[:, 0]) <= 0)[0]
    if steps.size:
        raise TrajectoryFileError(str(path), "time is not strictly increasing",
                                  int(steps[0]) + 2)  # fmt: skip
    t_in = data[:, 0] - data[0, 0]
    t = _grid(float(t_in[-1]), min(dt, float(t_in[-1])))
    p = np.column_stack([np.interp(t, t_in, data[:, i]) for i in (1, 2, 3)])
    if p0 is not None:
        p = p + np.asarray(p0)
    return Trajectory(f"file {path.name}", t, p)


def _read_csv(path: Path) -> np.ndarray:
    rows = []
    for lineno, line in enumerate(path.read_text().splitlines(), start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        fields = [f.strip() for f in text.replace(";", ",").split(",")]
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            if not rows and lineno == 1:  # a header line
                continue
            raise TrajectoryFileError(str(path), f"not a number in {text!r}",
                                      len(rows) + 1) from None  # fmt: skip
        if len(rows[-1]) != 4:
            raise TrajectoryFileError(str(path), f"expected 4 columns t, x, y, z, got "
                                                 f"{len(rows[-1])}", len(rows))  # fmt: skip
    return np.array(rows) if rows else np.zeros((0, 4))
