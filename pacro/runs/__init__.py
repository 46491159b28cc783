"""The run folder: what a run records, how it is measured and judged, and how it is saved.

Below :mod:`pacro.control`, for simulated runs and real robot logs alike: the record
(:class:`SimulationRecord`), the metrics (:class:`Metrics`), the outcome
(:func:`classify`), the folder's ``summary.json`` and ``run.npz`` (:func:`write_summary`,
:func:`write_arrays`, :func:`load_run`), its plots and its page (``index.html``).
"""

from .folder import RunData, load_run, write_arrays, write_summary
from .metrics import SETPOINT_WINDOW, Metrics, tracking_errors
from .outcome import CRASH_TILT_DEG, FAILED_OUTCOMES, MISS_ERROR_M, OUTCOMES, classify
from .page import write_run_page
from .plots import plot_record, plot_run
from .record import FALL_ANGLE_DEG, RunLike, SimulationRecord, pendulum_angle_deg
from .save import save_run

__all__ = [
    "CRASH_TILT_DEG",
    "FAILED_OUTCOMES",
    "FALL_ANGLE_DEG",
    "MISS_ERROR_M",
    "OUTCOMES",
    "SETPOINT_WINDOW",
    "Metrics",
    "RunData",
    "RunLike",
    "SimulationRecord",
    "classify",
    "load_run",
    "pendulum_angle_deg",
    "plot_record",
    "plot_run",
    "save_run",
    "tracking_errors",
    "write_arrays",
    "write_run_page",
    "write_summary",
]
