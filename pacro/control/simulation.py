"""Closed loop: a controller's torques executed in MuJoCo at 500 Hz, like on the real robot."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import mujoco
import numpy as np

if TYPE_CHECKING:
    import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError
from .observer import EstimatedSensing
from .plant import Actuator, Disturbances, PlantSettings, Push, SensingSettings, Sensor

log = logging.getLogger(__name__)

FALL_ANGLE_DEG = 45.0
"""Tilt [deg] beyond which the pendulum counts as fallen (the report: a mean error above 10 deg
already means a crash; 45 deg is far outside anything a balancing controller recovers from)."""


class Controller(Protocol):
    """What the runner needs of a controller."""

    def reset(self, x0: np.ndarray) -> None:  # noqa: D102
        ...

    def step(self, x: np.ndarray, t: float) -> np.ndarray:  # noqa: D102
        ...


@dataclass(frozen=True)
class SimulationRecord:
    """Everything recorded in a closed-loop run, one row per MuJoCo step.

    Attributes:
        t: Time at the start of each step [s].
        q: Joint positions [rad].
        v: Joint velocities [rad/s].
        tau: Arm torques applied during each step [N m].
        tip: Tip position [m].
        pivot: Pendulum pivot position [m].
        tip_target: Target tip position [m].
        angle_deg: Angle of the vector pivot -> tip with world z [deg].
        fell: Whether the run stopped on a fall or an instability.
        reason: Why it stopped early ("" if it completed).
        tau_applied: Torques MuJoCo applied (after delay, scale and bias) [N m].
        push_force: External force of the pushes at each step, world frame [N].
        estimate: The state the controller read at each step when an estimator ran (q, v),
            else ``None``.
        estimator_times: Wall time of the estimator's work at each step [s] (empty without).
        mocap_frames: Motion capture's frames as ``(time taken [s], measured markers N x 3
            [m])`` (empty without markers).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    tip: np.ndarray
    pivot: np.ndarray
    tip_target: np.ndarray
    angle_deg: np.ndarray
    fell: bool
    reason: str
    tau_applied: np.ndarray | None = None
    push_force: np.ndarray | None = None
    estimate: np.ndarray | None = None
    estimator_times: tuple[float, ...] = ()
    mocap_frames: tuple = ()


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


def pendulum_angle_deg(pivot: np.ndarray, tip: np.ndarray) -> np.ndarray:
    """Angle [deg] between the vector pivot -> tip and world z, row by row."""
    d = np.atleast_2d(tip) - np.atleast_2d(pivot)
    # atan2 keeps full precision near vertical, where arccos(cos) rounds tilts < 1e-8 to 0.
    return np.degrees(np.arctan2(np.hypot(d[:, 0], d[:, 1]), d[:, 2]))


def _push_schedule(mj_model: mujoco.MjModel, pushes: tuple[Push, ...], steps: int
                   ) -> list[tuple[int, int, int, np.ndarray, bool]]:  # fmt: skip
    """(first step, end step, body id, force [N], at the tip) per push; sum F dt = impulse."""
    dt = float(mj_model.opt.timestep)
    out = []
    for p in pushes:
        first = int(round(p.time / dt))
        n = max(1, int(round(p.duration / dt)))
        body = mj_model.body("pendulum" if p.body == "tip" else "forearm_link").id
        out.append((first, min(first + n, steps), body, p.impulse / (n * dt) * p.direction,
                    p.body == "tip"))  # fmt: skip
    return out


