"""The model against the arm: the torques pacro's model needs along a log, against the log's.

Along the logged motion, inverse dynamics (Pinocchio's RNEA on the whole chain, the pendulum's
hinges included, so the pole loads the arm as it moved) gives the torque each arm joint needs.
The log is resampled to its median period; positions, velocities, hinge angles and torques are
low-passed forward and backward (no phase lag) and accelerations are the derivatives of the
filtered velocities. The need splits into gravity, inertia (with Coriolis), damping and
Coulomb friction; the residual is the logged torque minus the model's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError
from ..models.joint_params import JointParams
from ..models.options import friction_params
from ._base import RobotLog
from .measure import LogKinematics, LogModel

COULOMB_VELOCITY = 0.05
"""Coulomb friction is c tanh(v / 0.05 rad/s): the sign of v, smooth through zero [rad/s]."""

COMPONENTS: tuple[str, ...] = ("gravity", "inertia", "damping", "coulomb", "armature", "offset")


@dataclass(frozen=True)
class Signals:
    """A log resampled, low-passed without phase lag, and differentiated.

    Attributes:
        t: Uniform time base [s].
        q: Arm joints and hinge angles (n x 6) [rad].
        v: Their rates [rad/s].
        a: Their accelerations [rad/s^2].
        tau: Logged arm torques, filtered alike [N m].
        cutoff_hz: Low-pass cutoff [Hz].
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    cutoff_hz: float


def signals(log: RobotLog, kin: LogKinematics, cutoff_hz: float = 4.0, trim_s: float = 0.5
            ) -> Signals:  # fmt: skip
    """Resample ``log`` to its median period and low-pass it without phase lag.

    The filter is a 4th-order Butterworth run forward and backward; ``trim_s`` is dropped at
    both ends, where the filter has no past or future.

    Raises:
        ParameterError: A cutoff at or above the log's Nyquist rate, or a log too short.
    """
    from scipy.signal import butter, sosfiltfilt

    dt = log.sample_period
    nyquist = 0.5 / dt
    if not (is_finite(cutoff_hz) and 0 < cutoff_hz < nyquist):
        raise ParameterError("cutoff_hz", cutoff_hz, f"in (0, {nyquist:.3g}) Hz (the log's "
                                                     "Nyquist rate)")  # fmt: skip
    t = np.arange(0.0, log.duration, dt)
    if t.size * dt < 2 * trim_s + 20 / cutoff_hz:
        raise ParameterError("log", f"{log.duration:.3g} s", f"at least "
                             f"{2 * trim_s + 20 / cutoff_hz:.3g} s for a {cutoff_hz:g} Hz filter")
    _, _, hinges = kin.measure(log.q, log.direction)
    hinges = np.unwrap(hinges, axis=0)

    def resample(x: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(t, log.t, x[:, i]) for i in range(x.shape[1])])

    sos = butter(4, cutoff_hz, fs=1.0 / dt, output="sos")
    smooth = lambda x: sosfiltfilt(sos, resample(x), axis=0)  # noqa: E731
    q = np.column_stack([smooth(log.q), smooth(hinges)])
    v = np.column_stack([smooth(log.v), np.gradient(q[:, 4:], dt, axis=0)])
    a = np.gradient(v, dt, axis=0)
    keep = (t >= trim_s) & (t <= t[-1] - trim_s)
    return Signals(t[keep], q[keep], v[keep], a[keep], smooth(log.tau)[keep], float(cutoff_hz))


def rigid_torques(kin: LogKinematics, s: Signals) -> tuple[np.ndarray, np.ndarray]:
    """Gravity and inertia (with Coriolis) torques of the arm joints along ``s`` (n x 4 each)."""
    model, data = kin.pin_model, kin.data
    gravity, total = np.empty((s.t.size, 4)), np.empty((s.t.size, 4))
    zero = np.zeros(model.nv)
    for i in range(s.t.size):
        gravity[i] = pin.rnea(model, data, s.q[i], zero, zero)[:4]
        total[i] = pin.rnea(model, data, s.q[i], s.v[i], s.a[i])[:4]
    return gravity, total - gravity


