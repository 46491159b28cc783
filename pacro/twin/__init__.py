"""The twin of the lab's rig, judged on the real arm's logs.

:mod:`.plan`: pacro's plan of the lab's eight beside the lab's logged plan.
"""

from .plan import (
    LAB_PLAN_LOOPS,
    PlanComparison,
    compare_plans,
    lab_eight_config,
    lab_eight_plan,
    lab_eight_task,
    read_lab_plan,
)

__all__ = [
    "LAB_PLAN_LOOPS",
    "PlanComparison",
    "compare_plans",
    "lab_eight_config",
    "lab_eight_plan",
    "lab_eight_task",
    "read_lab_plan",
]
