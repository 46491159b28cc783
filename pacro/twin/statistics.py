"""What a run looks like, as the real arm's logs can be compared with it.

One set of figures for a real log (:func:`log_statistics`) and for a simulated run folder
(:func:`run_statistics`), computed the same way from the same record fields: the tip error,
the pole's tilt, how much the arm drifts (joint standard deviations, J1 against J3, the
pivot), how the torques move (mean |delta tau| per 8 ms control period, their ranges) and how
often J1 moves at all (the real J1 sticks). :func:`compare` puts one real set beside the
twin's sets, with the goal of each figure (issue 33: within a factor 2; the J1/J3
correlation within 0.15).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..logs import EXAMPLES, ImportSettings, measure_log, read_log
from ..runs import load_run

CONTROL_PERIOD = 0.008
"""The rig's control period: torque changes are taken per 8 ms, as the lab's LQR sent them [s]."""
MOVING = 0.05
"""A joint moves above this speed [rad/s] (the identification's Coulomb smoothing)."""
FACTOR = 2.0
"""A twin's figure matches the real one within this factor."""
CORRELATION_BAND = 0.15
"""The J1/J3 correlation matches within this distance."""

FIGURES: dict[str, str] = {
    "tip_error_m": "tip error [m]",
    "tilt_mean_deg": "tilt, mean [deg]",
    "tilt_p95_deg": "tilt, 95th percentile [deg]",
    **{f"joint_std_j{j}_rad": f"joint std J{j} [rad]" for j in range(1, 5)},
    "corr_j1_j3": "J1/J3 correlation [-]",
    "pivot_std_m": "pivot std, largest axis [m]",
    **{f"dtau_j{j}_nm": f"mean abs delta tau per 8 ms J{j} [N m]" for j in range(1, 5)},
    **{f"torque_span_j{j}_nm": f"torque range (max - min) J{j} [N m]" for j in range(1, 5)},
    "j1_moving_share": "share of samples J1 moves [-]",
}
"""The figures, by key, with their labels and units."""


@dataclass(frozen=True)
class RunFigures:
    """The figures of one run or log.

    Attributes:
        values: :data:`FIGURES`' keys -> value.
        fell: The run fell (its figures cover it until then).
        duration_s: Time covered [s].
        label: What it is (a log's name, a run folder's key).
    """

    values: dict[str, float]
    fell: bool
    duration_s: float
    label: str = ""


def figures(t: np.ndarray, q: np.ndarray, v: np.ndarray, tau: np.ndarray, tip_error: np.ndarray,
            angle_deg: np.ndarray, pivot: np.ndarray) -> dict[str, float]:  # fmt: skip
    """The figures of one record (arrays per sample; q, v with the arm's 4 joints first)."""
    dt = float(np.median(np.diff(t))) if t.size > 1 else CONTROL_PERIOD
    step = max(1, int(round(CONTROL_PERIOD / dt)))  # a log is at 120 Hz already: 1
    dtau = np.abs(np.diff(tau[::step], axis=0)).mean(axis=0) if len(tau) > step else \
        np.full(4, np.nan)  # fmt: skip
    q4 = q[:, :4]
    out = {"tip_error_m": float(np.mean(tip_error)),
           "tilt_mean_deg": float(np.mean(angle_deg)),
           "tilt_p95_deg": float(np.percentile(angle_deg, 95)),
           **{f"joint_std_j{j + 1}_rad": float(q4[:, j].std()) for j in range(4)},
           "corr_j1_j3": float(np.corrcoef(q4[:, 0], q4[:, 2])[0, 1]),
           "pivot_std_m": float(pivot.std(axis=0).max()),
           **{f"dtau_j{j + 1}_nm": float(dtau[j]) for j in range(4)},
           **{f"torque_span_j{j + 1}_nm": float(np.ptp(tau[:, j])) for j in range(4)},
           "j1_moving_share": float(np.mean(np.abs(v[:, 0]) > MOVING))}  # fmt: skip
    return out


def log_statistics(name: str) -> RunFigures:
    """The figures of a shipped real log (``hold`` or ``eight``, its reference measured).

    The eight's tip error is over the window its reference plays (as the real page's 3.09e-2
    m); the hold's over the whole log.
    """
    ex = EXAMPLES[name]
    settings = ImportSettings(reference=str(ex.reference)) if ex.reference else ImportSettings()
    run = measure_log(read_log(ex.log), settings)
    r = run.record
    lo, hi = run.window_s
    inside = (r.t >= lo) & (r.t <= hi)
    err = np.linalg.norm(r.tip - r.tip_target, axis=1)
    values = figures(r.t, r.q, r.v, r.tau, err[inside], r.angle_deg, r.pivot)
    return RunFigures(values, False, float(r.t[-1] - r.t[0]), f"real {name}")


def run_statistics(folder) -> RunFigures:
    """The figures of a saved run folder (``pacro run-* --out`` or a sweep's ``--save-runs``)."""
    run = load_run(folder)
    a = run.arrays
    err = np.linalg.norm(a["tip"] - a["tip_target"], axis=1)
    values = figures(a["t"], a["q"], a["v"], a["tau"], err, a["angle_deg"], a["pivot"])
    return RunFigures(values, bool(run.summary.get("fell")), run.duration,
                      str(run.folder.name))  # fmt: skip


def compare(real: RunFigures, twins: list[RunFigures]) -> pd.DataFrame:
    """One row per figure: real, twin mean / min / max, ratio, and whether it matches.

    A figure matches when the twin's mean lies within :data:`FACTOR` of the real one (the
    J1/J3 correlation: within :data:`CORRELATION_BAND`).
    """
    rows = []
    for key, label in FIGURES.items():
        values = np.array([t.values[key] for t in twins], dtype=float)
        mean = float(np.nanmean(values)) if values.size else np.nan
        r = real.values[key]
        if key == "corr_j1_j3":
            ratio, ok = mean - r, abs(mean - r) <= CORRELATION_BAND
        else:
            ratio = mean / r if r else np.nan
            ok = bool(1.0 / FACTOR <= ratio <= FACTOR)
        rows.append({"figure": label, "real": r, "twin mean": mean,
                     "twin min": float(np.nanmin(values)) if values.size else np.nan,
                     "twin max": float(np.nanmax(values)) if values.size else np.nan,
                     "ratio": ratio, "matches": bool(ok)})  # fmt: skip
    return pd.DataFrame(rows)