def lean_consistency(kin: LogKinematics, s: Signals) -> tuple[np.ndarray, float]:
    """How the pivot's horizontal acceleration follows g x the pole's lean (a frames check).

    A balanced pole leans, on average, along the pivot's acceleration: a_xy ~ g d_xy / d_z.
    Fits a_xy = M (g d_xy / d_z) by least squares. In the right frames M is close to a
    positive multiple of the identity; a world rotated about z, or a joint of the wrong sign,
    shows as off-diagonal or negative terms and a low R^2.

    Returns:
        (M 2 x 2, R^2 of the fit).
    """
    model, data = kin.pin_model, kin.data
    base, tip = model.getFrameId("pendulum_base"), model.getFrameId("pendulum_tip")
    n = s.t.size
    pivot, lean = np.empty((n, 3)), np.empty((n, 2))
    for i in range(n):
        pin.framesForwardKinematics(model, data, s.q[i])
        pivot[i] = data.oMf[base].translation
        d = data.oMf[tip].translation - pivot[i]
        lean[i] = 9.81 * d[:2] / d[2]
    dt = float(np.median(np.diff(s.t)))
    acc = np.gradient(np.gradient(pivot[:, :2], dt, axis=0), dt, axis=0)
    m, *_ = np.linalg.lstsq(lean, acc, rcond=None)
    res = acc - lean @ m
    r2 = 1.0 - float(np.sum(res**2) / np.sum((acc - acc.mean(axis=0)) ** 2))
    return m.T, r2


def residuals(log: RobotLog, friction: str | JointParams, kin: LogKinematics,
              cutoff_hz: float = 4.0
              ) -> tuple[Signals, dict[str, np.ndarray], np.ndarray]:  # fmt: skip
    """The signals of ``log``, the model's torque by part, and logged - model (n x 4).

    Args:
        log: The log.
        friction: ``none``, ``identified``, a ``PARAMS.json`` or parameters.
        kin: The model's kinematics.
        cutoff_hz: Low-pass cutoff [Hz].
    """
    s = signals(log, kin, cutoff_hz)
    params = friction if isinstance(friction, JointParams) else friction_params(friction)
    parts = components(kin, s, params)
    return s, parts, s.tau - sum(parts.values())


def components(kin: LogKinematics, s: Signals, params: JointParams) -> dict[str, np.ndarray]:
    """Each part of the model's torque along ``s`` (n x 4 each), keys :data:`COMPONENTS`."""
    gravity, inertia = rigid_torques(kin, s)
    v, a = s.v[:, :4], s.a[:, :4]
    return {
        "gravity": gravity, "inertia": inertia,
        "damping": v * np.asarray(params.damping),
        "coulomb": np.tanh(v / COULOMB_VELOCITY) * np.asarray(params.coulomb),
        "armature": a * np.asarray(params.armature),
        "offset": np.broadcast_to(np.asarray(params.offset), v.shape).copy(),
    }  # fmt: skip


@dataclass(frozen=True)
class JointComparison:
    """One joint: the log's torque against the model's.

    Attributes:
        joint: 1..4.
        rms_logged_nm: RMS of the logged torque [N m].
        rms_residual_nm: RMS of logged - model [N m].
        mean_residual_nm: Mean of logged - model [N m].
        correlation: Correlation of logged and model torques [-].
        shares: RMS of each component / RMS of the logged torque, by component [-].
    """

    joint: int
    rms_logged_nm: float
    rms_residual_nm: float
    mean_residual_nm: float
    correlation: float
    shares: dict[str, float]


