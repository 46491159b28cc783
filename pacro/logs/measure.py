"""A real log measured like a run: tip from pacro's kinematics, target, the same metrics.

The tip is the pivot (pacro's forward kinematics of the logged joints) plus the pendulum's
length along the logged pole direction; the hinge angles that give that direction in pacro's
pendulum frame are recorded too, so the record replays in MuJoCo like a simulated run's.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from .._provenance import provenance
from ..exceptions import ParameterError, UnknownNameError
from ..models import (
    LAB_PENDULUM,
    N_ARM,
    ModelOptions,
    get_configuration,
    hinge_angles,
    load_pinocchio,
    preset_params,
)
from ..runs.metrics import torque_metrics
from ..runs.outcome import classify
from ..runs.record import FALL_ANGLE_DEG, SimulationRecord
from ..tasks import REFERENCE_FORMATS, load_reference
from ._base import RobotLog

LAB_PUBLISHED = {"hold": 4.9225e-4, "tracking": 3.2270e-2}
"""The lab's published mean tip errors of these logs [m] (its report, Sec. IV and Figs. 10-11)."""


@dataclass(frozen=True)
class LogModel:
    """The pacro model a log is measured with (the rig's, by default).

    Attributes:
        configuration: Named configuration: its mount and the nominal (hold) posture.
        preset: Model preset.
        pendulum_length: Hinges to tip [m].
        pendulum_mass: Pendulum mass [kg].
        pendulum_radius: Pendulum radius [m].
        friction: Joint friction of the model (``none``, ``identified`` or a ``*.json``).
    """

    configuration: str = "lab"
    preset: str = "default"
    pendulum_length: float = LAB_PENDULUM["pendulum_length"]  # [m]
    pendulum_mass: float = LAB_PENDULUM["pendulum_mass"]  # [kg]
    pendulum_radius: float = LAB_PENDULUM["pendulum_radius"]  # [m]
    friction: str = "none"

    def __post_init__(self) -> None:
        get_configuration(self.configuration)
        for name in ("pendulum_length", "pendulum_mass", "pendulum_radius"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        self.options  # noqa: B018 - validates the friction

    @property
    def options(self) -> ModelOptions:
        """As run options (``--pendulum-length`` ...)."""
        return ModelOptions(pendulum_length=self.pendulum_length,
                            pendulum_mass=self.pendulum_mass,
                            pendulum_radius=self.pendulum_radius, friction=self.friction)

    def params(self):
        """The model's :class:`~pacro.models.WamParams`."""
        mount = get_configuration(self.configuration).mount
        return self.options.apply(preset_params(self.preset, mount))


@dataclass(frozen=True)
class ImportSettings:
    """How a log is measured.

    Attributes:
        model: The model.
        reference: A reference of tip offsets from the nominal tip (``None``: a hold).
        reference_format: Its format (``None``: ``lab-wam`` for a lab log, else ``rows``).
        reference_start: When the reference starts in the log [s] (``None``: the lag that
            fits the tip best, searched over the log).
        loops: Plays of the reference in a row (``None``: as many as the log holds after the
            start; the rig looped it, 5 times in the lab's tracking log).
    """

    model: LogModel = field(default_factory=LogModel)
    reference: str | None = None
    reference_format: str | None = None
    reference_start: float | None = None  # [s]
    loops: int | None = None

    def __post_init__(self) -> None:
        if self.reference_format is not None and self.reference_format not in REFERENCE_FORMATS:
            raise UnknownNameError("reference format", self.reference_format,
                                  tuple(REFERENCE_FORMATS))
        if self.reference_start is not None and not (is_finite(self.reference_start)
                                                     and self.reference_start >= 0):  # fmt: skip
            raise ParameterError("reference_start", self.reference_start, "a number >= 0 [s]")
        if self.loops is not None and not (isinstance(self.loops, int) and self.loops >= 1):
            raise ParameterError("loops", self.loops, "an integer >= 1")

    def resolved_format(self, log_format: str) -> str:
        """The reference's format for a log of ``log_format``."""
        if self.reference_format is not None:
            return self.reference_format
        from .formats import FORMATS

        entry = FORMATS.get(log_format)
        return "rows" if entry is None else entry.reference_format


class LogKinematics:
    """pacro's kinematics of a log's samples (one Pinocchio model, built once)."""

    def __init__(self, model: LogModel) -> None:
        self.model = model
        self.pin_model = load_pinocchio(model.params())
        self.data = self.pin_model.createData()
        self._base = self.pin_model.getFrameId("pendulum_base")
        self._tip = self.pin_model.getFrameId("pendulum_tip")
        self.q0 = np.array(get_configuration(model.configuration).q)

    def _forward(self, q: np.ndarray) -> None:
        pin.forwardKinematics(self.pin_model, self.data, q)
        pin.updateFramePlacements(self.pin_model, self.data)

    @property
    def shoulder(self) -> np.ndarray:
        """J1's origin in pacro's world [m]."""
        self._forward(self.q0)
        return self.data.oMi[1].translation.copy()

    def nominal_tip(self) -> np.ndarray:
        """The tip at the configuration's posture, pendulum upright [m]."""
        self._forward(self.q0)
        return self.data.oMf[self._tip].translation.copy()

    def measure(self, q_arm: np.ndarray, direction: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
        """Pivot, tip and hinge angles (pendulum_x, pendulum_y) of each sample."""
        n = q_arm.shape[0]
        pivot, hinges = np.empty((n, 3)), np.empty((n, 2))
        q = np.zeros(self.pin_model.nq)
        for i in range(n):
            q[:N_ARM] = q_arm[i]
            self._forward(q)
            frame = self.data.oMf[self._base]
            pivot[i] = frame.translation
            d = frame.rotation.T @ direction[i]  # Rx(a) Ry(b) e_z = (sin b, -sin a cos b, ...)
            hinges[i] = hinge_angles(d)
        return pivot, pivot + self.model.pendulum_length * direction, hinges


@dataclass(frozen=True)
class LogRun:
    """A log measured like a run.

    Attributes:
        log: The log.
        settings: How it was measured.
        record: The same record a simulated run has (q with the hinge angles).
        loops: Plays of the reference in the target (0 for a hold).
        kind: ``"hold"`` or ``"tracking"``.
        nominal_tip: The tip at the configuration's posture [m].
        reference_start_s: When the reference starts in the log (NaN for a hold) [s].
        reference_start_estimated: The start was searched, not given.
        window_s: The evaluation window (tracking: while the reference plays) [s].
        position_error_m: Mean tip error over the window [m].
        angle_error_deg: Mean tilt over the window [deg].
        run_position_error_m: Mean tip error over the whole log [m].
        run_angle_error_deg: Mean tilt over the whole log [deg].
        max_angle_deg: Largest tilt [deg].
        torque_rate_nm: Mean |delta tau| per log sample, per joint [N m].
        torque_saturation: Share of samples at the torque limit, per joint [-].
        torque_range_nm: (min, max) per joint [N m].
        torque_limits: The model's limits [N m].
        lab_figures: The lab's two figures computed as its script does (``lab_figures``).
    """

    log: RobotLog
    settings: ImportSettings
    record: SimulationRecord
    loops: int
    kind: str
    nominal_tip: np.ndarray
    reference_start_s: float
    reference_start_estimated: bool
    window_s: tuple[float, float]
    position_error_m: float
    angle_error_deg: float
    run_position_error_m: float
    run_angle_error_deg: float
    max_angle_deg: float
    torque_rate_nm: tuple[float, ...]
    torque_saturation: tuple[float, ...]
    torque_range_nm: tuple[tuple[float, float], ...]
    torque_limits: tuple[float, ...]
    lab_figures: dict

    @property
    def fell(self) -> bool:
        """The pole tilted beyond the fall angle somewhere in the log."""
        return self.max_angle_deg > FALL_ANGLE_DEG

    @property
    def outcome(self) -> str:
        """How the log ended, by the rule of every run (:func:`pacro.runs.classify`)."""
        kind = "setpoint" if self.kind == "hold" else "path"
        return classify(self.fell, kind, self.angle_error_deg, self.position_error_m)

    def summary(self) -> dict:
        """JSON-ready figures, with keys shared with a simulated run's ``summary.json``."""
        s, m = self.settings, self.settings.model
        return {
            "task": f"real-{self.kind}",
            "task_settings": {"log": self.log.path, "format": self.log.format,
                              "reference": s.reference},  # fmt: skip
            "position_error_m": self.position_error_m,
            "angle_error_deg": self.angle_error_deg,
            "run_position_error_m": self.run_position_error_m,
            "run_angle_error_deg": self.run_angle_error_deg,
            "max_angle_deg": self.max_angle_deg,
            "torque_rate_nm": list(self.torque_rate_nm),
            "torque_rate_per": f"log sample (median {1e3 * self.log.sample_period:.3g} ms)",
            "torque_saturation": list(self.torque_saturation),
            "torque_range_nm": [list(r) for r in self.torque_range_nm],
            "fell": self.fell,
            "outcome": self.outcome,
            "reason": "",
            "window_s": list(self.window_s),
            "reference_start_s": self.reference_start_s,
            "reference_start_estimated": self.reference_start_estimated,
            "reference_loops": self.loops,
            "nominal_tip": self.nominal_tip.tolist(),
            "lab_figures": self.lab_figures,
            "log": {"path": self.log.path, "format": self.log.format, "rows": self.log.rows,
                    "skipped_rows": list(self.log.skipped_rows),
                    "duration_s": self.log.duration,
                    "sample_period_s": self.log.sample_period,
                    "conventions": asdict(self.log.conventions)},  # fmt: skip
            "simulated_time_s": 0.0,
            "settings": {"configuration": m.configuration, "preset": m.preset,
                         "controller": "real robot", "mpc": {},
                         "model": asdict(m.options), "import": asdict(s)},  # fmt: skip
            "torque_limits": list(self.torque_limits),
            "provenance": provenance(),
        }


def _offsets_at(t: np.ndarray, t_ref: np.ndarray, offsets: np.ndarray, start: float
                ) -> np.ndarray:  # fmt: skip
    """The reference's offsets at log times ``t``: 0 before ``start``, its last one after."""
    u = t - start
    out = np.column_stack([np.interp(u, t_ref, offsets[:, i]) for i in range(3)])
    out[u < 0] = 0.0
    return out


def estimate_start(t: np.ndarray, rel_tip: np.ndarray, t_ref: np.ndarray,
                   offsets: np.ndarray, step: float = 0.008) -> float:  # fmt: skip
    """The reference's start in the log that minimises the mean tip error while it plays [s].

    Searches from 0 to the log's end less one play of the reference (or less half the log, if
    the reference is longer): every 5 ``step``, then every ``step`` around the earliest local
    minimum within 10 % of the best (a looped reference fits as well one play later).
    """
    latest = max(0.0, float(t[-1] - min(t_ref[-1], t[-1] / 2)))

    def error(start: float) -> float:
        inside = (t >= start) & (t <= start + t_ref[-1])
        if inside.sum() < 2:
            return math.inf
        ref = _offsets_at(t[inside], t_ref, offsets, start)
        return float(np.linalg.norm(rel_tip[inside] - ref, axis=1).mean())

    coarse = np.arange(0.0, latest + step / 2, 5 * step)
    errors = np.array([error(s) for s in coarse])
    padded = np.concatenate([[np.inf], errors, [np.inf]])
    minima = np.nonzero((errors <= padded[:-2]) & (errors <= padded[2:])
                        & (errors <= 1.1 * errors.min()))[0]  # fmt: skip
    best = float(coarse[minima[0]])
    fine = np.clip(best + step * np.arange(-5, 6), 0.0, latest)
    return float(fine[int(np.argmin([error(s) for s in fine]))])


LAB_SCRIPT_LOOPS = 4
"""The lab's script tiles the reference 4 times (48 s)."""


def lab_figures(log: RobotLog, kin: LogKinematics, tip: np.ndarray, nominal: np.ndarray,
                reference: str | None, fmt: str) -> dict:  # fmt: skip
    """The lab's figures the way its evaluation script computes them, on pacro's kinematics.

    Hold: mean |tip - nominal tip| over the whole log. Tracking: the tip, in the lab's world
    frame, interpolated (and extrapolated) onto the reference's 8 ms time base from the log's
    first sample, against the reference's raw values (offsets that start at (0, 0, 0)), mean
    over the reference samples up to the log's last time stamp.
    """
    out: dict = {"published": dict(LAB_PUBLISHED)}
    if reference is None:
        out["hold_m"] = float(np.linalg.norm(tip - nominal, axis=1).mean())
    elif fmt == "lab-wam":
        from scipy.interpolate import interp1d

        t_ref, offsets = load_reference(reference, fmt, LAB_SCRIPT_LOOPS)
        raw = offsets @ log.conventions.rotation  # back into the lab's world
        tip_lab = log.conventions.positions_to_theirs(tip, kin.shoulder)
        mask = t_ref <= log.t[-1]
        at = interp1d(log.t, tip_lab, axis=0, bounds_error=False, fill_value="extrapolate")
        out["tracking_m"] = float(np.linalg.norm(at(t_ref[mask]) - raw[mask], axis=1).mean())
        out["tracking_samples"] = int(mask.sum())
    return out


def measure_log(log: RobotLog, settings: ImportSettings | None = None) -> LogRun:
    """Measure ``log`` like a run.

    Raises:
        TrajectoryFileError: The reference cannot be read.
    """
    settings = settings or ImportSettings()
    loops = 0
    kin = LogKinematics(settings.model)
    pivot, tip, hinges = kin.measure(log.q, log.direction)
    nominal = kin.nominal_tip()
    angle = np.degrees(np.arccos(np.clip(log.direction[:, 2], -1.0, 1.0)))
    fmt = settings.resolved_format(log.format)
    start, estimated = math.nan, False
    window = (0.0, log.duration)
    target = np.tile(nominal, (log.rows, 1))
    if settings.reference is not None:
        t_ref, offsets = load_reference(settings.reference, fmt, 1)
        estimated = settings.reference_start is None
        start = (estimate_start(log.t, tip - nominal, t_ref, offsets) if estimated
                 else float(settings.reference_start))  # fmt: skip
        loops = settings.loops
        if loops is None:
            loops = max(1, math.ceil((log.duration - start) / t_ref[-1] - 0.05))
        t_ref, offsets = load_reference(settings.reference, fmt, loops)
        target = nominal + _offsets_at(log.t, t_ref, offsets, start)
        window = (start, min(start + float(t_ref[-1]), log.duration))
    inside = (log.t >= window[0]) & (log.t <= window[1])
    if not inside.any():
        raise ParameterError("reference_start", start, f"a time inside the log "
                                                       f"(0 .. {log.duration:.3g} s)")  # fmt: skip
    err = np.linalg.norm(tip - target, axis=1)
    params = kin.model.params()
    rate, saturated = torque_metrics(log.tau, np.array(params.torque_limits))
    q = np.column_stack([log.q, hinges])
    dq = np.column_stack([log.v, np.gradient(hinges, log.t, axis=0)])
    record = SimulationRecord(t=log.t, q=q, v=dq, tau=log.tau, tip=tip, pivot=pivot,
                              tip_target=target, angle_deg=angle, fell=False, reason="")
    return LogRun(
        log=log, settings=settings, record=record, loops=loops,
        kind="hold" if settings.reference is None else "tracking", nominal_tip=nominal,
        reference_start_s=start, reference_start_estimated=estimated,
        window_s=(float(window[0]), float(window[1])),
        position_error_m=float(err[inside].mean()), angle_error_deg=float(angle[inside].mean()),
        run_position_error_m=float(err.mean()), run_angle_error_deg=float(angle.mean()),
        max_angle_deg=float(angle.max()), torque_rate_nm=rate, torque_saturation=saturated,
        torque_range_nm=tuple((float(lo), float(hi)) for lo, hi in
                              zip(log.tau.min(axis=0), log.tau.max(axis=0), strict=True)),
        torque_limits=tuple(params.torque_limits),
        lab_figures=lab_figures(log, kin, tip, nominal, settings.reference, fmt),
    )  # fmt: skip


def start_state(log: RobotLog, configuration: str = "lab") -> tuple[float, ...]:
    """A log's first sample as a run's initial state: its 4 joints and 2 hinge angles [rad].

    Args:
        log: The log (in pacro's conventions).
        configuration: The configuration whose mount the hinge angles are measured in.
    """
    _, _, hinges = LogKinematics(LogModel(configuration=configuration)).measure(
        log.q[:1], log.direction[:1])
    return tuple(float(v) for v in (*log.q[0], *hinges[0]))
