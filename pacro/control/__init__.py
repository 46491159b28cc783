"""Control: Crocoddyl FDDP with log-barrier costs, MPC and preplanned MPC in closed loop."""

from .actuation import ACTUATIONS, ActuationModelSelection
from .barriers import ActivationModelLogBarrier, LogBarrier, barrier_value
from .budget import SolveCost
from .metrics import SETPOINT_WINDOW, Metrics, tracking_errors
from .mpc import MpcController, SolveStats
from .outcome import CRASH_TILT_DEG, MISS_ERROR_M, OUTCOMES, classify
from .output import save_run
from .plant import PUSH_BODIES, Disturbances, PlantSettings, Push, SensingSettings
from .preplan import Preplan, PreplanSettings, preplan
from .problem import CostWeights, ProblemFactory, ProblemSettings, upright_rotation
from .replay import load_settings, settings_from, settings_record
from .run import (
    CONTROLLERS,
    PreparedRun,
    RunConfig,
    RunResult,
    RunSettings,
    prepare,
    resolve_run,
    run,
)
from .settings import (
    PMPC_FORMULATIONS,
    STRATEGIES,
    ControllerSettings,
    MpcSettings,
    SolverSettings,
)
from .simulation import FALL_ANGLE_DEG, SimulationRecord, pendulum_angle_deg, simulate
from .strategy import BaselineStrategy, FastStrategy, Resolution, Strategy, get_strategy, resolve
from .tasks import CircleTask, FigureEightTask, FileTask, SetpointTask, SpiralTask, Task
from .trajectories import (
    Trajectory,
    circle,
    figure_eight,
    load_trajectory,
    setpoint,
    spiral,
)

__all__ = [
    "ACTUATIONS",
    "PUSH_BODIES",
    "Disturbances",
    "PlantSettings",
    "Push",
    "SensingSettings",
    "CONTROLLERS",
    "CRASH_TILT_DEG",
    "MISS_ERROR_M",
    "OUTCOMES",
    "classify",
    "FALL_ANGLE_DEG",
    "SETPOINT_WINDOW",
    "PMPC_FORMULATIONS",
    "STRATEGIES",
    "ActivationModelLogBarrier",
    "ActuationModelSelection",
    "BaselineStrategy",
    "ControllerSettings",
    "FastStrategy",
    "Resolution",
    "RunSettings",
    "SolverSettings",
    "Strategy",
    "get_strategy",
    "load_settings",
    "settings_from",
    "settings_record",
    "resolve",
    "resolve_run",
    "CircleTask",
    "CostWeights",
    "FigureEightTask",
    "FileTask",
    "LogBarrier",
    "Metrics",
    "MpcController",
    "MpcSettings",
    "Preplan",
    "PreparedRun",
    "PreplanSettings",
    "ProblemFactory",
    "ProblemSettings",
    "RunConfig",
    "RunResult",
    "SetpointTask",
    "SimulationRecord",
    "SolveCost",
    "SolveStats",
    "SpiralTask",
    "Task",
    "Trajectory",
    "barrier_value",
    "circle",
    "figure_eight",
    "load_trajectory",
    "pendulum_angle_deg",
    "prepare",
    "preplan",
    "run",
    "save_run",
    "setpoint",
    "simulate",
    "spiral",
    "tracking_errors",
    "upright_rotation",
]
