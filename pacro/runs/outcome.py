"""How a run ended, by one rule used everywhere a run is judged.

- ``fell``: the pendulum tilted past the fall angle (45 deg by default) or the simulation
  became unstable;
- ``crashed``: a setpoint run whose mean tilt over the evaluation window (the last 0.6 s)
  exceeds :data:`CRASH_TILT_DEG`, the report's own crash rule; paths tilt as part of their
  motion, so they are never ``crashed`` (their mean tilt is reported beside the plan's);
- ``missed``: balanced, but the mean tip error over the evaluation window exceeds
  :data:`MISS_ERROR_M`;
- ``balanced``: none of these.

Run printouts, exit codes (``fell`` and ``crashed`` exit 1), summaries, sweep records and the
sweep pages (report, compare, claims) all call :func:`classify`.
"""

from __future__ import annotations

import math

CRASH_TILT_DEG = 10.0
"""The report's crash rule: a mean tilt above 10 deg over the evaluation window [deg]."""

MISS_ERROR_M = 0.05
"""A balanced run whose mean tip error over the evaluation window exceeds 5 cm missed [m]."""

OUTCOMES: tuple[str, ...] = ("balanced", "missed", "crashed", "fell")
"""Every outcome, from best to worst (a sweep adds ``failed``: the run raised or died)."""

FAILED_OUTCOMES: tuple[str, ...] = ("crashed", "fell")
"""Outcomes where balancing failed: ``pacro run-*`` exits 1."""


def classify(fell: bool, task_kind: str, window_tilt_deg: float, window_error_m: float) -> str:
    """The outcome of a run.

    Args:
        fell: The pendulum fell or the simulation became unstable.
        task_kind: ``"setpoint"`` or ``"path"``.
        window_tilt_deg: Mean absolute tilt over the evaluation window [deg].
        window_error_m: Mean tip error over the evaluation window [m].
    """
    if fell:
        return "fell"
    if task_kind == "setpoint" and not window_tilt_deg <= CRASH_TILT_DEG:  # NaN: crashed
        return "crashed"
    if not (math.isfinite(window_error_m) and window_error_m <= MISS_ERROR_M):
        return "missed"
    return "balanced"
