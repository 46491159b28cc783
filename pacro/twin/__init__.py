"""The twin of the lab's rig, judged on the real arm's logs.

:mod:`.plan`: pacro's plan of the lab's eight beside the lab's logged plan.
:mod:`.statistics`: the figures a real log and a twin run are compared on.
:mod:`.calibrate`: the twin's unknowns calibrated on the real hold.
:mod:`.page`: the page of ``pacro twin``.
"""

from .calibrate import Candidate, best, candidates, score
from .page import twin_page, write_twin_page
from .plan import (
    LAB_PLAN_LOOPS,
    PlanComparison,
    compare_plans,
    lab_eight_config,
    lab_eight_plan,
    lab_eight_task,
    read_lab_plan,
)
from .statistics import FIGURES, RunFigures, compare, log_statistics, run_statistics

__all__ = [
    "FIGURES",
    "LAB_PLAN_LOOPS",
    "Candidate",
    "PlanComparison",
    "RunFigures",
    "best",
    "candidates",
    "compare",
    "compare_plans",
    "lab_eight_config",
    "lab_eight_plan",
    "lab_eight_task",
    "log_statistics",
    "read_lab_plan",
    "run_statistics",
    "score",
    "twin_page",
    "write_twin_page",
]