def simulate(mj_model: mujoco.MjModel, controller: Controller, q0: np.ndarray,
             targets: np.ndarray, steps: int, fall_angle_deg: float = FALL_ANGLE_DEG,
             plant: PlantSettings | None = None, sensing: SensingSettings | None = None,
             disturbances: Disturbances | None = None,
             pin_model: pin.Model | None = None) -> SimulationRecord:  # fmt: skip
    """Run ``steps`` MuJoCo steps from rest at ``q0`` with the controller in the loop.

    Args:
        mj_model: The MuJoCo model (4 motors on the arm joints).
        controller: Called once per step with the state MuJoCo reports.
        q0: Initial joint positions.
        targets: Tip target per step (for the record), at least ``steps`` rows.
        steps: Number of simulation steps.
        fall_angle_deg: Tilt that ends the run as a fall.
        plant: Torque scale and bias of the actuators (the model mismatch is in ``mj_model``).
        sensing: What the controller reads instead of the exact state.
        disturbances: Actuation delay and pushes.
        pin_model: The planner's model, needed by motion capture and the estimator.

    Returns:
        The record, truncated at the step where the pendulum fell or the state became
        non-finite (``fell`` is then true).
    """
    if steps < 1 or targets.shape[0] < steps:
        raise ParameterError("steps", steps, f"in [1, {targets.shape[0]}]")
    if not (is_finite(fall_angle_deg) and 0 < fall_angle_deg <= 180):
        raise ParameterError("fall_angle_deg", fall_angle_deg, "in (0, 180]")
    route_mujoco_warnings()
    data = mujoco.MjData(mj_model)
    data.qpos[:] = q0
    data.qvel[:] = 0.0
    mujoco.mj_forward(mj_model, data)
    nq, nv, nu = mj_model.nq, mj_model.nv, mj_model.nu
    tip_site = mj_model.site("pendulum_tip").id
    pivot_site = mj_model.site("pendulum_base").id
    t = np.arange(steps) * mj_model.opt.timestep
    q, v = np.zeros((steps, nq)), np.zeros((steps, nv))
    tau = np.zeros((steps, nu))
    tip, pivot = np.zeros((steps, 3)), np.zeros((steps, 3))
    x = np.zeros(nq + nv)
    plant, sensing = plant or PlantSettings(), sensing or SensingSettings()
    disturbances = disturbances or Disturbances()
    dt = float(mj_model.opt.timestep)
    estimated = sensing.resolved_estimator != "none"
    if estimated and pin_model is None:
        raise ParameterError("pin_model", None, "the planner's model (sensing estimates)")
    observer = EstimatedSensing(sensing, pin_model, nq, dt) if estimated else None
    marker_sites = []
    if observer is not None:
        n = observer.mocap.s.markers
        try:
            marker_sites = [mj_model.site(f"marker_{i}").id for i in range(n)]
        except KeyError as e:
            raise ParameterError("mj_model", "no marker sites",
                                 f"sites marker_0 .. marker_{n - 1} (ModelOptions.markers)"
                                 ) from e  # fmt: skip
    sensor = None if sensing.exact or estimated else Sensor(sensing, nq, dt)
    actuator = Actuator(plant, disturbances.delay_steps, nu)
    exact_actuation = actuator.exact and not actuator.delay
    pushes = _push_schedule(mj_model, disturbances.pushes, steps)
    tau_applied = np.zeros((steps, nu))
    estimate = np.zeros((steps, nq + nv)) if observer is not None else None
    push_force = np.zeros((steps, 3))
    x0 = np.concatenate([data.qpos, data.qvel])
    if sensor is not None:
        sensor.reset(x0)
    controller.reset(x0)
    if observer is not None:
        observer.reset(x0, np.zeros(nu))
    compensate = observer is not None and sensing.compensate_disturbance
    sent = np.zeros(nu)
    fell, reason, n = False, "", steps
    for k in range(steps):
        x[:nq], x[nq:] = data.qpos, data.qvel
        q[k], v[k] = data.qpos, data.qvel
        tip[k], pivot[k] = data.site_xpos[tip_site], data.site_xpos[pivot_site]
        angle = float(pendulum_angle_deg(pivot[k], tip[k])[0])
        if not np.all(np.isfinite(x)):
            fell, reason, n = True, f"simulation unstable at t = {t[k]:.3f} s", k
            break
        if angle > fall_angle_deg:
            fell, reason, n = True, f"pendulum fell ({angle:.1f} deg) at t = {t[k]:.3f} s", k + 1
            break
        if observer is not None:
            # The markers see the pole where it is now: after mj_step the sites still hold
            # the kinematics of the previous step's positions.
            mujoco.mj_kinematics(mj_model, data)
            seen = observer.measure(x, k, data.site_xpos[marker_sites])
            estimate[k] = seen
        else:
            seen = x if sensor is None else sensor.measure(x, k)
        u = controller.step(seen, float(t[k]))
        if not np.all(np.isfinite(u)):
            fell, reason, n = True, f"controller returned non-finite torques at t = {t[k]:.3f} s", k
            break
        if compensate:  # cancel what the estimator says acts beside the command (friction, bias)
            np.subtract(u, observer.filter.unmodelled_torque, out=sent)
            u = sent
        tau[k] = u
        applied = u if exact_actuation else actuator.apply(u)
        tau_applied[k] = applied
        if observer is not None:
            observer.applied(actuator.commanded if not exact_actuation else u)
        data.ctrl[:] = applied
        if pushes:
            data.xfrc_applied[:] = 0.0
            for first, end, body, force, at_tip in pushes:
                if first <= k < end:
                    arm = (tip[k] if at_tip else data.xipos[body]) - data.xipos[body]
                    data.xfrc_applied[body, :3] += force
                    data.xfrc_applied[body, 3:] += np.cross(arm, force)
                    push_force[k] += force
        mujoco.mj_step(mj_model, data)
        if data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0:
            fell, reason, n = True, f"simulation unstable at t = {t[k]:.3f} s", k + 1
            break
    sl = slice(0, n)
    return SimulationRecord(t[sl], q[sl], v[sl], tau[sl], tip[sl], pivot[sl],
                            targets[:steps][sl].copy(), pendulum_angle_deg(pivot[sl], tip[sl])
                            if n else np.zeros(0), fell, reason, tau_applied[sl],
                            push_force[sl], None if estimate is None else estimate[sl],
                            tuple(observer.times) if observer is not None else (),
                            tuple(observer.mocap.log) if observer is not None else ()
                            )  # fmt: skip
