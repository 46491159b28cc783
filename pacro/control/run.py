"""One closed-loop experiment: model, task, (pre)planning, controller, MuJoCo, metrics."""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError, UnreachableTargetError
from ..models import ModelOptions, get_configuration, load_mujoco, load_pinocchio, preset_params
from .metrics import Metrics, solve_metrics, torque_metrics, tracking_errors
from .mpc import MpcController, MpcSettings
from .plant import Disturbances, PlantSettings, SensingSettings
from .preplan import Preplan, PreplanSettings, preplan
from .problem import CostWeights, ProblemFactory, ProblemSettings
from .simulation import FALL_ANGLE_DEG, SimulationRecord, simulate
from .tasks import SetpointTask, Task

log = logging.getLogger(__name__)

CONTROLLERS: tuple[str, ...] = ("pmpc", "mpc")


@dataclass(frozen=True)
class RunConfig:
    """Settings of one run.

    Attributes:
        configuration: Named initial configuration (its mount selects the model).
        preset: Model preset (``"default"`` or ``"report"``).
        controller: ``"pmpc"`` (preplanned MPC) or ``"mpc"``.
        mpc: Receding-horizon settings (horizon, factor, strategy, ...). Plain MPC on a path
            with the fast strategy and no explicit tail gets a stretched horizon (it has no
            plan to look ahead with).
        preplan: Offline plan settings (PMPC only). ``None``: the report's choice for the
            task (setpoints: velocity penalty 0.5, crop at step 1500; paths: neither).
        weights: Cost weights; ``None``: those of ``mpc.problem`` if it is given, else
            :meth:`CostWeights.setpoint` for plain MPC on a setpoint and
            :meth:`CostWeights.tracking` otherwise (:meth:`CostWeights.smooth_tracking`
            where :attr:`MpcSettings.smooth`).
        preplan_weights: Cost weights of the offline plan; ``None``:
            :meth:`CostWeights.setpoint` for setpoints (a gentle plan that the velocity
            penalty smooths further), :meth:`CostWeights.tracking` for paths (their
            ``smooth_`` versions where :attr:`MpcSettings.smooth`).
        duration: Simulated time [s] (a file task uses the file's duration).
        fall_angle_deg: Tilt that counts as a fall [deg].
        model: Model options (pendulum, torque limits, friction) of planner and plant alike.
        plant: How the simulated robot differs from the planner's model.
        sensing: What the controller reads instead of MuJoCo's exact state.
        disturbances: Actuation delay and pushes.
    """

    configuration: str = "rotated"
    preset: str = "default"
    controller: str = "pmpc"
    mpc: MpcSettings = field(default_factory=MpcSettings)
    preplan: PreplanSettings | None = None
    weights: CostWeights | None = None
    preplan_weights: CostWeights | None = None
    duration: float = 6.0  # [s]
    fall_angle_deg: float = FALL_ANGLE_DEG  # [deg]
    model: ModelOptions = field(default_factory=ModelOptions)
    plant: PlantSettings = field(default_factory=PlantSettings)
    sensing: SensingSettings = field(default_factory=SensingSettings)
    disturbances: Disturbances = field(default_factory=Disturbances)

    def __post_init__(self) -> None:
        get_configuration(self.configuration)
        if self.controller not in CONTROLLERS:
            raise UnknownNameError("controller", self.controller, CONTROLLERS)
        if not (is_finite(self.duration) and self.duration > 0):
            raise ParameterError("duration", self.duration, "a finite number > 0 [s]")
        if not (is_finite(self.fall_angle_deg) and 0 < self.fall_angle_deg <= 180):
            raise ParameterError("fall_angle_deg", self.fall_angle_deg, "in (0, 180] [deg]")


