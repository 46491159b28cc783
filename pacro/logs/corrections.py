"""Do the data ask for a mount or payload correction? A base tilt and a wrist payload, tested.

Beside the per-joint parameters of :mod:`pacro.logs.identify`, three parameters shared by all
joints: a small tilt of the base about x and y (gravity gains a horizontal part, 9.81 m/s^2
x the angle) and a point mass at the wrist plate (its weight through the plate's Jacobian).
All are fitted together by bounded least squares; the data say so when the fit's block-wise
cross-validation (5 folds of 2 s blocks, each fold left out once) improves by at least 5 %.
A correction is reported and recorded, never applied: pacro's model has no field for a tilted
base or a wrist payload, and a hold alone cannot tell a tilt from an offset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ._base import RobotLog
from .dynamics import rigid_torques
from .dynamics import signals as log_signals
from .identify import BLOCK_S, BOUNDS, joint_regressors
from .measure import LogKinematics, LogModel

FOLDS = 5
IMPROVEMENT = 0.05
"""The cross-validated residual must fall by this share for a correction to count."""


@dataclass(frozen=True)
class Corrections:
    """The shared corrections and whether the data support them.

    Attributes:
        tilt_rad: Base tilt about x and y (small angles) [rad].
        payload_kg: Point mass at the wrist plate [kg].
        cv_rms_nm: Cross-validated RMS residual without and with the corrections [N m].
        supported: The corrections cut the cross-validated residual by at least 5 %.
    """

    tilt_rad: tuple[float, float]  # [rad]
    payload_kg: float  # [kg]
    cv_rms_nm: tuple[float, float]  # [N m]
    supported: bool


def _design(kin: LogKinematics, log: RobotLog, cutoff_hz: float):
    """Stacked rows of all 4 joints: 16 per-joint columns, then tilt x, tilt y, payload.

    A base turned by a small angle about x sees gravity gain -9.81 x angle along y; about y,
    +9.81 x angle along x. The torque that gravity part needs is the tilt's column.
    """
    s = log_signals(log, kin, cutoff_hz)
    gravity, inertia = rigid_torques(kin, s)
    y = (s.tau - gravity - inertia).T.reshape(-1)
    n = s.t.size
    x = np.zeros((4 * n, 19))
    for j in range(4):
        x[j * n:(j + 1) * n, 4 * j:4 * j + 4] = joint_regressors(s, j)
    model, data = kin.pin_model, kin.data
    zero = np.zeros(model.nv)
    saved = model.gravity.linear.copy()
    try:
        for k, part in enumerate(((0.0, -9.81, 0.0), (9.81, 0.0, 0.0))):  # about x, about y
            model.gravity.linear = np.array(part)  # per radian of tilt
            g = np.array([pin.rnea(model, data, s.q[i], zero, zero)[:4] for i in range(n)])
            x[:, 16 + k] = g.T.reshape(-1)
    finally:
        model.gravity.linear = saved
    plate = model.getFrameId("ee")
    weight = np.array([0.0, 0.0, 9.81])
    payload = np.empty((n, 4))
    for i in range(n):
        pin.computeJointJacobians(model, data, s.q[i])
        pin.updateFramePlacements(model, data)
        jac = pin.getFrameJacobian(model, data, plate, pin.LOCAL_WORLD_ALIGNED)[:3, :4]
        payload[i] = jac.T @ weight
    x[:, 18] = payload.T.reshape(-1)
    blocks = np.tile(((s.t - s.t[0]) // BLOCK_S).astype(int), 4)
    return x, y, blocks


def _fit(x: np.ndarray, y: np.ndarray, shared: bool) -> np.ndarray:
    from scipy.optimize import lsq_linear

    lower = np.tile(BOUNDS[0], 4).tolist() + [-np.inf] * 3
    cols = slice(None) if shared else slice(0, 16)
    sol = np.zeros(19)
    sol[cols] = lsq_linear(x[:, cols], y, bounds=(np.array(lower)[cols], np.inf)).x
    return sol


def check_corrections(logs: list[RobotLog], model: LogModel | None = None,
                      cutoff_hz: float = 4.0) -> Corrections:  # fmt: skip
    """Fit a base tilt and a wrist payload beside the joint parameters; cross-validate them.

    Args:
        logs: The logs the joint parameters are fitted on.
        model: The rigid model.
        cutoff_hz: Low-pass cutoff of the signals [Hz].
    """
    kin = LogKinematics(model or LogModel())
    parts = [_design(kin, log, cutoff_hz) for log in logs]
    offset, blocks = 0, []
    for _, _, b in parts:
        blocks.append(b + offset)
        offset += int(b.max()) + 1
    x = np.concatenate([p[0] for p in parts])
    y = np.concatenate([p[1] for p in parts])
    block = np.concatenate(blocks)
    fold = block * FOLDS // offset  # contiguous folds of whole blocks
    cv = []
    for shared in (False, True):
        errors = []
        for k in range(FOLDS):
            test = fold == k
            sol = _fit(x[~test], y[~test], shared)
            errors.append(y[test] - x[test] @ sol)
        cv.append(float(np.sqrt(np.mean(np.concatenate(errors) ** 2))))
    sol = _fit(x, y, True)
    return Corrections(tilt_rad=(float(sol[16]), float(sol[17])), payload_kg=float(sol[18]),
                       cv_rms_nm=(cv[0], cv[1]),
                       supported=bool(cv[1] <= (1.0 - IMPROVEMENT) * cv[0]))  # fmt: skip


def format_corrections(c: Corrections) -> str:
    """One line for ``pacro identify --corrections``."""
    verdict = "the data support them" if c.supported else "the data do not support them"
    return (f"corrections: base tilt {np.degrees(c.tilt_rad[0]):.3g} / "
            f"{np.degrees(c.tilt_rad[1]):.3g} deg about x / y, wrist payload "
            f"{c.payload_kg:.3g} kg; cross-validated RMS residual {c.cv_rms_nm[0]:.3g} -> "
            f"{c.cv_rms_nm[1]:.3g} N m: {verdict} (need {100 * IMPROVEMENT:g} % less); "
            "recorded, not applied")
