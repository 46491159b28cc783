"""Extended Kalman filter on the full state of arm and pendulum, with a torque disturbance.

State ``z = (q, v, d)``: the six joint positions and velocities of the planner's Pinocchio
model (four arm joints, two passive hinges) and a slowly varying torque disturbance ``d`` on
each arm joint (unmodelled friction, a torque bias), a random walk. The prediction is the
model's semi-implicit Euler step (MuJoCo's ``Euler``) under the torques actually applied plus
``d``, linearised with Pinocchio's analytical ABA derivatives. Joint readings update it at
every step; a motion-capture frame updates it at the instant it was taken, however late it
arrives: the filter returns to its stored estimate of that instant and re-propagates, with the
torques and joint readings of the steps since, to now. A frame is best given as the pole's
measured direction in the world (:meth:`ExtendedKalmanFilter.update_direction`): its model
is a function of the whole estimated configuration, so the arm's encoder noise, which enters
hinge angles computed from a single joint reading, is filtered too. An innovation outside the
chi-square gate is rejected and counted.

With ``frame_bias`` > 0 the state also carries ``b``, a constant offset of the measured pole
direction along the world x and y axes (markers glued off their sites, a base that is not
level: the capture's pole is not the model's). A biased frame alone cannot tell it from a
tilt, but the dynamics can: a pole held tilted would fall, so a tilt that persists while the
arm holds still is learned as bias, and the controller balances the pole itself, not its
image.

With ``armature`` > 0 it also carries ``A``, the rotor inertia of each arm joint beyond the
model's, a slow random walk: the prediction is ``(M + A) ddq = tau``, so an arm that
accelerates less than the model says for the torques it was given shows its inertia. The
estimate (:attr:`ExtendedKalmanFilter.armature`) goes into the model of a controller that
solves online; one that keeps its offline gains (the LQR) gains from the better estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.stats import chi2

from .._numbers import is_finite
from ..exceptions import ParameterError
from ._base import N_ARM, Estimator, EstimatorInputs, EstimatorStats, Frame, check_friction

MAX_REJECTED_IN_A_ROW = 3
"""Readings of one kind rejected in a row before the next is accepted whatever its innovation
(the filter, not the sensor, is then wrong)."""


@dataclass(frozen=True)
class EkfSettings:
    """Noise model and limits of :class:`ExtendedKalmanFilter`.

    Attributes:
        joint_noise: Standard deviation of an arm encoder reading [rad].
        pendulum_noise: Standard deviation of a frame's pole direction (or of a hinge angle),
            per axis across the pole [rad].
        arm_acceleration_noise: Unmodelled arm joint acceleration (process noise) [rad/s^2].
        pendulum_acceleration_noise: Unmodelled hinge acceleration (process noise) [rad/s^2].
        disturbance_rate: Random-walk intensity of the torque disturbance [N m / s^0.5]
            (0: no disturbance state is estimated beyond its initial value).
        initial_disturbance: Standard deviation of the disturbance at reset [N m].
        initial_position: Standard deviation of the positions at reset [rad].
        initial_velocity: Standard deviation of the velocities at reset [rad/s].
        gate_probability: Innovations beyond this chi-square quantile are rejected [-].
        history: How far back a late frame may be applied [s].
        damping: Viscous friction the filter models on each arm joint [N m s/rad].
        coulomb: Coulomb friction the filter models on each arm joint, smoothed as
            ``coulomb x tanh(v / coulomb_velocity)`` [N m].
        coulomb_velocity: Joint speed of the smoothing [rad/s] (gentle: a compensation of a
            steep Coulomb model chatters at rest, as the lab found on the rig).
        frame_bias: Standard deviation of the frames' direction bias at reset, per world
            axis x and y [rad] (0: no bias is estimated).
        frame_bias_rate: Random-walk intensity of that bias [rad / s^0.5].
        armature: Standard deviation at reset of the rotor inertia the arm joints have beyond
            the model's [kg m^2] (0: none is estimated).
        armature_rate: Random-walk intensity of that inertia [kg m^2 / s^0.5].
    """

    joint_noise: float = 5e-4  # [rad]
    pendulum_noise: float = 2e-3  # [rad]
    arm_acceleration_noise: float = 0.05  # [rad/s^2]
    pendulum_acceleration_noise: float = 0.1  # [rad/s^2]
    disturbance_rate: float = 1.0  # [N m / s^0.5]
    initial_disturbance: float = 1.0  # [N m]
    initial_position: float = 1e-3  # [rad]
    initial_velocity: float = 1e-2  # [rad/s]
    gate_probability: float = 0.9999  # [-]
    history: float = 0.05  # [s]
    damping: tuple[float, ...] = (0.0,) * N_ARM  # [N m s/rad]
    coulomb: tuple[float, ...] = (0.0,) * N_ARM  # [N m]
    coulomb_velocity: float = 0.3  # [rad/s]
    frame_bias: float = 0.0  # [rad]
    frame_bias_rate: float = 1e-4  # [rad / s^0.5]
    armature: float = 0.0  # [kg m^2]
    armature_rate: float = 1e-3  # [kg m^2 / s^0.5]

    def __post_init__(self) -> None:
        check_friction(self.damping, self.coulomb, self.coulomb_velocity)
        for name in ("joint_noise", "pendulum_noise", "initial_position", "initial_velocity",
                     "history"):  # fmt: skip
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        for name in ("arm_acceleration_noise", "pendulum_acceleration_noise",
                     "disturbance_rate", "initial_disturbance", "frame_bias",
                     "frame_bias_rate", "armature", "armature_rate"):  # fmt: skip
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")
        if not (is_finite(self.gate_probability) and 0 < self.gate_probability < 1):
            raise ParameterError("gate_probability", self.gate_probability, "in (0, 1)")


class ExtendedKalmanFilter(Estimator):
    """EKF of the arm and pendulum state (built once; :meth:`reset`, then predict / update).

    Time advances in steps of ``dt`` (the loop's period); readings arrive at step instants,
    frames at any instant up to :attr:`EkfSettings.history` in the past.

    Args:
        model: The planner's Pinocchio model (six revolute joints: arm then hinges).
        settings: Noise model.
        dt: Loop period [s].
    """

    def __init__(self, model: pin.Model, settings: EkfSettings | None = None,
                 dt: float = 0.002) -> None:  # fmt: skip
        if model.nq != model.nv or model.nv != N_ARM + 2:
            raise ParameterError("model", f"nq={model.nq}, nv={model.nv}",
                                 "4 arm joints and 2 hinges, all revolute")  # fmt: skip
        if not (is_finite(dt) and dt > 0):
            raise ParameterError("dt", dt, "a finite number > 0 [s]")
        self.s = settings or EkfSettings()
        self._na = N_ARM if self.s.armature > 0 else 0  # the estimated rotor inertias
        # Its own copy when it changes the rotor inertia (the planner keeps its model).
        self.model = pin.Model(model) if self._na else model
        self.data = self.model.createData()
        self._armature0 = np.array(model.armature[:N_ARM])
        self.dt = float(dt)
        n = model.nv
        self._nb = 2 if self.s.frame_bias > 0 else 0  # the frame bias's components
        self.n, self.nz = n, 2 * n + N_ARM + self._nb + self._na
        self._q, self._v, self._d = slice(0, n), slice(n, 2 * n), slice(2 * n, 2 * n + N_ARM)
        self._b = slice(2 * n + N_ARM, 2 * n + N_ARM + self._nb)
        self._a = slice(2 * n + N_ARM + self._nb, self.nz)
        self._arm = np.zeros(N_ARM)
        self._dda = np.zeros(N_ARM)  # -h ddq of the arm joints, for d ddq / d A
        self._a_low = -self._armature0  # the joints' rotor inertia stays >= 0
        self._a_high = np.zeros(N_ARM)  # set at reset: each joint's own inertia there
        self._tau = np.zeros(n)
        self._F = np.eye(self.nz)  # the identity blocks stay; the dynamic ones are rewritten
        F = self._F
        d = self._d
        self._blocks = (F[n : 2 * n, :n], F[n : 2 * n, n : 2 * n], F[n : 2 * n, d],
                        F[:n, :n], F[:n, n : 2 * n], F[:n, d])  # fmt: skip
        self._tmp = np.zeros((self.nz, self.nz))
        s = self.s
        # Process noise per unit time (random walk of d) and per unit time^2 (accelerations).
        self._q_rate = np.concatenate([np.zeros(2 * n), np.full(N_ARM, s.disturbance_rate**2),
                                       np.full(self._nb, s.frame_bias_rate**2),
                                       np.full(self._na, s.armature_rate**2)])  # fmt: skip
        self._q_accel = np.concatenate([np.zeros(n), np.full(N_ARM, s.arm_acceleration_noise**2),
                                        np.full(2, s.pendulum_acceleration_noise**2),
                                        np.zeros(N_ARM + self._nb + self._na)])  # fmt: skip
        self._q_step = self._q_rate * self.dt + self._q_accel * self.dt**2
        self._damping = np.asarray(s.damping, dtype=float)
        self._coulomb = np.asarray(s.coulomb, dtype=float)
        self._friction = bool(self._damping.any() or self._coulomb.any())
        self._slope = np.zeros(N_ARM)
        self._comp = np.zeros(N_ARM)
        self._pht = {m: np.zeros((self.nz, m)) for m in (2, N_ARM)}
        self._streak = {2: 0, N_ARM: 0}
        self._joints, self._hinges = slice(0, N_ARM), slice(N_ARM, n)
        # The pole's direction: pivot (the first hinge's origin) to tip, in the world.
        self._kin = model.createData()
        self._pivot = model.getJointId("pendulum_x")
        self._tip = model.getFrameId("pendulum_tip")
        if self._pivot >= model.njoints or self._tip >= model.nframes:
            raise ParameterError("model", "no pendulum_x joint or pendulum_tip frame",
                                 "the planner's model of arm and pendulum")  # fmt: skip
        self._H = np.zeros((2, self.nz))
        self._R_joint = self.s.joint_noise**2 * np.eye(N_ARM)
        self._R_frame = self.s.pendulum_noise**2 * np.eye(2)
        self._gate = {m: float(chi2.ppf(self.s.gate_probability, m)) for m in (2, N_ARM)}
        # Ring buffer of the posteriors at the last steps (for late frames).
        self._cap = max(2, int(math.ceil(self.s.history / self.dt)) + 2)
        self._hz = np.zeros((self._cap, self.nz))
        self._hp = np.zeros((self._cap, self.nz, self.nz))
        # Per step: the linearisation of its full step (point, Jacobian, predicted mean), so a
        # replay re-propagates a corrected estimate without re-evaluating the dynamics.
        self._hlin = np.zeros((self._cap, self.nz))
        self._hF = np.zeros((self._cap, self.nz, self.nz))
        self._hprior = np.zeros((self._cap, self.nz))
        self._dz = np.zeros(self.nz)
        self._hu = np.zeros((self._cap, N_ARM))
        self._hy = np.zeros((self._cap, N_ARM))
        self._has_y = np.zeros(self._cap, dtype=bool)
        self._ht = np.zeros(self._cap)
        self.z = np.zeros(self.nz)
        self.P = np.eye(self.nz)
        self.u = np.zeros(N_ARM)
        self.t = self._t0 = 0.0
        self._k = 0  # steps since reset (the ring index is k % cap)
        self.stats = EstimatorStats()

    # -- public API ---------------------------------------------------------------------------
    def reset(self, x0: np.ndarray, t0: float = 0.0, u0: np.ndarray | None = None) -> None:
        """Start at state ``x0 = (q, v)`` at time ``t0`` [s], torque ``u0`` acting from then."""
        s, n = self.s, self.n
        self.z[:] = 0.0
        self.z[: 2 * n] = x0
        std = np.concatenate([np.full(n, s.initial_position), np.full(n, s.initial_velocity),
                              np.full(N_ARM, max(s.initial_disturbance, 1e-9)),
                              np.full(self._nb, s.frame_bias),
                              np.full(self._na, s.armature)])  # fmt: skip
        self.P[:] = np.diag(std**2)
        self.u[:] = 0.0 if u0 is None else u0
        if self._na:  # no more than each joint's own inertia here: beyond it is implausible
            self.model.armature[:N_ARM] = self._armature0
            M = pin.crba(self.model, self.data, self.z[self._q])
            self._a_high[:] = np.diag(M)[:N_ARM]
        self.t = self._t0 = float(t0)
        self._k = 0
        self.stats = EstimatorStats()
        self._streak = {2: 0, N_ARM: 0}
        self._store()

    def apply(self, u: np.ndarray) -> None:
        """The arm torques acting from the current time until the next step [N m]."""
        self.u[:] = u
        self._hu[self._k % self._cap] = u

    def predict(self, t: float | None = None) -> None:
        """Advance one step of ``dt`` under the applied torque (fixed steps: ``t`` unused)."""
        i = self._k % self._cap
        self._hlin[i] = self.z
        self._propagate(self.dt, self.u)
        self._hF[i], self._hprior[i] = self._F, self.z
        self._k += 1
        self.t = self._t0 + self._k * self.dt  # no drift from summing dt
        self._store()

    def update_joints(self, q_arm: np.ndarray) -> bool:
        """Apply the arm's encoder reading taken now; False if the gate rejected it."""
        ok = self._update(np.asarray(q_arm, dtype=float), self._joints, self._R_joint, N_ARM)
        i = self._k % self._cap
        self._hy[i], self._has_y[i] = q_arm, True
        self._hz[i], self._hp[i] = self.z, self.P
        self.stats.joint_updates += ok
        return ok

    def update_frame(self, hinges: np.ndarray, t_taken: float) -> bool:
        """Apply a frame's two hinge angles [rad] taken at ``t_taken`` [s].

        A frame from the past is applied at its own instant and the estimate re-propagated to
        now. Returns False if it was rejected by the gate or is older than the history.
        """
        return self._late(t_taken, np.asarray(hinges, dtype=float), direction=False)

    def update_direction(self, direction: np.ndarray, t_taken: float) -> bool:
        """Apply a frame's measured pole direction (a unit vector in the world) of ``t_taken``.

        As :meth:`update_frame`, with the direction's model: pivot to tip of the estimated
        configuration, compared across the pole (two components, valid at any tilt).
        """
        return self._late(t_taken, np.asarray(direction, dtype=float), direction=True)

    @property
    def covariance(self) -> np.ndarray:
        """Covariance of the estimate ``z`` (a view)."""
        return self.P

    @property
    def frame_bias(self) -> np.ndarray:
        """The estimated bias of the frames' pole direction along world x and y [rad].

        A view; empty unless :attr:`EkfSettings.frame_bias` > 0.
        """
        return self.z[self._b]

    @property
    def armature(self) -> np.ndarray:
        """The estimated rotor inertia of the arm joints beyond the model's [kg m^2].

        A view; empty unless :attr:`EkfSettings.armature` > 0. The updates keep it within
        ``[-A0, diag M(q0)]`` (no joint below no inertia).
        """
        return self.z[self._a]

    @property
    def unmodelled_torque(self) -> np.ndarray:
        """What acts on the arm joints beside the command, by the model: ``d - friction(v)``.

        The estimated rotor inertia is not in it: it enters the model of a controller that
        solves online (:attr:`armature`), not the command.
        """
        v = self.z[self.n : self.n + N_ARM]
        np.multiply(self._damping, v, out=self._comp)
        self._comp += self._coulomb * np.tanh(v / self.s.coulomb_velocity)
        np.subtract(self.z[self._d], self._comp, out=self._comp)
        return self._comp

    def update_capture(self, frame: Frame) -> bool:
        """Apply a motion-capture frame: its measured direction (:meth:`update_direction`)."""
        return self.update_direction(frame.direction, frame.taken)

    def _late(self, t_taken: float, y: np.ndarray, direction: bool) -> bool:
        """Apply frame ``y`` at the instant ``t_taken``, then re-propagate to now."""
        k0 = int(math.floor((t_taken - self._t0) / self.dt + 1e-9))
        if t_taken > self.t + 1e-12 or k0 < max(0, self._k - self._cap + 2):
            self.stats.too_old += t_taken <= self.t + 1e-12
            return False
        i0 = k0 % self._cap
        self.z[:], self.P[:] = self._hz[i0], self._hp[i0]
        h = max(0.0, t_taken - self._ht[i0])
        if h > 1e-12:
            self._propagate(h, self._hu[i0])
        ok = (
            self._update_direction(y)
            if direction
            else self._update(y, self._hinges, self._R_frame, 2)
        )
        if h <= 1e-12:
            self._hz[i0], self._hp[i0] = self.z, self.P
        for k in range(k0, self._k):  # re-propagate with each step's torque and reading
            i = k % self._cap
            if k == k0 and h > 1e-12:  # the rest of the frame's step, through the dynamics
                self._propagate(self.dt - h, self._hu[i])
            else:  # the step's stored linearisation about the estimate it had
                F = self._hF[i]
                np.subtract(self.z, self._hlin[i], out=self._dz)
                np.matmul(F, self._dz, out=self.z)
                self.z += self._hprior[i]
                np.matmul(F, self.P, out=self._tmp)
                np.matmul(self._tmp, F.T, out=self.P)
                self.P.flat[:: self.nz + 1] += self._q_step
            j = (k + 1) % self._cap
            if self._has_y[j]:
                self._update(self._hy[j], self._joints, self._R_joint, N_ARM)
            self._hz[j], self._hp[j] = self.z, self.P
            self.stats.replayed_steps += 1
        self.stats.frame_updates += ok
        return ok

    # -- internals ----------------------------------------------------------------------------
    def _store(self) -> None:
        i = self._k % self._cap
        self._hz[i], self._hp[i], self._ht[i] = self.z, self.P, self.t
        self._hu[i], self._has_y[i] = self.u, False

    def _propagate(self, h: float, u: np.ndarray) -> None:
        """Semi-implicit Euler over ``h`` seconds, covariance through the linearisation."""
        n, z = self.n, self.z
        q, v, d = z[self._q], z[self._v], z[self._d]
        np.add(u, d, out=self._tau[:N_ARM])
        if self._friction:  # the identified friction: viscous + smoothed Coulomb
            va = v[:N_ARM]
            t = np.tanh(va / self.s.coulomb_velocity)
            self._tau[:N_ARM] -= self._damping * va + self._coulomb * t
            self._slope[:] = self._damping + self._coulomb * (1.0 - t * t) / self.s.coulomb_velocity
        data = self.data
        if self._na:  # the model's rotor inertia plus the estimated (never below none)
            np.add(self._armature0, z[self._a], out=self._arm)
            self.model.armature[:N_ARM] = np.maximum(self._arm, 0.0, out=self._arm)
        pin.computeABADerivatives(self.model, data, q, v, self._tau)  # fills Minv (full)
        Fvq, Fvv, Fvd, Fqq, Fqv, Fqd = self._blocks
        np.multiply(data.ddq_dq, h, out=Fvq)
        np.multiply(data.ddq_dv, h, out=Fvv)
        if self._friction:  # d ddq / d v_arm of the friction torque: -Minv slope
            Fvv[:, :N_ARM] -= h * data.Minv[:, :N_ARM] * self._slope
        Fvv.flat[:: n + 1] += 1.0
        np.multiply(data.Minv[:, :N_ARM], h, out=Fvd)
        np.multiply(Fvq, h, out=Fqq)
        Fqq.flat[:: n + 1] += 1.0
        np.multiply(Fvv, h, out=Fqv)
        np.multiply(Fvd, h, out=Fqd)
        if self._na:  # (M + A) ddq = tau: d ddq / d A_j = -Minv e_j ddq_j
            Fva = self._F[n : 2 * n, self._a]
            np.multiply(data.ddq[:N_ARM], -h, out=self._dda)
            np.multiply(data.Minv[:, :N_ARM], self._dda, out=Fva)
            np.multiply(Fva, h, out=self._F[:n, self._a])
        v += h * data.ddq  # v first, then q with the new v (MuJoCo's Euler)
        q += h * v
        np.matmul(self._F, self.P, out=self._tmp)
        np.matmul(self._tmp, self._F.T, out=self.P)
        self.P.flat[:: self.nz + 1] += self._q_rate * h + self._q_accel * (h * h)

    def _update(self, y: np.ndarray, rows: slice, R: np.ndarray, m: int) -> bool:
        """Kalman update with a reading of the state's ``rows`` (a selection: H = I[rows])."""
        PHt = self._pht[m]
        np.copyto(PHt, self.P[:, rows])
        S = PHt[rows] + R
        innovation = y - self.z[rows]
        Sinv = np.linalg.inv(S)
        if float(innovation @ Sinv @ innovation) > self._gate[m]:
            # An outlier is rare; a run of them means the filter lost track: accept then.
            self._streak[m] += 1
            if self._streak[m] <= MAX_REJECTED_IN_A_ROW:
                self.stats.rejected += 1
                return False
        self._streak[m] = 0
        K = PHt @ Sinv
        self.z += K @ innovation
        if self._na:
            np.clip(self.z[self._a], self._a_low, self._a_high, out=self.z[self._a])
        self.P -= K @ PHt.T
        np.add(self.P, self.P.T, out=self._tmp)  # keep it symmetric against round-off
        np.multiply(self._tmp, 0.5, out=self.P)
        return True

    def _update_direction(self, measured: np.ndarray) -> bool:
        """Kalman update with a measured pole direction: two components across the pole."""
        model, data, n = self.model, self._kin, self.n
        q = self.z[self._q]
        pin.computeJointJacobians(model, data, q)  # also the joint placements
        pin.updateFramePlacement(model, data, self._tip)
        r = data.oMf[self._tip].translation - data.oMi[self._pivot].translation
        length = float(np.linalg.norm(r))
        u = r / length
        if self._nb:  # what the capture sees: the pole's direction, offset by the bias
            u[:2] += self.z[self._b]
            u /= np.linalg.norm(u)
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        dr = (pin.getFrameJacobian(model, data, self._tip, frame)[:3]
              - pin.getJointJacobian(model, data, self._pivot, frame)[:3])  # fmt: skip
        # Two unit vectors across the predicted direction (the model's residual is 0 there).
        axis = np.zeros(3)
        axis[int(np.argmin(np.abs(u)))] = 1.0
        e1 = np.cross(u, axis)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        E = np.stack([e1, e2])
        self._H[:, :n] = E @ dr / length  # E u = 0: the projection (I - u u^T) drops out
        if self._nb:  # d u / d b = (I - u u^T) [e_x e_y] to first order; E drops u again
            self._H[:, self._b] = E[:, :2]
        H = self._H
        PHt = self.P @ H.T
        S = H @ PHt + self._R_frame
        innovation = E @ measured
        Sinv = np.linalg.inv(S)
        if float(innovation @ Sinv @ innovation) > self._gate[2]:
            self._streak[2] += 1
            if self._streak[2] <= MAX_REJECTED_IN_A_ROW:
                self.stats.rejected += 1
                return False
        self._streak[2] = 0
        K = PHt @ Sinv
        self.z += K @ innovation
        if self._na:
            np.clip(self.z[self._a], self._a_low, self._a_high, out=self.z[self._a])
        self.P -= K @ PHt.T
        np.add(self.P, self.P.T, out=self._tmp)
        np.multiply(self._tmp, 0.5, out=self.P)
        return True


def build_ekf(inputs: EstimatorInputs) -> ExtendedKalmanFilter:
    """The EKF with the noise levels and friction of ``inputs`` (the registry's builder)."""
    rate = {} if inputs.disturbance_rate is None else {"disturbance_rate": inputs.disturbance_rate}
    settings = EkfSettings(joint_noise=inputs.joint_noise, pendulum_noise=inputs.frame_noise,
                           damping=inputs.damping, coulomb=inputs.coulomb,
                           frame_bias=inputs.frame_bias, armature=inputs.armature,
                           **rate)  # fmt: skip
    return ExtendedKalmanFilter(inputs.model, settings, inputs.dt)
