"""The survival sweep (issue 33, item 5): pacro's controllers on what the real arm may be.

Under ``--rig lab`` (the plant drawn per seed around the identified arm), each seed also
takes one stress case, in turn, of :data:`STRESS_CASES`: what the plant is and the controller
does not know. The tasks are the rig's four (hold, headline, circle, spiral) and the lab's
eight (the lab's configuration and pendulum, one play), by PMPC, MPC and LQR.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..exceptions import ParameterError, UnknownNameError
from ..models import LAB_PENDULUM
from .grid import RunSpec
from .rig import rig_fields, rig_tasks

SURVIVAL_CONTROLLERS: tuple[str, ...] = ("pmpc", "mpc", "lqr")

STRESS_CASES: dict[str, dict] = {
    "the drawn plant": {},
    "rotor inertia unmodelled (the draw's, 1x)": {"settings": (("friction", "none"),)},
    "rotor inertia unmodelled, 0.5x": {"settings": (("friction", "none"),
                                                    ("plant_armature", 0.16))},
    "rotor inertia unmodelled, 1.5x": {"settings": (("friction", "none"),
                                                    ("plant_armature", 0.45))},
    "a uniform plant armature 0.1": {"settings": (("plant_armature", 0.1),)},
    "the identified file in the plant only": {"settings": (("friction", "none"),
                                                           ("plant_friction", "lab-wam"))},
    "pendulum 20 % lighter": {"plant_pendulum_mass": 0.4},
    "pendulum 20 % heavier": {"plant_pendulum_mass": 0.6},
    "marker noise 5 mm": {"marker_noise": 0.005},
    "the rig's pendulum": {"settings": tuple(LAB_PENDULUM.items())},
}  # fmt: skip
"""One thing the controller does not know, per case (RunSpec changes; ``settings`` by option
name). The uniform armatures stand for the identified 0.06-0.41 kg m^2 (mean 0.2) scaled."""


def _tasks() -> dict[str, dict]:
    tasks = dict(rig_tasks())
    tasks["eight"] = {"task": "reference", "reference": "example:eight", "loops": 1,
                      "configuration": "lab"}  # fmt: skip
    return tasks


def survival_spec(task: str, controller: str, seed: int) -> RunSpec:
    """The run of ``seed`` (its stress case: ``seed`` mod the number of cases).

    Raises:
        UnknownNameError: Unknown task or controller.
    """
    tasks = _tasks()
    if task not in tasks:
        raise UnknownNameError("survival task", task, tuple(tasks))
    if controller not in SURVIVAL_CONTROLLERS:
        raise UnknownNameError("survival controller", controller, SURVIVAL_CONTROLLERS)
    case = STRESS_CASES[stress_case(seed)]
    fields = rig_fields("lab")
    settings = dict(fields.pop("settings", ()))
    if task == "eight":  # the lab's pendulum on the lab's eight, as the judge's rig slice
        settings.update(LAB_PENDULUM)
    settings.update(dict(case.get("settings", ())))
    fields.update({k: v for k, v in case.items() if k != "settings"})
    return RunSpec(controller=controller, noise_seed=seed, **tasks[task], **fields,
                   settings=tuple(settings.items()))  # fmt: skip


def stress_case(seed: int) -> str:
    """The stress case of ``seed``."""
    return list(STRESS_CASES)[seed % len(STRESS_CASES)]


def survival_grid(plants: int = 20, controllers: Sequence[str] = SURVIVAL_CONTROLLERS,
                  tasks: Sequence[str] | None = None) -> list[RunSpec]:  # fmt: skip
    """``plants`` seeds x tasks x controllers (300 runs by default).

    Raises:
        ParameterError: ``plants`` < 1.
    """
    if not (isinstance(plants, int) and plants >= 1):
        raise ParameterError("plants", plants, "an integer >= 1")
    names = tuple(_tasks()) if tasks is None else tuple(tasks)
    return [survival_spec(t, c, s) for s in range(plants) for t in names for c in controllers]
