"""pacro's plan of the lab's eight beside the plan the lab logged on the real WAM.

The lab's LQR (``--controller lab-lqr``) plans the whole task once; its plan of the eight,
as it ran on the real arm, is shipped with the logs (``solver_results.npy``: the arm torques
of its 8999 nodes of 8 ms, in the lab's joint convention). :func:`lab_eight_plan` makes
pacro's plan of the same task (the eight played 6 times, the rig's pendulum, the lab's hold
posture, from the real log's first sample) and :func:`compare_plans` says how far apart the
torques are.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..control import RunConfig, prepare
from ..control.preplan import Preplan
from ..exceptions import LogFileError
from ..logs import EXAMPLES, read_log, start_state
from ..models import LAB_PENDULUM, ModelOptions, get_conventions
from ..tasks import FileTask

LAB_PLAN_LOOPS = 6
"""Plays of the eight in the lab's logged plan (8999 nodes of 8 ms: 6 x 1500, one fewer)."""


@dataclass(frozen=True)
class PlanComparison:
    """Two plans' arm torques, node by node.

    Attributes:
        nodes: Nodes compared (the shorter plan's).
        rms_theirs_nm: RMS torque of the reference plan over all joints [N m].
        rms_difference_nm: RMS of the difference over all joints [N m].
        per_joint_rms_theirs_nm: Per joint J1..J4 [N m].
        per_joint_rms_difference_nm: Per joint J1..J4 [N m].
    """

    nodes: int
    rms_theirs_nm: float
    rms_difference_nm: float
    per_joint_rms_theirs_nm: tuple[float, ...] = field(default=())
    per_joint_rms_difference_nm: tuple[float, ...] = field(default=())

    @property
    def ratio(self) -> float:
        """RMS difference over the reference's RMS torque [-]."""
        return self.rms_difference_nm / self.rms_theirs_nm


def read_lab_plan(path: str | Path) -> np.ndarray:
    """The arm torques of a plan the lab logged (``solver_results.npy``), in pacro's joints.

    Raises:
        LogFileError: Missing, not an N x 4 (or wider) array, or not finite.
    """
    path = Path(path)
    try:
        us = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise LogFileError(str(path), f"not a readable .npy plan ({e})") from e
    if us.ndim != 2 or us.shape[1] < 4 or us.shape[0] < 1:
        raise LogFileError(str(path), f"a plan is N x 4 torques, got shape {us.shape}")
    if not np.all(np.isfinite(us[:, :4])):
        raise LogFileError(str(path), "NaN or infinite torque")
    return get_conventions("lab-wam").joints(us[:, :4])


def compare_plans(ours: np.ndarray, theirs: np.ndarray) -> PlanComparison:
    """The arm torques of two plans (nodes x >= 4), over the nodes both have."""
    n = min(len(ours), len(theirs))
    a, b = np.asarray(ours, dtype=float)[:n, :4], np.asarray(theirs, dtype=float)[:n, :4]
    d = a - b
    return PlanComparison(n, float(np.sqrt(np.mean(b**2))), float(np.sqrt(np.mean(d**2))),
                          tuple(float(v) for v in np.sqrt(np.mean(b**2, axis=0))),
                          tuple(float(v) for v in np.sqrt(np.mean(d**2, axis=0))))  # fmt: skip


def lab_eight_config(**changes: object) -> RunConfig:
    """The lab's LQR on the lab's eight: the rig's pendulum and posture, the log's start."""
    start = start_state(read_log(EXAMPLES["eight"].log), "lab")
    model = ModelOptions(**LAB_PENDULUM)
    return RunConfig(**{"controller": "lab-lqr", "configuration": "lab", "duration": 1.0,
                        "initial_q": start, "model": model, **changes})  # fmt: skip


def lab_eight_task(loops: int = LAB_PLAN_LOOPS) -> FileTask:
    """The lab's eight as its reference file plays it ``loops`` times."""
    return FileTask(str(EXAMPLES["eight"].reference), relative=True, format="lab-wam",
                    loops=loops)  # fmt: skip


def lab_eight_plan(config: RunConfig | None = None) -> Preplan:
    """Pacro's plan of the lab's eight (by default :func:`lab_eight_config`)."""
    return prepare(lab_eight_task(), config or lab_eight_config()).plan
