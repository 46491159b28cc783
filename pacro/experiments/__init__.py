"""Experiments: grids of closed-loop runs, executors (local pool, Dask), result store, report.

The judge (:mod:`pacro.experiments.judge`) is used as ``from pacro.experiments.judge import
judge``: its module and its function share the name, so the package re-exports only its
types and loaders.
"""

from .claims import Claim, check_claims, load_all, write_claims
from .compare import Comparison, compare, compare_frames, comparison_markdown, write_comparison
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
    sample_cells,
    setpoint_grid,
)
from .judge import (
    JudgeInputError,
    JudgeSet,
    JudgeVerdict,
    SliceVerdict,
    Thresholds,
    load_judge_set,
    load_thresholds,
    verdict_markdown,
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
    "compare_frames",
    "comparison_markdown",
    "JudgeInputError",
    "JudgeSet",
    "JudgeVerdict",
    "SliceVerdict",
    "Thresholds",
    "load_judge_set",
    "load_thresholds",
    "verdict_markdown",
    "sample_cells",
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