@dataclass(frozen=True)
class RunResult:
    """Outcome of a run: data, figures, timings and status.

    Attributes:
        task: The task.
        config: The settings.
        record: Everything recorded at each MuJoCo step.
        metrics: Errors and solver timings.
        preplan_time_s: Wall time of the offline FDDP plan [s] (0 for plain MPC).
        preplan: The plan (PMPC only).
        fell: The pendulum fell or the simulation became unstable.
        reason: Why the run stopped early ("" if it completed).
        wall_time_s: Wall time of the whole run [s].
        torque_limits: Arm torque limits of the model [N m].
    """

    task: Task
    config: RunConfig
    record: SimulationRecord
    metrics: Metrics
    preplan_time_s: float
    preplan: Preplan | None
    fell: bool
    reason: str
    wall_time_s: float
    torque_limits: tuple[float, ...] = ()

    @property
    def passed(self) -> bool:
        """The run completed without a fall."""
        return not self.fell

    def summary(self) -> dict:
        """The figures and every setting, JSON-ready."""
        m = asdict(self.metrics)
        return {
            "task": type(self.task).__name__.removesuffix("Task").lower(),
            "task_settings": {k: v for k, v in asdict(self.task).items() if k != "kind"},
            **m,
            "fell": self.fell,
            "reason": self.reason,
            "preplan_time_s": self.preplan_time_s,
            "simulated_time_s": float(self.record.t.size * self.config.mpc.sim_dt),
            "wall_time_s": self.wall_time_s,
            "settings": asdict(self.config),
            "torque_limits": list(self.torque_limits),
        }


def _weights(task: Task, config: RunConfig, smooth: bool) -> CostWeights:
    if config.weights is not None:
        return config.weights
    if config.mpc.problem is not None:  # an explicit formulation brings its own weights
        return config.mpc.problem.weights
    if config.controller == "mpc" and isinstance(task, SetpointTask):
        # An acceleration cost about zero slows plain MPC's approach to the setpoint: the
        # median final error of experiment 1's cells grows up to 10x (it keeps no falls).
        return CostWeights.setpoint()
    return CostWeights.smooth_tracking() if smooth else CostWeights.tracking()


def _preplan_weights(task: Task, config: RunConfig, smooth: bool) -> CostWeights:
    if config.preplan_weights is not None:
        return config.preplan_weights
    if isinstance(task, SetpointTask):
        return CostWeights.smooth_setpoint() if smooth else CostWeights.setpoint()
    return CostWeights.smooth_tracking() if smooth else CostWeights.tracking()


def _preplan_settings(task: Task, config: RunConfig) -> PreplanSettings:
    if config.preplan is not None:
        return config.preplan
    if isinstance(task, SetpointTask):
        return PreplanSettings(node_dt=0.008)
    return PreplanSettings(node_dt=0.008, velocity_penalty=0.0, crop_step=None)


def arm_reach(pin_model) -> tuple[np.ndarray, float]:
    """Position of the first joint and the largest tip distance from it [m] (chain unfolded).

    The sum of the joint-to-joint offsets after the first joint and the tip's offset from the
    last joint: no configuration puts the tip further away.
    """
    import pinocchio as pin

    data = pin_model.createData()
    pin.framesForwardKinematics(pin_model, data, pin.neutral(pin_model))
    base = data.oMi[1].translation.copy()
    reach = sum(float(np.linalg.norm(pin_model.jointPlacements[j].translation))
                for j in range(2, pin_model.njoints))  # fmt: skip
    tip = pin_model.frames[pin_model.getFrameId("pendulum_tip")]
    reach += float(np.linalg.norm(tip.placement.translation))
    return base, reach


REACH_SLACK = 0.2
"""Targets up to 20 % beyond the reach run (with a logged warning): the report's own grid asks
the nearly stretched standard configuration for setpoints up to 11.4 % (0.144 m) beyond it,
and the controller then does what it can. Further out, a task is refused before planning."""


def check_reach(pin_model, times: np.ndarray, points: np.ndarray) -> None:
    """Refuse a target trajectory that leaves the arm's reach, before any planning.

    Raises:
        UnreachableTargetError: A target lies more than :data:`REACH_SLACK` beyond the reach
            (or is not finite).
    """
    base, reach = arm_reach(pin_model)
    dist = np.linalg.norm(np.asarray(points) - base, axis=1)
    k = int(np.argmax(np.where(np.isfinite(dist), dist, np.inf)))
    if not dist[k] <= reach * (1 + REACH_SLACK):  # NaN counts as too far
        raise UnreachableTargetError(float(dist[k]), reach, float(times[k]))
    if dist[k] > reach:
        log.warning("target %.3f m from the first joint at t = %.3f s is beyond the reach "
                    "(%.3f m): the tip cannot get there", dist[k], times[k], reach)  # fmt: skip


@dataclass(frozen=True)
class PreparedRun:
    """Everything a run builds before the closed loop: model, task, plan and controller.

    Attributes:
        config: The settings, with the MPC settings actually used.
        params: The planner's model parameters.
        plant_params: The plant's (equal to ``params`` without a mismatch).
        pin_model: Planner model (Pinocchio).
        mj_model: Plant model (MuJoCo, robot only), generated from ``plant_params``.
        q0: Initial joint positions.
        target: Tip target per simulation step.
        controller: The controller, built once (``reset`` / ``step``).
        plan: The offline plan (PMPC), else ``None``.
    """

    config: RunConfig
    params: object
    plant_params: object
    pin_model: object
    mj_model: object
    q0: np.ndarray
    target: object
    controller: MpcController
    plan: Preplan | None


