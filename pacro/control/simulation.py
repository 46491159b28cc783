"""Closed loop: a controller's torques executed in MuJoCo at 500 Hz, like on the real robot."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import mujoco
    import pinocchio as pin

from ..exceptions import ParameterError
from ..rig import ClosedLoop, Disturbances, PlantSettings, SensingSettings
from ..runs.record import FALL_ANGLE_DEG, SimulationRecord, pendulum_angle_deg
from .controller import Controller


def simulate(mj_model: mujoco.MjModel, controller: Controller, q0: np.ndarray,
             targets: np.ndarray, steps: int, fall_angle_deg: float = FALL_ANGLE_DEG,
             plant: PlantSettings | None = None, sensing: SensingSettings | None = None,
             disturbances: Disturbances | None = None, pin_model: pin.Model | None = None,
             progress: Callable[[int, int], None] | None = None) -> SimulationRecord:  # fmt: skip
    """Run ``steps`` MuJoCo steps from rest at ``q0`` with the controller in the loop.

    The plant side is :class:`~pacro.rig.ClosedLoop` (sensing, actuation, pushes); this
    function steps it with the controller and records every step.

    Args:
        mj_model: The MuJoCo model (4 motors on the arm joints).
        controller: Called once per step with what the sensing chain reads.
        q0: Initial joint positions.
        targets: Tip target per step (for the record), at least ``steps`` rows.
        steps: Number of simulation steps.
        fall_angle_deg: Tilt that ends the run as a fall.
        plant: Torque scale and bias of the actuators (the model mismatch is in ``mj_model``).
        sensing: What the controller reads instead of the exact state.
        disturbances: Actuation delay and pushes.
        pin_model: The planner's model, needed by motion capture and the estimator.
        progress: Called as ``progress(done, steps)`` every 50 steps and at the end.

    Returns:
        The record, truncated at the step where the pendulum fell or the state became
        non-finite (``fell`` is then true).
    """
    if steps < 1 or targets.shape[0] < steps:
        raise ParameterError("steps", steps, f"in [1, {targets.shape[0]}]")
    loop = ClosedLoop(mj_model, steps, plant, sensing, disturbances, pin_model, fall_angle_deg)
    nq, nv, nu = mj_model.nq, mj_model.nv, mj_model.nu
    t = np.arange(steps) * mj_model.opt.timestep
    q, v = np.zeros((steps, nq)), np.zeros((steps, nv))
    tau, tau_applied = np.zeros((steps, nu)), np.zeros((steps, nu))
    tip, pivot = np.zeros((steps, 3)), np.zeros((steps, 3))
    push_force = np.zeros((steps, 3))
    observer = loop.observer
    estimate = np.zeros((steps, nq + nv)) if observer is not None else None
    # An estimated rotor inertia goes into the model of a controller that solves online (one
    # with offline gains keeps them: the LQR).
    armature = observer.filter.armature if observer is not None else np.zeros(0)
    adapt = getattr(controller, "adapt_inertia", None) if armature.size else None
    seen = loop.reset(q0)
    controller.reset(loop.x.copy())
    n = steps
    for k in range(steps):
        q[k], v[k] = loop.x[:nq], loop.x[nq:]
        tip[k], pivot[k] = loop.tip, loop.pivot
        if seen is None:  # ended on this state: a fall keeps its row, an unstable state not
            n = k + 1 if loop.recorded else k
            break
        if estimate is not None:
            estimate[k] = seen
        if adapt is not None:
            adapt(armature)
        u = controller.step(seen, float(t[k]))
        seen = loop.step(u)
        if loop.ended and loop.fell and loop.k == k:  # ended during this step
            if loop.recorded:
                tau[k], tau_applied[k], push_force[k] = loop.sent, loop.applied, loop.push_force
            n = k + 1 if loop.recorded else k
            break
        tau[k], tau_applied[k], push_force[k] = loop.sent, loop.applied, loop.push_force
        if progress is not None and (k + 1) % 50 == 0:
            progress(k + 1, steps)
    if progress is not None:
        progress(steps, steps)
    sl = slice(0, n)
    return SimulationRecord(t[sl], q[sl], v[sl], tau[sl], tip[sl], pivot[sl],
                            targets[:steps][sl].copy(), pendulum_angle_deg(pivot[sl], tip[sl])
                            if n else np.zeros(0), loop.fell, loop.reason, tau_applied[sl],
                            push_force[sl], None if estimate is None else estimate[sl],
                            tuple(observer.times) if observer is not None else (),
                            tuple(observer.mocap.log) if observer is not None else ()
                            )  # fmt: skip
