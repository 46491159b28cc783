"""Motion capture of the pole as the rig has it: markers, frames at their own times, late.

Markers are sites on the pendulum at fractions of its length from the pivot
(``WamParams.markers``). A frame is taken at
``k / rate`` exactly (120 Hz is 120 Hz, not rounded to the 2 ms loop): the markers' true
positions then are interpolated between the two loop steps around it. Each marker gets noise
(the lab's law: a random direction times a magnitude uniform in [0, S]; or Gaussian, S per
axis) and may be missing (occlusion); a frame with fewer than two markers is skipped. The
frame is delivered ``latency`` seconds after it was taken. The pole's direction is the
least-squares line through the visible markers (valid at any tilt), and the two hinge angles
follow from it in the frame the hinges turn in, at the arm's joint reading.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..estimation import Frame
from ..exceptions import ParameterError, UnknownNameError
from ..models import hinge_angles
from ..models.options import marker_fractions

NOISE_LAWS: tuple[str, ...] = ("uniform-direction", "gaussian")


@dataclass(frozen=True)
class MocapSettings:
    """The motion-capture system.

    Attributes:
        rate_hz: Frames per second [Hz].
        latency_s: Delivery delay of a frame after it was taken [s].
        markers: Number of markers on the pole.
        marker_fractions: Their positions as fractions of the pole's length from the pivot
            (``None``: evenly from 0.4 to 1.0).
        noise_m: Marker noise scale S [m] (0: none).
        noise_law: ``uniform-direction`` (a random direction times U[0, S], the lab's) or
            ``gaussian`` (S per axis).
        dropout: Probability that a marker is missing from a frame [-].
        seed: Seed of noise and dropout.
    """

    rate_hz: float = 120.0  # [Hz]
    latency_s: float = 0.0  # [s]
    markers: int = 4
    marker_fractions: tuple[float, ...] | None = None
    noise_m: float = 0.0  # [m]
    noise_law: str = "uniform-direction"
    dropout: float = 0.0  # [-]
    seed: int = 0

    def __post_init__(self) -> None:
        if not (is_finite(self.rate_hz) and self.rate_hz > 0):
            raise ParameterError("rate_hz", self.rate_hz, "a finite number > 0 [Hz]")
        if not (is_finite(self.latency_s) and self.latency_s >= 0):
            raise ParameterError("latency_s", self.latency_s, "a finite number >= 0 [s]")
        if not (isinstance(self.markers, int) and self.markers >= 2):
            raise ParameterError("markers", self.markers, "an integer >= 2")
        if self.marker_fractions is not None:
            f = self.marker_fractions
            if len(f) != self.markers or not all(is_finite(v) and 0 <= v <= 1 for v in f):
                raise ParameterError("marker_fractions", f,
                                     f"{self.markers} numbers in [0, 1]")  # fmt: skip
            if len(set(f)) < 2:
                raise ParameterError("marker_fractions", f, "at least two distinct values")
        if not (is_finite(self.noise_m) and self.noise_m >= 0):
            raise ParameterError("noise_m", self.noise_m, "a finite number >= 0 [m]")
        if self.noise_law not in NOISE_LAWS:
            raise UnknownNameError("marker noise law", self.noise_law, NOISE_LAWS)
        if not (is_finite(self.dropout) and 0 <= self.dropout < 1):
            raise ParameterError("dropout", self.dropout, "in [0, 1)")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise ParameterError("seed", self.seed, "an integer >= 0")

    @property
    def fractions(self) -> np.ndarray:
        """The markers' fractions of the pole's length."""
        fractions = self.marker_fractions or marker_fractions(self.markers)
        return np.asarray(fractions, dtype=float)


def line_direction(points: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Unit direction of the least-squares line through ``points`` (N x 3), pivot to tip.

    The principal axis of the centred points; its sign makes the markers' projections grow
    with their fraction along the pole.
    """
    centred = points - points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    d = vt[0]
    if float(np.dot(centred @ d, fractions - fractions.mean())) < 0:
        d = -d
    return d


class FrameMaker:
    """What a capture system's markers say of the pole, in the hinges' terms (built once).

    The line through the markers (:func:`line_direction`) is the pole's direction; with the
    arm's joint reading at the frame's time it gives the two hinge angles, in the frame the
    hinges turn in. The simulated capture and a controller reading a real one share it.

    Args:
        model: The controller's Pinocchio model.
    """

    def __init__(self, model: pin.Model) -> None:
        self.model, self.data = model, model.createData()
        self._hinge = model.getJointId("pendulum_x")
        self._q = pin.neutral(model)

    def make(self, taken: float, points: np.ndarray, fractions: np.ndarray,
             q_arm: np.ndarray, arrives: float) -> Frame:  # fmt: skip
        """The frame of ``points`` (N x 3, at ``fractions`` of the pole) taken at ``taken``."""
        d = line_direction(points, fractions)
        self._q[: len(q_arm)] = q_arm
        pin.forwardKinematics(self.model, self.data, self._q)
        j = self._hinge
        rotation = (self.data.oMi[self.model.parents[j]] * self.model.jointPlacements[j]).rotation
        return Frame(taken, d, np.array(hinge_angles(rotation.T @ d)), arrives)


class MotionCapture:
    """Frames of the pole's markers from the simulation's truth (built once).

    Call :meth:`observe` at every loop step with the marker sites' true positions and the arm's
    joint reading; :meth:`deliver` returns the frames due by then
    (:class:`~pacro.estimation.Frame`: when taken, the measured direction, the hinge angles).

    Args:
        settings: The motion-capture system.
        model: The planner's Pinocchio model (for the frame the hinges turn in).
        dt: Loop period [s].
    """

    def __init__(self, settings: MocapSettings, model: pin.Model, dt: float) -> None:
        self.s, self.model, self.dt = settings, model, dt
        self._fractions = settings.fractions
        self._maker = FrameMaker(model)
        self._queue: deque = deque()
        self.frames_taken = self.frames_skipped = 0
        self.log: list[tuple[float, np.ndarray]] = []
        self.reset()

    def reset(self) -> None:
        """Start again at time 0 (the first frame is taken at t = 0)."""
        self._rng = np.random.default_rng(self.s.seed)
        self._next = 0  # index of the next frame to take
        self._prev: tuple | None = None
        self._queue.clear()
        self.frames_taken = self.frames_skipped = 0
        self.log = []  # (time taken [s], the visible markers as measured, N x 3 [m])

    def observe(self, t: float, markers: np.ndarray, q_arm: np.ndarray) -> None:
        """Take every frame due in the step that ended at loop time ``t``.

        ``markers`` are the marker sites' true positions (N x 3), ``q_arm`` the arm's reading.
        """
        period = 1.0 / self.s.rate_hz
        while self._next * period <= t + 1e-12:
            taken = self._next * period
            if self._prev is None or taken >= t - 1e-12:
                points, qa = markers, q_arm
            else:  # between the previous step and now: the truth and the arm's reading then
                t0, m0, qa0 = self._prev
                w = (taken - t0) / (t - t0)
                points, qa = m0 + w * (markers - m0), qa0 + w * (q_arm - qa0)
            frame = self._frame(taken, points, qa)
            self.frames_taken += 1
            if frame is None:
                self.frames_skipped += 1
            else:
                self._queue.append((frame.arrives, frame))
            self._next += 1
        self._prev = (t, np.array(markers, dtype=float), np.array(q_arm, dtype=float))

    def deliver(self, t: float) -> list[Frame]:
        """The frames delivered by time ``t``, oldest first."""
        out = []
        while self._queue and self._queue[0][0] <= t + 1e-12:
            out.append(self._queue.popleft()[1])
        return out

    def _frame(self, taken: float, points: np.ndarray, q_arm: np.ndarray) -> Frame | None:
        s, f = self.s, self._fractions
        if s.noise_m > 0:
            if s.noise_law == "gaussian":
                points = points + self._rng.normal(0.0, s.noise_m, points.shape)
            else:
                direction = self._rng.normal(size=points.shape)
                direction /= np.linalg.norm(direction, axis=1, keepdims=True)
                points = points + direction * self._rng.uniform(0.0, s.noise_m,
                                                                (len(f), 1))  # fmt: skip
        visible = np.ones(len(f), dtype=bool)
        if s.dropout > 0:
            visible = self._rng.random(len(f)) >= s.dropout
            if visible.sum() < 2 or len(set(f[visible])) < 2:
                return None
        self.log.append((taken, points[visible]))
        return self._maker.make(taken, points[visible], f[visible], q_arm, taken + s.latency_s)
