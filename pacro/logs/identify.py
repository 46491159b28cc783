"""Identify per-joint friction, armature and torque offset from logs, by least squares.

For each arm joint the logged torque minus the rigid model's (gravity, inertia, the pendulum's
load: :func:`pacro.logs.dynamics.rigid_torques`) is fitted by

    b v + c tanh(v / 0.05) + J a + o

(viscous, Coulomb, armature, offset) with b, c, J >= 0 (``scipy.optimize.lsq_linear``).
The 95 % intervals come from a moving-block bootstrap (blocks of 2 s, longer than the
filtered signals' memory, resampled with a fixed seed and refitted 200 times): neighbouring
8 ms samples are not independent, so textbook least-squares intervals would be far too
narrow. They say how well the data pin a parameter down, not whether the model's form is
right.
Fit on logs with motion (the tracking log); a hold cannot separate Coulomb friction from an
offset, nor armature from anything: check on a held-out log.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models.joint_params import JointParams, dumps
from ._base import RobotLog
from .dynamics import COULOMB_VELOCITY, Signals, residuals, rigid_torques
from .dynamics import signals as log_signals
from .measure import LogKinematics, LogModel

PARAMETERS: tuple[str, ...] = ("damping", "coulomb", "armature", "offset")


@dataclass(frozen=True)
class Identification:
    """Identified joint parameters and how well they do.

    Attributes:
        params: The parameters.
        ci95: Per parameter name, the (low, high) 95 % interval per joint.
        fit_logs: The logs fitted.
        fit_rms_nm: RMS residual per joint on the fitted logs [N m].
        blocks: Bootstrap blocks the fitted samples were cut into.
        cutoff_hz: Low-pass cutoff of the signals [Hz].
    """

    params: JointParams
    ci95: dict[str, tuple[tuple[float, float], ...]]
    fit_logs: tuple[str, ...]
    fit_rms_nm: tuple[float, ...]
    blocks: int
    cutoff_hz: float

    def document(self, tests: dict | None = None, **extra: object) -> str:
        """The ``PARAMS.json`` text (with the intervals, the fit, ``tests`` and ``extra``)."""
        return dumps(self.params, ci95={k: [list(r) for r in v] for k, v in self.ci95.items()},
                     fit={"logs": list(self.fit_logs), "rms_residual_nm": list(self.fit_rms_nm),
                          "bootstrap_blocks": self.blocks,
                          "cutoff_hz": self.cutoff_hz,
                          "model": f"b v + c tanh(v / {COULOMB_VELOCITY:g}) + J a + o"},
                     tests=tests or {}, **extra)  # fmt: skip


def joint_regressors(s: Signals, j: int) -> np.ndarray:
    """Columns v, tanh(v / 0.05), a, 1 of joint ``j`` (damping, Coulomb, armature, offset)."""
    v, a = s.v[:, j], s.a[:, j]
    return np.column_stack([v, np.tanh(v / COULOMB_VELOCITY), a, np.ones_like(v)])


BLOCK_S = 2.0
"""Bootstrap block length [s]."""

BOOTSTRAP = 200
"""Bootstrap refits."""

BOUNDS = ([0.0, 0.0, 0.0, -np.inf], [np.inf] * 4)
"""Bounds of the regressors' coefficients: the model takes no negative friction or armature."""


