"""The survival sweep (issue 33, item 5): pacro's controllers on what the real arm may be.

Under ``--rig lab`` (the plant drawn per seed around the identified arm), each seed also
takes one stress case, in turn, of :data:`STRESS_CASES`: what the plant is and the controller
does not know. The tasks are the rig's four (hold, headline, circle, spiral) and the lab's
eight (the lab's configuration and pendulum, one play), by PMPC, MPC and LQR.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..exceptions import ParameterError, UnknownNameError
from ..models import LAB_PENDULUM
from .grid import RunSpec
from .rig import rig_fields, rig_tasks

SURVIVAL_CONTROLLERS: tuple[str, ...] = ("pmpc", "mpc", "lqr")

STRESS_CASES: dict[str, dict] = {
    "the drawn plant": {},
    "rotor inertia unmodelled (the draw's, 1x)": {"settings": (("friction", "none"),)},
    "rotor inertia unmodelled, 0.5x": {"settings": (("friction", "none"),
                                                    ("plant_armature_scale", 0.5))},
    "rotor inertia unmodelled, 1.5x": {"settings": (("friction", "none"),
                                                    ("plant_armature_scale", 1.5))},
    "rotor inertia modelled, the plant's 0.5x": {"settings": (("plant_armature_scale", 0.5),)},
    "rotor inertia modelled, the plant's 1.5x": {"settings": (("plant_armature_scale", 1.5),)},
    "a uniform plant armature 0.1": {"settings": (("plant_armature", 0.1),)},
    "the identified file in the plant only": {"settings": (("friction", "none"),
                                                           ("plant_friction", "lab-wam"))},
    "pendulum 20 % lighter": {"plant_pendulum_mass": 0.4},
    "pendulum 20 % heavier": {"plant_pendulum_mass": 0.6},
    "marker noise 5 mm": {"marker_noise": 0.005},
    "the rig's pendulum": {"settings": tuple(LAB_PENDULUM.items())},
}  # fmt: skip
"""One thing the controller does not know, per case (RunSpec changes; ``settings`` by option
name). "Unmodelled": the controller's model has no rotor inertia (``--friction none``) while
the plant has the drawn one, scaled per joint; "modelled": the controller has the identified
arm's (the rig's default) and the plant's is scaled; the uniform 0.1 kg m^2 is the issue's."""


def _tasks() -> dict[str, dict]:
    tasks = dict(rig_tasks())
    tasks["eight"] = {"task": "reference", "reference": "example:eight", "loops": 1,
                      "configuration": "lab"}  # fmt: skip
    return tasks


SURVIVAL_TASKS: tuple[str, ...] = ("hold", "headline", "circle", "spiral", "eight")


TUNINGS: tuple[str, ...] = ("estimator_disturbance_rate", "estimator_armature")
"""The estimator's own settings a survival sweep may set on every run (by option name)."""


def survival_spec(task: str, controller: str, seed: int,
                  tuning: Mapping[str, float] | None = None) -> RunSpec:  # fmt: skip
    """The run of ``seed`` (its stress case: ``seed`` mod the number of cases).

    Args:
        task: One of :data:`SURVIVAL_TASKS`.
        controller: One of :data:`SURVIVAL_CONTROLLERS`.
        seed: The plant's and the sensors' seed.
        tuning: Estimator settings of :data:`TUNINGS` on every run, by option name (the
            controller's side: none is a plant's parameter).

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
    for name, value in (tuning or {}).items():
        if name not in TUNINGS:
            raise UnknownNameError("survival tuning", name, TUNINGS)
        settings[name] = float(value)
    fields.update({k: v for k, v in case.items() if k != "settings"})
    return RunSpec(controller=controller, noise_seed=seed, **tasks[task], **fields,
                   settings=tuple(settings.items()))  # fmt: skip


def stress_case(seed: int) -> str:
    """The stress case of ``seed``."""
    return list(STRESS_CASES)[seed % len(STRESS_CASES)]


LAB_COMBINATION: dict[str, str] = {"controller": "lqr", "estimator": "luenberger"}
"""The lab's own combination in pacro's terms: the LQR with the lab's observer."""
LAB_COMBINATION_PLANTS = 6
"""Drawn plants (seeds 0 ..) the lab's combination holds on, with no stress case."""


def lab_combination_specs(plants: int = LAB_COMBINATION_PLANTS) -> list[RunSpec]:
    """The lab's combination (:data:`LAB_COMBINATION`) on the hold under the rig.

    One run per drawn plant, no stress case: item 5's "the lab's own combination balances the
    hold".
    """
    fields = rig_fields("lab")
    fields.update(LAB_COMBINATION)
    return [RunSpec(noise_seed=seed, **rig_tasks()["hold"], **fields) for seed in range(plants)]


def is_lab_combination(estimator: object) -> bool:
    """Whether a record's estimator marks it as a run of the lab's combination."""
    return estimator == LAB_COMBINATION["estimator"]


def survival_grid(plants: int = 24, controllers: Sequence[str] = SURVIVAL_CONTROLLERS,
                  tasks: Sequence[str] | None = None,
                  tuning: Mapping[str, float] | None = None) -> list[RunSpec]:  # fmt: skip
    """``plants`` seeds x tasks x controllers, and the lab's combination on the hold.

    Each stress case twice by default (360 runs); where the hold and the LQR are among them,
    :func:`lab_combination_specs` on the first plants too (at most
    :data:`LAB_COMBINATION_PLANTS`; 366 runs by default).

    Raises:
        ParameterError: ``plants`` < 1.
    """
    if not (isinstance(plants, int) and plants >= 1):
        raise ParameterError("plants", plants, "an integer >= 1")
    names = tuple(_tasks()) if tasks is None else tuple(tasks)
    specs = [survival_spec(t, c, s, tuning) for s in range(plants) for t in names
             for c in controllers]  # fmt: skip
    if "hold" in names and LAB_COMBINATION["controller"] in controllers:
        specs += lab_combination_specs(min(plants, LAB_COMBINATION_PLANTS))
    return specs