@dataclass(frozen=True)
class DynamicsComparison:
    """A log's torques against one model.

    Attributes:
        friction: The friction the model had (``none``, ``identified`` or a file).
        joints: Per joint.
        gravity_included: The logged torques carry gravity (the model fits them better with
            its gravity than without, on the joints gravity loads).
        rms_residual_nm: RMS residual over all four joints [N m].
        rms_without_gravity_nm: The same with the model's gravity removed [N m].
        hinge_rms_nm: RMS of the torque the model's hinges would need (0 for a consistent
            log: they are passive) [N m].
        samples: Samples compared.
        cutoff_hz: Low-pass cutoff [Hz].
        lean_gain: ``M`` of :func:`lean_consistency` (2 x 2 nested lists) [-].
        lean_r2: Its R^2 [-].
    """

    friction: str
    joints: tuple[JointComparison, ...]
    gravity_included: bool
    rms_residual_nm: float
    rms_without_gravity_nm: float
    hinge_rms_nm: float
    samples: int
    cutoff_hz: float
    lean_gain: tuple[tuple[float, float], tuple[float, float]]
    lean_r2: float


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def compare(log: RobotLog, model: LogModel | None = None, friction: str = "none",
            cutoff_hz: float = 4.0) -> DynamicsComparison:  # fmt: skip
    """The torques ``log`` logged against those pacro's model needs along its motion.

    Args:
        log: The log.
        model: The model (the rig's by default); its own friction is ignored, ``friction``
            is used.
        friction: ``none``, ``identified`` or a ``pacro identify`` file.
        cutoff_hz: Low-pass cutoff of the signals [Hz].
    """
    model = model or LogModel()
    kin = LogKinematics(model)
    s, parts, residual = residuals(log, friction, kin, cutoff_hz)
    predicted = s.tau - residual
    no_gravity = s.tau - (predicted - parts["gravity"])
    joints = []
    for j in range(4):
        logged = _rms(s.tau[:, j])
        corr = np.corrcoef(s.tau[:, j], predicted[:, j])[0, 1] if np.std(predicted[:, j]) > 0 \
            else math.nan  # fmt: skip
        joints.append(JointComparison(
            joint=j + 1, rms_logged_nm=logged, rms_residual_nm=_rms(residual[:, j]),
            mean_residual_nm=float(residual[:, j].mean()), correlation=float(corr),
            shares={k: _rms(p[:, j]) / logged if logged > 0 else math.nan
                    for k, p in parts.items()},
        ))  # fmt: skip
    loaded = [j for j in range(4) if _rms(parts["gravity"][:, j]) > 1.0]  # gravity matters
    with_g = sum(_rms(residual[:, j]) for j in loaded)
    without_g = sum(_rms(no_gravity[:, j]) for j in loaded)
    hinge = np.array([pin.rnea(kin.pin_model, kin.data, s.q[i], s.v[i], s.a[i])[4:]
                      for i in range(0, s.t.size, 10)])  # fmt: skip
    gain, r2 = lean_consistency(kin, s)
    return DynamicsComparison(
        lean_gain=tuple(tuple(float(x) for x in row) for row in gain), lean_r2=r2,
        friction=friction, joints=tuple(joints), gravity_included=bool(with_g < without_g),
        rms_residual_nm=_rms(residual), rms_without_gravity_nm=_rms(no_gravity),
        hinge_rms_nm=_rms(hinge), samples=int(s.t.size), cutoff_hz=s.cutoff_hz,
    )  # fmt: skip


def format_comparison(c: DynamicsComparison) -> str:
    """The comparison as the text ``pacro validate-log`` prints."""
    lines = [f"model with friction {c.friction}: RMS residual {c.rms_residual_nm:.3g} N m over "
             f"{c.samples} samples ({c.cutoff_hz:g} Hz zero-lag low-pass)",
             "  RMS of each part of the model's torque / RMS of the logged torque:",
             f"  {'joint':<6}{'RMS logged':>11}{'RMS resid':>11}{'mean resid':>11}{'corr':>7}"
             + "".join(f"{k:>10}" for k in COMPONENTS)]
    for j in c.joints:
        lines.append(f"  J{j.joint:<5}{j.rms_logged_nm:>11.3g}{j.rms_residual_nm:>11.3g}"
                     f"{j.mean_residual_nm:>11.3g}{j.correlation:>7.3f}"
                     + "".join(f"{j.shares[k]:>10.3g}" for k in COMPONENTS))
    verdict = ("include gravity: the model fits them with its gravity (RMS residual "
               f"{c.rms_residual_nm:.3g} N m) and not without it ({c.rms_without_gravity_nm:.3g}"
               " N m); nothing compensates gravity on top of them" if c.gravity_included else
               "do not include gravity: the model fits them better without its gravity "
               f"({c.rms_without_gravity_nm:.3g} against {c.rms_residual_nm:.3g} N m); the "
               "robot adds its own gravity compensation")  # fmt: skip
    lines.append(f"  the logged torques {verdict}")
    (a, b), (c2, d) = c.lean_gain
    lines.append(f"  frames: pivot acceleration = M x g x lean of the pole, M = [[{a:.2f}, "
                 f"{b:.2f}], [{c2:.2f}, {d:.2f}]], R^2 {c.lean_r2:.2f} (right frames: M a "
                 "positive multiple of the identity)")
    lines.append(f"  the passive hinges would need {c.hinge_rms_nm:.3g} N m RMS (0 for a log "
                 "consistent with the model's pendulum)")
    return "\n".join(lines)
