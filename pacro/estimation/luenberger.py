"""The lab's observer, for the comparison: an extended Luenberger observer on positions.

The state is predicted with the planner's model (semi-implicit Euler under the applied
torques) and corrected with constant gains on the position innovation of each reading:
``q += LP e``, ``v += LD e`` and, for the arm, ``d += LI e`` (a torque offset). As the lab's
(``src_cpp/state_observer/LuenbergObserver.cpp``) it is driven by the readings: each one
integrates the model from the previous reading's time to its own in ``substeps`` steps
(uneven: the joints every 2 ms, the frames at 120 Hz on arrival between them), then
corrects what it measured; what was not measured is not corrected (zero gain on ticks
without a frame). A late frame is applied when it arrives, as on the rig (``rig.md``: gains
LP 0.25, LD 25, LI 0 on the real robot).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError
from ._base import N_ARM, Estimator, EstimatorInputs, EstimatorStats, check_friction


@dataclass(frozen=True)
class LuenbergerSettings:
    """Gains of :class:`LuenbergerObserver` (per reading).

    Attributes:
        position_gain: LP [-].
        velocity_gain: LD, velocity correction per position error of a reading [1/s].
        integral_gain: LI, arm torque offset correction per position error [N m / rad].
        damping: Viscous friction the prediction models on each arm joint [N m s/rad].
        coulomb: Coulomb friction it models, ``coulomb x tanh(v / coulomb_velocity)`` [N m].
        coulomb_velocity: Joint speed of the smoothing [rad/s].
        substeps: Integration steps between two readings (the lab's 5) [-].
    """

    position_gain: float = 0.25  # [-]
    velocity_gain: float = 25.0  # [1/s]
    integral_gain: float = 0.0  # [N m / rad]
    damping: tuple[float, ...] = (0.0,) * N_ARM  # [N m s/rad]
    coulomb: tuple[float, ...] = (0.0,) * N_ARM  # [N m]
    coulomb_velocity: float = 0.3  # [rad/s]
    substeps: int = 5

    def __post_init__(self) -> None:
        check_friction(self.damping, self.coulomb, self.coulomb_velocity)
        if not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ParameterError("substeps", self.substeps, "an integer >= 1")
        for name in ("position_gain", "velocity_gain", "integral_gain"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")


class LuenbergerObserver(Estimator):
    """Model prediction + constant-gain correction, per reading (built once).

    Args:
        model: The planner's Pinocchio model.
        settings: Gains.
        dt: Loop period [s].
    """

    def __init__(self, model: pin.Model, settings: LuenbergerSettings | None = None,
                 dt: float = 0.002) -> None:  # fmt: skip
        if not (is_finite(dt) and dt > 0):
            raise ParameterError("dt", dt, "a finite number > 0 [s]")
        self.model, self.data, self.dt = model, model.createData(), float(dt)
        self.s = settings or LuenbergerSettings()
        n = model.nv
        self.n = n
        self.z = np.zeros(2 * n + N_ARM)
        self.u = np.zeros(N_ARM)
        self._tau = np.zeros(n)
        self._damping = np.asarray(self.s.damping, dtype=float)
        self._coulomb = np.asarray(self.s.coulomb, dtype=float)
        self._friction = bool(self._damping.any() or self._coulomb.any())
        self.t = 0.0
        self.stats = EstimatorStats()
        self.uneven = True

    def reset(self, x0: np.ndarray, t0: float = 0.0, u0: np.ndarray | None = None) -> None:
        """Start at ``x0`` at ``t0`` with torque ``u0``."""
        self.z[:] = 0.0
        self.z[: 2 * self.n] = x0
        self.u[:] = 0.0 if u0 is None else u0
        self.t = float(t0)
        self.stats = EstimatorStats()

    def apply(self, u: np.ndarray) -> None:
        """The arm torques acting from now [N m]."""
        self.u[:] = u

    def predict(self, t: float | None = None) -> None:
        """Integrate the model under the applied torque to time ``t`` (default: one ``dt``)."""
        end = self.t + self.dt if t is None else float(t)
        h = (end - self.t) / self.s.substeps
        if h <= 0.0:  # a reading at the estimate's own time
            return
        n, z = self.n, self.z
        q, v = z[:n], z[n : 2 * n]
        for _ in range(self.s.substeps):
            self._tau[:N_ARM] = self.u + z[2 * n :]
            if self._friction:  # the modelled friction: viscous + smoothed Coulomb
                va = v[:N_ARM]
                self._tau[:N_ARM] -= self._damping * va + self._coulomb * np.tanh(
                    va / self.s.coulomb_velocity)
            a = pin.aba(self.model, self.data, q, v, self._tau)
            v += h * a
            q += h * v
        self.t = end

    def _correct(self, y: np.ndarray, rows: slice, arm: bool) -> None:
        n, s, z = self.n, self.s, self.z
        e = y - z[rows]
        z[rows] += s.position_gain * e
        z[n + rows.start : n + rows.stop] += s.velocity_gain * e  # per reading, as the lab's
        if arm and s.integral_gain:
            z[2 * n :] += s.integral_gain * e

    def update_joints(self, q_arm: np.ndarray) -> bool:
        """Correct with the arm's encoder reading."""
        self._correct(np.asarray(q_arm, dtype=float), slice(0, N_ARM), True)
        self.stats.joint_updates += 1
        return True

    def update_frame(self, hinges: np.ndarray, t_taken: float) -> bool:
        """Correct with a frame's hinge angles when it arrives (its age is not used)."""
        self._correct(np.asarray(hinges, dtype=float), slice(N_ARM, self.n), False)
        self.stats.frame_updates += 1
        return True


def build_luenberger(inputs: EstimatorInputs) -> LuenbergerObserver:
    """The lab's observer, its gains, with the friction of ``inputs`` (the registry's builder)."""
    settings = LuenbergerSettings(damping=inputs.damping, coulomb=inputs.coulomb)
    return LuenbergerObserver(inputs.model, settings, dt=inputs.dt)
