"""What the controller reads on the rig: joint encoders and motion capture through an estimator.

:class:`EstimatedSensing` is the loop's sensor when the pendulum comes from motion capture or
an estimator is asked for: the arm's encoders (noise, quantisation) every step, the pole's
markers at their own rate and latency (:mod:`pacro.rig.mocap`), fused by the
estimator of :data:`~pacro.estimation.ESTIMATORS` with the torques the actuators were commanded.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
import pinocchio as pin

from ..estimation import EstimatorInputs, make_estimator
from ..models import N_ARM
from ..models.options import friction_params
from .encoders import Sensor
from .mocap import MotionCapture
from .settings import SensingSettings

FRAME_BIAS = 0.01
"""The frames' direction bias the EKF learns by default [rad]: its own tuning, from what a
capture of a real pole gets wrong (markers a few millimetres off their sites over a spread of
~0.2 m, a base a degree off level), not from any plant."""

ARMATURE = 0.2
"""The rotor inertia beyond the model's the EKF learns by default, per arm joint [kg m^2]: its
own tuning, the size of what a model can lack (the lab's WAM was identified at 0.06-0.41 kg m^2,
a nominal model has none), not from any plant. A controller that solves online takes the
estimate into its model."""

JOINT_NOISE_FLOOR = 5e-5
"""The filter's joint noise when the readings have none [rad]: the one-step prediction of an
exact reading is not exact (the plant is MuJoCo, not the planner's model)."""


def frame_angle_noise(sensing: SensingSettings, pole_length: float) -> float:
    """Standard deviation of a hinge angle from one frame's line fit [rad] (an estimate).

    A marker's per-axis noise (S / 3 for the lab's law: a random direction times U[0, S];
    S for Gaussian) over the lever of the markers' spread along the pole, averaged over the
    markers; at least 1e-4 rad so a noiseless capture still leaves the filter some doubt.
    """
    m = sensing.mocap()
    per_axis = m.noise_m / 3.0 if m.noise_law == "uniform-direction" else m.noise_m
    spread = float(np.std(m.fractions)) * pole_length
    return max(1e-4, per_axis / (spread * math.sqrt(m.markers)))


def estimator_inputs(sensing: SensingSettings, model: pin.Model, dt: float, pole_length: float,
                     **friction: tuple[float, ...]) -> EstimatorInputs:  # fmt: skip
    """What the estimator is built from: the controller's model and the estimator's tuning.

    The noise levels are ``estimator_joint_noise`` and ``estimator_marker_noise`` where set
    (the rig preset sets them), else the sensors' own.
    """
    joint = sensing.joint_noise if sensing.estimator_joint_noise is None else \
        sensing.estimator_joint_noise  # fmt: skip
    marker = sensing.marker_noise if sensing.estimator_marker_noise is None else \
        sensing.estimator_marker_noise  # fmt: skip
    tuned = replace(sensing, marker_noise=marker)
    return EstimatorInputs(model, dt, joint_noise=max(joint, JOINT_NOISE_FLOOR),
                           frame_noise=frame_angle_noise(tuned, pole_length),
                           disturbance_rate=sensing.estimator_disturbance_rate,
                           frame_bias=FRAME_BIAS if sensing.estimator_frame_bias is None
                           else sensing.estimator_frame_bias,
                           armature=ARMATURE if sensing.estimator_armature is None
                           else sensing.estimator_armature, **friction)  # fmt: skip


class EstimatedSensing:
    """Encoders + motion capture + EKF (built once; :meth:`reset`, :meth:`measure`).

    Args:
        sensing: The sensors (markers, rates, noise) and the estimator.
        model: The planner's Pinocchio model (the filter's and the capture's).
        nq: Joints of the plant.
        dt: Loop period [s].
    """

    def __init__(self, sensing: SensingSettings, model: pin.Model, nq: int, dt: float) -> None:
        self.s, self.dt = sensing, dt
        joints_only = replace(sensing, pendulum_rate_hz=None, pendulum_latency_s=0.0,
                              velocity_filter_hz=None, markers=None)  # fmt: skip
        self.encoders = Sensor(joints_only, nq, dt)
        data = model.createData()
        pin.framesForwardKinematics(model, data, pin.neutral(model))
        hinge = model.getJointId("pendulum_x")
        pole = float(np.linalg.norm(data.oMf[model.getFrameId("pendulum_tip")].translation
                                    - data.oMi[hinge].translation))  # fmt: skip
        self.mocap = MotionCapture(sensing.mocap(), model, dt)
        friction = {}
        if sensing.estimator_friction not in (None, "none"):
            jp = friction_params(sensing.estimator_friction)
            friction = {"damping": jp.damping, "coulomb": jp.coulomb}
        self.filter = make_estimator(sensing.resolved_estimator, estimator_inputs(
            sensing, model, dt, pole, **friction))  # fmt: skip
        self._out = np.zeros(2 * nq)
        self.times: list[float] = []

    def reset(self, x0: np.ndarray, u0: np.ndarray) -> None:
        """Start at the known initial state (at rest), torque ``u0`` acting."""
        self.times: list[float] = []
        self.encoders.reset(x0)
        self.mocap.reset()
        self.filter.reset(x0, 0.0, u0)

    def measure(self, x: np.ndarray, k: int, markers: np.ndarray) -> np.ndarray:
        """The estimated state at step ``k`` from this step's readings (array reused).

        The wall time of the estimator's work (not the simulated sensors') is appended to
        :attr:`times`.
        """
        t = k * self.dt
        q_arm = self.encoders.measure(x, k)[:N_ARM]
        f = self.filter
        self.mocap.observe(t, markers, q_arm)
        frames = self.mocap.deliver(t)
        start = time.perf_counter()
        if f.uneven:  # each reading at its own time: the frames on arrival, then the joints
            for frame in frames:
                f.predict(min(frame.arrives, t))
                f.update_capture(frame)
            if k:
                f.predict(t)
                f.update_joints(q_arm)
        else:
            if k:
                f.predict()
                f.update_joints(q_arm)
            for frame in frames:
                f.update_capture(frame)
        self._out[:] = f.state
        self.times.append(time.perf_counter() - start)
        return self._out

    def applied(self, u: np.ndarray) -> None:
        """The torques commanded to act from now (what the rig's controller knows)."""
        self.filter.apply(u)
