"""The controllers pacro knows, by name: one line each, and the inputs their builders take.

A new controller is one module (a class with ``reset``, ``step`` and ``stats``:
:class:`~pacro.control.controller.Controller`, and a builder taking
:class:`ControllerInputs`) plus one line in :data:`CONTROLLERS`; ``--controller``, the sweeps
and the run configuration read this registry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._registry import lookup
from ..tasks.trajectories import Trajectory
from .controller import Controller
from .lab_lqr import LabLqrController, lab_plan_formulation
from .lqr import LqrController
from .mpc import MpcController
from .preplan import Preplan, PreplanSettings
from .problem import ProblemFactory, ProblemSettings
from .settings import ControllerSettings


@dataclass(frozen=True)
class ControllerInputs:
    """What a run has built when it builds its controller.

    Attributes:
        factory: The online problems' factory (the planner's model, initial state, limits).
        target: The task's tip target per simulation step.
        settings: The online controller's settings, resolved.
        plan: The offline plan (controllers that use one), else ``None``.
        plan_settings: Its settings, else ``None``.
        torque_limits: The arm's torque limits [N m].
    """

    factory: ProblemFactory
    target: Trajectory
    settings: ControllerSettings
    plan: Preplan | None
    plan_settings: PreplanSettings | None
    torque_limits: np.ndarray  # [N m]


@dataclass(frozen=True)
class ControllerEntry:
    """A registered controller.

    Attributes:
        build: Builds it from the run's inputs.
        preplan: It runs along an offline FDDP plan (made before the loop).
        plan_formulation: Its own plan, ``(setpoint, period [s]) -> (plan settings,
            problem settings)`` (``None``: the strategy's plan).
    """

    build: Callable[[ControllerInputs], Controller]
    preplan: bool
    plan_formulation: Callable[[bool, float], tuple[PreplanSettings, ProblemSettings]] | None \
        = None  # fmt: skip


def _mpc(inputs: ControllerInputs) -> MpcController:
    plan = inputs.plan
    if plan is None:
        return MpcController(inputs.factory, inputs.target, inputs.settings)
    return MpcController(inputs.factory, plan.tip, inputs.settings, angle_profile=plan.rotation,
                         state_plan=plan.states)  # fmt: skip


def _lqr(inputs: ControllerInputs) -> LqrController:
    return LqrController(inputs.plan, inputs.plan_settings.node_dt, inputs.torque_limits)


def _lab_lqr(inputs: ControllerInputs) -> LabLqrController:
    s = inputs.settings
    return LabLqrController(inputs.plan, s.factor, s.sim_dt, inputs.torque_limits)


CONTROLLERS: dict[str, ControllerEntry] = {
    "pmpc": ControllerEntry(_mpc, preplan=True),  # MPC within the plan's tilt bounds
    "mpc": ControllerEntry(_mpc, preplan=False),
    "lqr": ControllerEntry(_lqr, preplan=True),  # the lab's: the plan's torques and gains
    # the lab's as it ran: its own plan and weights, a torque per control tick (f steps)
    "lab-lqr": ControllerEntry(_lab_lqr, preplan=True, plan_formulation=lab_plan_formulation),
}
"""Controllers by name."""


def get_controller(name: str) -> ControllerEntry:
    """The registered controller ``name``.

    Raises:
        UnknownNameError: No such controller (lists them).
    """
    return lookup(CONTROLLERS, "controller", name)


def uses_plan(name: str) -> bool:
    """The controller ``name`` runs along an offline plan."""
    return get_controller(name).preplan
