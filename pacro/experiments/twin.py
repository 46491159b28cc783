"""The twin's runs: the lab's two real tasks under the rig, one sampled plant per seed.

Each task as the real arm did it (``shared/data/lab-real-wam``): the hold (40 s at the lab's
posture) and the lab's eight (its reference played 6 times, 72 s, beyond the real log's
65 s), with the rig's pendulum (:data:`~pacro.models.LAB_PENDULUM`) under ``--rig lab``,
whose plant is drawn per seed from the real arm's identified intervals and stated ranges
(:mod:`pacro.rig.uncertainty`). The lab's own controller runs with its observer
(``lab-lqr`` + ``luenberger``: the validation of the twin); pacro's controllers with the EKF
(``pmpc``, ``mpc``, ``lqr``: the predictions). Runs start at the lab configuration's posture,
the real hold's.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..exceptions import ParameterError, UnknownNameError
from ..models import LAB_PENDULUM
from .grid import RunSpec
from .rig import rig_fields

TWIN_TASKS: dict[str, dict] = {
    "hold": {"task": "setpoint", "direction": "x", "distance": 0.0, "orientation": -1,
             "duration": 40.0},
    "eight": {"task": "reference", "reference": "example:eight", "loops": 6},
}  # fmt: skip
"""The real logs' tasks as run specs (the eight's duration is its reference's)."""

TWIN_CONTROLLERS: dict[str, str] = {"lab-lqr": "luenberger", "pmpc": "ekf", "mpc": "ekf",
                                    "lqr": "ekf"}  # fmt: skip
"""Controllers of the twin and the estimator each runs with (the lab's: its observer)."""


def twin_spec(task: str, controller: str, seed: int, **changes: object) -> RunSpec:
    """One twin run: ``task`` of :data:`TWIN_TASKS` by ``controller`` on the plant of ``seed``.

    Raises:
        UnknownNameError: Unknown task or controller.
    """
    if task not in TWIN_TASKS:
        raise UnknownNameError("twin task", task, tuple(TWIN_TASKS))
    if controller not in TWIN_CONTROLLERS:
        raise UnknownNameError("twin controller", controller, tuple(TWIN_CONTROLLERS))
    fields = rig_fields("lab")
    pendulum = tuple((k, v) for k, v in LAB_PENDULUM.items())
    settings = tuple(fields.pop("settings", ())) + pendulum
    fields.update(estimator=TWIN_CONTROLLERS[controller], noise_seed=seed)
    fields.update(changes)
    extra = tuple(fields.pop("settings", ()))
    return RunSpec(configuration="lab", controller=controller, **TWIN_TASKS[task], **fields,
                   settings=settings + extra)  # fmt: skip


def twin_grid(plants: int = 10, controllers: Sequence[str] = ("lab-lqr",),
              tasks: Sequence[str] = tuple(TWIN_TASKS)) -> list[RunSpec]:  # fmt: skip
    """``plants`` sampled plants (seeds 0, 1, ...) x ``tasks`` x ``controllers``.

    Raises:
        ParameterError: ``plants`` < 1.
        UnknownNameError: Unknown task or controller.
    """
    if not (isinstance(plants, int) and plants >= 1):
        raise ParameterError("plants", plants, "an integer >= 1")
    return [twin_spec(t, c, s) for s in range(plants) for t in tasks for c in controllers]
