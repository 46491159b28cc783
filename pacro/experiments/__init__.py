"""Experiments: grids of closed-loop runs, executors (local pool, Dask), result store, report."""

from .claims import Claim, check_claims, load_all, write_claims
from .compare import Comparison, compare, comparison_markdown, write_comparison
from .executors import DaskExecutor, Executor, LocalExecutor, available_cores
from .grid import (
    PATH_SHAPES,
    PLANES,
    REPORT_FACTORS,
    REPORT_HORIZONS,
    REPORT_SETPOINTS,
    TASK_KINDS,
    RunSpec,
    path_grid,
    setpoint_grid,
)
from .probe import host_probe_ms
from .record import STATUSES, execute, failed_record, flatten, ok_record
from .report import cell_table, falls_table, heatmap_png, write_report
from .rig import rig_grid
from .rig_page import render_rig_page, write_rig_page
from .robustness import (
    BASE_TASKS,
    PushResult,
    push_search,
    robustness_grid,
    robustness_markdown,
    robustness_tables,
)
from .store import ResultStore
from .sweep import SweepPlan, plan_sweep, run_sweep

__all__ = [
    "rig_grid",
    "render_rig_page",
    "write_rig_page",
    "compare",
    "comparison_markdown",
    "write_comparison",
    "PATH_SHAPES",
    "PLANES",
    "BASE_TASKS",
    "REPORT_FACTORS",
    "REPORT_HORIZONS",
    "REPORT_SETPOINTS",
    "STATUSES",
    "TASK_KINDS",
    "Comparison",
    "DaskExecutor",
    "Executor",
    "LocalExecutor",
    "ResultStore",
    "RunSpec",
    "SweepPlan",
    "PushResult",
    "push_search",
    "robustness_grid",
    "robustness_markdown",
    "robustness_tables",
    "Claim",
    "check_claims",
    "load_all",
    "write_claims",
    "available_cores",
    "cell_table",
    "execute",
    "failed_record",
    "falls_table",
    "flatten",
    "heatmap_png",
    "host_probe_ms",
    "ok_record",
    "path_grid",
    "plan_sweep",
    "run_sweep",
    "setpoint_grid",
    "write_report",
]