def _fit(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    from scipy.optimize import lsq_linear

    return lsq_linear(x, y, bounds=BOUNDS).x


def identify(logs: list[RobotLog], model: LogModel | None = None, cutoff_hz: float = 4.0,
             seed: int = 0) -> Identification:  # fmt: skip
    """Fit :data:`PARAMETERS` per joint to ``logs`` (stacked).

    Args:
        logs: One or more logs with motion.
        model: The rigid model (the rig's by default; its friction is ignored).
        cutoff_hz: Low-pass cutoff of the signals [Hz].
        seed: Seed of the bootstrap.
    """
    model = model or LogModel()
    kin = LogKinematics(model)
    xs, ys = [[] for _ in range(4)], [[] for _ in range(4)]
    block_ids, offset = [], 0
    for log in logs:
        s = log_signals(log, kin, cutoff_hz)
        ids = ((s.t - s.t[0]) // BLOCK_S).astype(int)
        block_ids.append(ids + offset)
        offset += int(ids.max()) + 1
        gravity, inertia = rigid_torques(kin, s)
        rest = s.tau - gravity - inertia
        for j in range(4):
            xs[j].append(joint_regressors(s, j))
            ys[j].append(rest[:, j])
    values = {k: [] for k in PARAMETERS}
    ci = {k: [] for k in PARAMETERS}
    rms = []
    order = ("damping", "coulomb", "armature", "offset")  # the regressors' columns
    blocks = np.concatenate(block_ids)
    members = [np.nonzero(blocks == b)[0] for b in range(offset)]
    rng = np.random.default_rng(seed)
    draws = [np.concatenate([members[b] for b in rng.integers(0, offset, offset)])
             for _ in range(BOOTSTRAP)]  # fmt: skip
    for j in range(4):
        x, y = np.concatenate(xs[j]), np.concatenate(ys[j])
        sol = _fit(x, y)
        boot = np.array([_fit(x[rows], y[rows]) for rows in draws])
        lo, hi = np.percentile(boot, [2.5, 97.5], axis=0)
        for i, name in enumerate(order):
            values[name].append(float(sol[i]))
            ci[name].append((float(lo[i]), float(hi[i])))
        rms.append(float(np.sqrt(np.mean((y - x @ sol) ** 2))))
    params = JointParams(**{k: tuple(values[k]) for k in PARAMETERS})
    return Identification(params, {k: tuple(v) for k, v in ci.items()},
                          tuple(log.path for log in logs), tuple(rms), offset,
                          float(cutoff_hz))  # fmt: skip


def residual_rms(log: RobotLog, friction: str | JointParams, model: LogModel | None = None,
                 cutoff_hz: float = 4.0) -> tuple[float, tuple[float, ...]]:  # fmt: skip
    """RMS of logged - model torque along ``log``: over all joints and per joint [N m].

    Args:
        log: The log.
        friction: ``none``, ``identified``, a ``PARAMS.json`` or parameters.
        model: The rigid model.
        cutoff_hz: Low-pass cutoff [Hz].
    """
    _, _, res = residuals(log, friction, LogKinematics(model or LogModel()), cutoff_hz)
    per = tuple(float(np.sqrt(np.mean(res[:, j] ** 2))) for j in range(4))
    return float(np.sqrt(np.mean(res**2))), per


def residual_by_motion(log: RobotLog, friction: str | JointParams, model: LogModel | None = None,
                       threshold: float = COULOMB_VELOCITY, cutoff_hz: float = 4.0
                       ) -> tuple[tuple[float, float, float], ...]:  # fmt: skip
    """Per joint: RMS residual while moving, while still, and the share of samples moving.

    A joint moves when |v| > ``threshold``. A still joint sticks: its torque can be anything
    within its static friction, which no function of the velocity can tell.
    """
    s, _, res = residuals(log, friction, LogKinematics(model or LogModel()), cutoff_hz)
    out = []
    for j in range(4):
        moving = np.abs(s.v[:, j]) > threshold
        rms = [float(np.sqrt(np.mean(res[m, j] ** 2))) if m.any() else float("nan")
               for m in (moving, ~moving)]  # fmt: skip
        out.append((rms[0], rms[1], float(moving.mean())))
    return tuple(out)


def format_identification(ident: Identification) -> str:
    """The parameters with their intervals, as ``pacro identify`` prints them."""
    units = {"damping": "N m s/rad", "coulomb": "N m", "armature": "kg m^2", "offset": "N m"}
    lines = [f"fitted on {', '.join(ident.fit_logs)} ({ident.cutoff_hz:g} Hz zero-lag "
             "low-pass); value [95 % interval] per joint:"]
    for name in PARAMETERS:
        cells = [f"{v:.3g} [{lo:.3g}, {hi:.3g}]" for v, (lo, hi) in
                 zip(getattr(ident.params, name), ident.ci95[name], strict=True)]
        lines.append(f"  {name:<9} ({units[name]}): " + "; ".join(cells))
    lines.append("  fit RMS residual J1..J4: " + " / ".join(f"{v:.3g}" for v in ident.fit_rms_nm)
                 + f" N m (intervals: {BOOTSTRAP} refits on {ident.blocks} blocks of "
                 f"{BLOCK_S:g} s)")
    return "\n".join(lines)
