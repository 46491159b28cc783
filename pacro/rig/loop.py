"""The closed loop's plant side: MuJoCo at 500 Hz behind the rig's sensors and actuators.

:class:`ClosedLoop` is built once for a run and stepped: :meth:`ClosedLoop.reset` starts the
plant at rest and returns what the controller reads first; :meth:`ClosedLoop.step` applies
the controller's torques for one MuJoCo step (estimator compensation, actuator delay, scale
and bias, pushes) and returns what it reads next. What the controller reads is the sensing
chain's output (encoders, motion capture, estimator), MuJoCo's state only when the sensing is
exact. ``pacro run-*`` (:func:`pacro.control.simulate`) and the Gymnasium environment both
step this object, so they see the same plant.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:
    import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError
from ..runs.record import FALL_ANGLE_DEG, pendulum_angle_deg
from .actuator import Actuator
from .encoders import Sensor
from .pushes import Disturbances, push_schedule
from .sensing import EstimatedSensing
from .settings import PlantSettings, SensingSettings

log = logging.getLogger(__name__)


def _log_warning(message: str) -> None:
    log.warning("MuJoCo: %s", message.strip())


def route_mujoco_warnings() -> None:
    """Send MuJoCo's warnings to :mod:`logging` instead of stderr and ``./MUJOCO_LOG.TXT``.

    MuJoCo's default handler appends every warning (e.g. an unstable simulation) to a log file
    in the current directory; pacro flags instabilities in the run's record instead and writes
    no file it was not asked to write.
    """
    if mujoco.get_mju_user_warning() is not _log_warning:
        mujoco.set_mju_user_warning(_log_warning)


class ClosedLoop:
    """The plant and everything between it and the controller (built once; reset, step).

    After :meth:`reset` and after each :meth:`step`, :attr:`k` is the step of the current
    state, :attr:`x` MuJoCo's state then, :attr:`tip` and :attr:`pivot` its sites [m],
    :attr:`seen` what the controller read then, and
    :attr:`ended` tells whether the run is over (:attr:`fell`: a fall, an unstable simulation
    or non-finite torques, :attr:`unstable` the simulation's part of it, :attr:`reason`;
    :attr:`recorded` whether the current state is still part of the record).

    Args:
        mj_model: The plant (MuJoCo, 4 motors on the arm joints).
        steps: Steps of the run (nothing is measured after the last).
        plant: Torque scale and bias of the actuators (the model mismatch is in ``mj_model``).
        sensing: What the controller reads instead of the exact state.
        disturbances: Actuation delay and pushes.
        pin_model: The controller's model, needed by motion capture and the estimator.
        fall_angle_deg: Tilt that ends the run as a fall [deg].
    """

    def __init__(self, mj_model: mujoco.MjModel, steps: int, plant: PlantSettings | None = None,
                 sensing: SensingSettings | None = None,
                 disturbances: Disturbances | None = None, pin_model: pin.Model | None = None,
                 fall_angle_deg: float = FALL_ANGLE_DEG) -> None:  # fmt: skip
        if not (isinstance(steps, int) and steps >= 1):
            raise ParameterError("steps", steps, "an integer >= 1")
        if not (is_finite(fall_angle_deg) and 0 < fall_angle_deg <= 180):
            raise ParameterError("fall_angle_deg", fall_angle_deg, "in (0, 180]")
        route_mujoco_warnings()
        self.model, self.data = mj_model, mujoco.MjData(mj_model)
        self.steps, self.fall_angle_deg = steps, fall_angle_deg
        self.plant, self.sensing = plant or PlantSettings(), sensing or SensingSettings()
        self.disturbances = disturbances or Disturbances()
        self.dt = float(mj_model.opt.timestep)
        nq, nv, nu = mj_model.nq, mj_model.nv, mj_model.nu
        self.nq, self.nu = nq, nu
        self._tip = mj_model.site("pendulum_tip").id
        self._pivot = mj_model.site("pendulum_base").id
        estimated = self.sensing.resolved_estimator != "none"
        if estimated and pin_model is None:
            raise ParameterError("pin_model", None, "the planner's model (sensing estimates)")
        self.observer = EstimatedSensing(self.sensing, pin_model, nq, self.dt) \
            if estimated else None  # fmt: skip
        self._markers: list[int] = []
        if self.observer is not None:
            n = self.observer.mocap.s.markers
            try:
                self._markers = [mj_model.site(f"marker_{i}").id for i in range(n)]
            except KeyError as e:
                raise ParameterError("mj_model", "no marker sites",
                                     f"sites marker_0 .. marker_{n - 1} (ModelOptions.markers)"
                                     ) from e  # fmt: skip
        self.sensor = None if self.sensing.exact or estimated else Sensor(self.sensing, nq,
                                                                          self.dt)  # fmt: skip
        self.actuator = Actuator(self.plant, self.disturbances.delay_steps, nu)
        self._exact_actuation = self.actuator.exact and not self.actuator.delay
        self._pushes = push_schedule(mj_model, self.disturbances.pushes, steps)
        self._compensate = self.observer is not None and self.sensing.compensate_disturbance
        self.x = np.zeros(nq + nv)
        self.sent = np.zeros(nu)
        self.applied = np.zeros(nu)
        self.push_force = np.zeros(3)
        self.tip, self.pivot = np.zeros(3), np.zeros(3)  # as recorded: MuJoCo's sites then
        self.seen: np.ndarray | None = None
        self.k = 0
        self.ended, self.fell, self.unstable, self.recorded = False, False, False, True
        self.reason = ""

    @property
    def time(self) -> float:
        """Time of the current state [s]."""
        return self.k * self.dt

    def reset(self, q0: np.ndarray) -> np.ndarray | None:
        """Start at rest at ``q0``; what the controller reads at step 0 (``None``: ended)."""
        d = self.data
        mujoco.mj_resetData(self.model, d)
        d.qpos[:] = q0
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)
        self.k = 0
        self.ended, self.fell, self.unstable, self.recorded = False, False, False, True
        self.reason = ""
        self.x[: self.nq], self.x[self.nq :] = d.qpos, d.qvel
        if self.sensor is not None:
            self.sensor.reset(self.x)
        self.actuator.reset()
        if self.observer is not None:
            self.observer.reset(self.x, np.zeros(self.nu))
        return self._observe()

    def step(self, u: np.ndarray) -> np.ndarray | None:
        """Apply the controller's torques ``u`` for one step; what it reads next.

        Returns ``None`` once the run has ended (a fall, an unstable simulation, the last
        step); the reason is in :attr:`reason`.
        """
        if self.ended:
            raise ParameterError("step", self.k, "a loop that has not ended (reset it)")
        if not np.all(np.isfinite(u)):
            return self._end(f"controller returned non-finite torques at t = {self.time:.3f} s",
                             recorded=False)  # fmt: skip
        if self._compensate:  # cancel what the estimator says acts beside the command
            np.subtract(u, self.observer.filter.unmodelled_torque, out=self.sent)
        else:
            self.sent[:] = u
        u = self.sent
        applied = u if self._exact_actuation else self.actuator.apply(u)
        self.applied[:] = applied
        if self.observer is not None:
            self.observer.applied(self.actuator.commanded if not self._exact_actuation else u)
        d = self.data
        d.ctrl[:] = applied
        if self._pushes:
            self.push_force[:] = 0.0
            d.xfrc_applied[:] = 0.0
            for first, end, body, force, at_tip in self._pushes:
                if first <= self.k < end:
                    arm = (self.tip if at_tip else d.xipos[body]) - d.xipos[body]
                    d.xfrc_applied[body, :3] += force
                    d.xfrc_applied[body, 3:] += np.cross(arm, force)
                    self.push_force += force
        mujoco.mj_step(self.model, d)
        if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0:
            return self._end(f"simulation unstable at t = {self.time:.3f} s", recorded=True,
                             unstable=True)  # fmt: skip
        self.k += 1
        self.x[: self.nq], self.x[self.nq :] = d.qpos, d.qvel
        if self.k >= self.steps:
            self.ended = True
            return None
        return self._observe()

    def _end(self, reason: str, recorded: bool, unstable: bool = False) -> None:
        self.ended, self.fell, self.unstable = True, True, unstable
        self.reason, self.recorded = reason, recorded
        return None

    def _observe(self) -> np.ndarray | None:
        """Check the current state, then measure it as the controller reads it."""
        sites = self.data.site_xpos
        self.tip[:], self.pivot[:] = sites[self._tip], sites[self._pivot]
        if not np.all(np.isfinite(self.x)):
            return self._end(f"simulation unstable at t = {self.time:.3f} s", recorded=False,
                             unstable=True)  # fmt: skip
        angle = float(pendulum_angle_deg(self.pivot, self.tip)[0])
        if angle > self.fall_angle_deg:
            return self._end(f"pendulum fell ({angle:.1f} deg) at t = {self.time:.3f} s",
                             recorded=True)  # fmt: skip
        if self.observer is not None:
            # The markers see the pole where it is now: after mj_step the sites still hold
            # the kinematics of the previous step's positions.
            mujoco.mj_kinematics(self.model, self.data)
            self.seen = self.observer.measure(self.x, self.k, self.data.site_xpos[self._markers])
        else:
            self.seen = self.x if self.sensor is None else self.sensor.measure(self.x, self.k)
        return self.seen
