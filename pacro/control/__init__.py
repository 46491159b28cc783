"""Control: Crocoddyl FDDP with log-barrier costs; MPC, preplanned MPC and LQR in closed loop.

Solving (problem, barriers, actuation, budget, preplan, mpc, lqr, strategy, settings), the
controllers' registry (:data:`CONTROLLERS`, :class:`Controller`) and the orchestration of a
run (:func:`run`, :func:`prepare`, :func:`simulate`, settings records). The plant side of the
loop is :mod:`pacro.rig`, the tasks :mod:`pacro.tasks`, the run folder :mod:`pacro.runs`;
the names a run's configuration is made of are re-exported here for convenience.
"""

from ..rig import PUSH_BODIES, Disturbances, PlantSettings, Push, SensingSettings
from ..runs import (
    FALL_ANGLE_DEG,
    SETPOINT_WINDOW,
    Metrics,
    SimulationRecord,
    classify,
    pendulum_angle_deg,
    save_run,
    tracking_errors,
)
from ..tasks import (
    CircleTask,
    FigureEightTask,
    FileTask,
    SetpointTask,
    SpiralTask,
    Task,
    Trajectory,
    circle,
    figure_eight,
    load_trajectory,
    setpoint,
    spiral,
)
from .actuation import ACTUATIONS, ActuationModelSelection
from .barriers import ActivationModelLogBarrier, LogBarrier, barrier_value
from .budget import SolveCost
from .controller import Controller, SolveStats
from .controllers import CONTROLLERS, ControllerEntry, ControllerInputs, get_controller
from .lqr import LqrController
from .mpc import MpcController
from .preplan import Preplan, PreplanSettings, preplan
from .problem import CostWeights, ProblemFactory, ProblemSettings, upright_rotation
from .replay import load_settings, settings_from, settings_record
from .run import (
    PreparedRun,
    RunConfig,
    RunResult,
    RunSettings,
    build_models,
    format_summary,
    measure_run,
    prepare,
    resolve_run,
    resolved_plant,
    run,
)
from .settings import (
    PMPC_FORMULATIONS,
    STRATEGIES,
    ControllerSettings,
    MpcSettings,
    SolverSettings,
)
from .simulation import simulate
from .strategy import BaselineStrategy, FastStrategy, Resolution, Strategy, get_strategy, resolve

__all__ = [
    "ACTUATIONS",
    "CONTROLLERS",
    "FALL_ANGLE_DEG",
    "PMPC_FORMULATIONS",
    "PUSH_BODIES",
    "SETPOINT_WINDOW",
    "STRATEGIES",
    "ActivationModelLogBarrier",
    "ActuationModelSelection",
    "BaselineStrategy",
    "CircleTask",
    "Controller",
    "ControllerEntry",
    "ControllerInputs",
    "ControllerSettings",
    "CostWeights",
    "Disturbances",
    "FastStrategy",
    "FigureEightTask",
    "FileTask",
    "LogBarrier",
    "LqrController",
    "Metrics",
    "MpcController",
    "MpcSettings",
    "PlantSettings",
    "PreparedRun",
    "Preplan",
    "PreplanSettings",
    "ProblemFactory",
    "ProblemSettings",
    "Push",
    "Resolution",
    "RunConfig",
    "RunResult",
    "RunSettings",
    "SensingSettings",
    "SetpointTask",
    "SimulationRecord",
    "SolveCost",
    "SolveStats",
    "SolverSettings",
    "SpiralTask",
    "Strategy",
    "Task",
    "Trajectory",
    "barrier_value",
    "build_models",
    "resolved_plant",
    "circle",
    "classify",
    "figure_eight",
    "format_summary",
    "get_controller",
    "get_strategy",
    "load_settings",
    "load_trajectory",
    "pendulum_angle_deg",
    "prepare",
    "preplan",
    "resolve",
    "resolve_run",
    "measure_run",
    "run",
    "save_run",
    "settings_from",
    "settings_record",
    "setpoint",
    "simulate",
    "spiral",
    "tracking_errors",
    "upright_rotation",
]