def prepare(task: Task, config: RunConfig | None = None, **model_overrides) -> PreparedRun:
    """Build models, target, plan (PMPC) and controller of a run, without running it.

    :func:`run` is ``prepare`` plus the closed loop in MuJoCo; other loops (the Gymnasium
    environment's MPC policy) use the same controller.
    """
    config = config or RunConfig()
    conf = get_configuration(config.configuration)
    params = config.model.apply(preset_params(config.preset, conf.mount, **model_overrides))
    plant_params = params if config.plant.same_model else config.plant.apply(params)
    pin_model, mj_model = load_pinocchio(params), load_mujoco(plant_params)
    sim_dt = float(mj_model.opt.timestep)
    mpc_settings = config.mpc
    if abs(mpc_settings.sim_dt - sim_dt) > 1e-12:
        mpc_settings = replace(mpc_settings, sim_dt=sim_dt)
    mpc_settings = mpc_settings.for_run(config.controller, not isinstance(task, SetpointTask))
    q0 = np.array(conf.q)
    x0 = np.concatenate([q0, np.zeros(pin_model.nv)])
    smooth = mpc_settings.smooth
    problem = replace(mpc_settings.problem_settings, weights=_weights(task, config, smooth))
    factory = ProblemFactory(pin_model, x0, np.array(params.torque_limits), problem)
    target = task.build(factory.tip_position(x0), config.duration, sim_dt)
    check_reach(pin_model, target.t, target.p)
    plan, reference, profile, states = None, target, None, None
    if config.controller == "pmpc":
        plan_factory = ProblemFactory(
            pin_model,
            x0,
            np.array(params.torque_limits),
            ProblemSettings(weights=_preplan_weights(task, config, smooth),
                            torque_margin=problem.torque_margin),
        )
        plan = preplan(plan_factory, target, _preplan_settings(task, config))
        log.info("preplan: %d FDDP iterations in %.2f s", plan.iterations, plan.solve_time)
        reference, profile, states = plan.tip, plan.rotation, plan.states
    mpc_settings = replace(mpc_settings, problem=problem)
    controller = MpcController(factory, reference, mpc_settings, angle_profile=profile,
                               state_plan=states)  # fmt: skip
    return PreparedRun(replace(config, mpc=mpc_settings), params, plant_params, pin_model,
                       mj_model, q0, target, controller, plan)  # fmt: skip


def run(task: Task, config: RunConfig | None = None, **model_overrides) -> RunResult:
    """Plan (PMPC), then control the robot in MuJoCo for the task's duration.

    Args:
        task: What the tip should do.
        config: Settings (default: the report's headline PMPC run).
        **model_overrides: Fields of :class:`~pacro.models.WamParams` to replace (e.g.
            ``pendulum=PendulumParams(length=0.4)``).

    Returns:
        The result; a fall is a result (``fell`` true, data kept up to the fall), not an error.
    """
    start = time.perf_counter()
    p = prepare(task, config, **model_overrides)
    config, controller, target, plan = p.config, p.controller, p.target, p.plan
    sim_dt = config.mpc.sim_dt
    steps = target.t.size - 1  # the grid includes t = duration; 3000 steps for 6 s
    record = simulate(p.mj_model, controller, p.q0, target.p, steps, config.fall_angle_deg,
                      config.plant, config.sensing, config.disturbances)  # fmt: skip
    pos, ang, window = tracking_errors(record.tip, record.tip_target, record.angle_deg, task.kind)
    timing = solve_metrics(controller.stats.times, controller.stats.iterations,
                           record.t.size * sim_dt, config.mpc.factor * sim_dt)  # fmt: skip
    rate, saturation = torque_metrics(record.tau, np.asarray(p.params.torque_limits))
    metrics = Metrics(pos, ang, window, **timing, torque_rate_nm=rate,
                      torque_saturation=saturation,
                      deadline_cuts=controller.stats.cuts)  # fmt: skip
    return RunResult(task, config, record, metrics, plan.solve_time if plan else 0.0, plan,
                     record.fell, record.reason, time.perf_counter() - start,
                     tuple(p.params.torque_limits))  # fmt: skip
