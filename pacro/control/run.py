"""One closed-loop experiment: model, task, (pre)planning, controller, MuJoCo, metrics."""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import mujoco
    import pinocchio as pin

from .._numbers import is_finite
from .._provenance import provenance
from ..exceptions import ParameterError, UnreachableTargetError
from ..models import (
    ModelOptions,
    WamParams,
    get_configuration,
    load_mujoco,
    load_pinocchio,
    preset_params,
)
from ..models.options import marker_fractions
from ..rig import Disturbances, PlantSettings, SensingSettings
from ..rig.uncertainty import perturb_plant
from ..runs.metrics import (
    Metrics,
    barrier_share,
    estimator_metrics,
    solve_metrics,
    torque_metrics,
    tracking_errors,
    window_mean,
)
from ..runs.outcome import classify
from ..runs.record import FALL_ANGLE_DEG, SimulationRecord
from ..tasks import Task, task_name
from .controller import Controller, SolveStats
from .controllers import ControllerInputs, get_controller, uses_plan
from .preplan import Preplan, PreplanSettings, preplan
from .problem import CostWeights, ProblemFactory, ProblemSettings
from .settings import ControllerSettings, MpcSettings
from .simulation import simulate
from .strategy import resolve

log = logging.getLogger(__name__)

def _check_initial_q(q: tuple[float, ...] | None) -> None:
    if q is not None and (len(q) != 6 or not all(is_finite(v) for v in q)):
        raise ParameterError("initial_q", q, "six finite angles: 4 arm joints, 2 hinges [rad]")


@dataclass(frozen=True)
class RunConfig:
    """What a run asks for (the strategy resolves the rest: :func:`resolve_run`).

    Attributes:
        configuration: Named initial configuration (its mount selects the model).
        preset: Model preset (``"default"`` or ``"report"``).
        controller: A name of :data:`~pacro.control.CONTROLLERS`: ``"pmpc"`` (preplanned
            MPC), ``"mpc"`` or ``"lqr"`` (the lab's, along the plan).
        mpc: Receding-horizon request (horizon, factor, strategy, and any solver setting to
            fix; ``None`` fields are the strategy's, :mod:`pacro.control.strategy`).
        preplan: Offline plan settings (PMPC only; ``None``: the strategy's for the task).
        weights: Online cost weights (``None``: the strategy's).
        preplan_weights: Cost weights of the offline plan (``None``: the strategy's).
        duration: Simulated time [s] (a file task uses the file's duration).
        fall_angle_deg: Tilt that counts as a fall [deg].
        model: Model options (pendulum, torque limits, friction) of planner and plant alike.
        plant: How the simulated robot differs from the planner's model.
        sensing: What the controller reads instead of MuJoCo's exact state.
        disturbances: Actuation delay and pushes.
        initial_q: Start here instead of at the configuration's posture: 4 arm joints and
            the 2 hinge angles [rad] (e.g. a real log's first sample; ``None``: the
            configuration's).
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
    initial_q: tuple[float, ...] | None = None  # [rad]

    def __post_init__(self) -> None:
        get_configuration(self.configuration)
        _check_initial_q(self.initial_q)
        get_controller(self.controller)  # UnknownNameError lists the registered ones
        if not (is_finite(self.duration) and self.duration > 0):
            raise ParameterError("duration", self.duration, "a finite number > 0 [s]")
        if not (is_finite(self.fall_angle_deg) and 0 < self.fall_angle_deg <= 180):
            raise ParameterError("fall_angle_deg", self.fall_angle_deg, "in (0, 180] [deg]")


@dataclass(frozen=True)
class RunResult:
    """Outcome of a run: data, figures, timings and status.

    Attributes:
        task: The task.
        settings: What ran, resolved.
        record: Everything recorded at each MuJoCo step.
        metrics: Errors and solver timings.
        preplan_time_s: Wall time of the offline FDDP plan [s] (0 for plain MPC).
        preplan: The plan (PMPC only).
        fell: The pendulum fell or the simulation became unstable.
        reason: Why the run stopped early ("" if it completed).
        wall_time_s: Wall time of the whole run [s].
        torque_limits: Arm torque limits of the model [N m].
        solve_times_s: Each online solve's wall time [s] (empty for the LQR).
    """

    task: Task
    settings: RunSettings
    record: SimulationRecord
    metrics: Metrics
    preplan_time_s: float
    preplan: Preplan | None
    fell: bool
    reason: str
    wall_time_s: float
    torque_limits: tuple[float, ...] = ()
    solve_times_s: tuple[float, ...] = ()

    @property
    def passed(self) -> bool:
        """The run completed without a fall."""
        return not self.fell

    @property
    def outcome(self) -> str:
        """How the run ended (:func:`pacro.runs.outcome.classify`)."""
        m = self.metrics
        return classify(self.fell, self.task.kind, m.angle_error_deg, m.position_error_m)

    @property
    def config(self) -> RunSettings:
        """Alias of :attr:`settings`."""
        return self.settings

    def summary(self) -> dict:
        """The figures and the resolved settings, JSON-ready."""
        m = asdict(self.metrics)
        return {
            "task": task_name(self.task),
            "task_settings": {k: v for k, v in asdict(self.task).items() if k != "kind"},
            **m,
            "fell": self.fell,
            "outcome": self.outcome,
            "reason": self.reason,
            "preplan_time_s": self.preplan_time_s,
            "simulated_time_s": float(self.record.t.size * self.settings.mpc.sim_dt),
            "wall_time_s": self.wall_time_s,
            "settings": asdict(self.settings),
            "torque_limits": list(self.torque_limits),
            "provenance": provenance(),
        }


@dataclass(frozen=True)
class RunSettings:
    """One run, resolved: every setting it ran with (``summary.json`` stores this).

    Attributes:
        configuration: Named initial configuration.
        preset: Model preset.
        controller: ``"pmpc"``, ``"mpc"`` or ``"lqr"`` (:data:`~pacro.control.CONTROLLERS`).
        strategy: The strategy that resolved the controller settings.
        task_kind: ``"setpoint"`` or ``"path"``.
        duration: Simulated time [s].
        fall_angle_deg: Tilt that counts as a fall [deg].
        model: Model options of planner and plant.
        plant: How the simulated robot differs from the planner's model.
        sensing: What the controller reads instead of MuJoCo's exact state.
        disturbances: Actuation delay and pushes.
        mpc: The online controller, fully explicit.
        preplan: PMPC's plan settings (``None`` for plain MPC).
        preplan_problem: PMPC's plan problem, weights included (``None`` for plain MPC).
        initial_q: The initial joints when not the configuration's [rad].
    """

    configuration: str
    preset: str
    controller: str
    strategy: str
    task_kind: str
    duration: float  # [s]
    fall_angle_deg: float  # [deg]
    model: ModelOptions
    plant: PlantSettings
    sensing: SensingSettings
    disturbances: Disturbances
    mpc: ControllerSettings
    preplan: PreplanSettings | None
    preplan_problem: ProblemSettings | None
    initial_q: tuple[float, ...] | None = None  # [rad]

    def __post_init__(self) -> None:
        _check_initial_q(self.initial_q)
        RunConfig(configuration=self.configuration, preset=self.preset,
                  controller=self.controller, duration=self.duration,
                  fall_angle_deg=self.fall_angle_deg)  # fmt: skip  (validates those fields)
        if (self.preplan is None) == uses_plan(self.controller):
            raise ParameterError("preplan", self.preplan,
                                 "settings for a controller with a plan (PMPC, LQR), None for "
                                 "one without (MPC)")  # fmt: skip
        if (self.preplan_problem is None) != (self.preplan is None):
            raise ParameterError("preplan_problem", self.preplan_problem,
                                 "given exactly when preplan is")  # fmt: skip


def resolve_run(task: Task, config: RunConfig | None = None, sim_dt: float | None = None
                ) -> RunSettings:  # fmt: skip
    """Resolve a request for a task: the strategy decides every setting left open, once.

    Args:
        task: The task (its kind selects the strategy's rules).
        config: The request (default: the report's headline PMPC run).
        sim_dt: The plant's timestep [s] (default: the request's ``mpc.sim_dt``).
    """
    config = config or RunConfig()
    request = config.mpc
    if sim_dt is not None and abs(request.sim_dt - sim_dt) > 1e-12:
        request = replace(request, sim_dt=sim_dt)
    r = resolve(request, config.controller, task.kind, config.weights, config.preplan,
                config.preplan_weights)  # fmt: skip
    mpc = r.mpc
    if mpc.delay_distribution:  # the draws follow the run's seed, as the noise does
        mpc = replace(mpc, delay_seed=config.sensing.seed)
    return RunSettings(config.configuration, config.preset, config.controller, r.strategy,
                       r.task_kind, config.duration, config.fall_angle_deg, config.model,
                       resolved_plant(config), config.sensing, config.disturbances, mpc,
                       r.preplan, r.preplan_problem, config.initial_q)  # fmt: skip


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
        config: The resolved settings.
        params: The planner's model parameters.
        plant_params: The plant's (equal to ``params`` without a mismatch).
        pin_model: Planner model (Pinocchio).
        mj_model: Plant model (MuJoCo, robot only), generated from ``plant_params``.
        q0: Initial joint positions.
        target: Tip target per simulation step.
        controller: The controller, built once (``reset`` / ``step``).
        plan: The offline plan (PMPC), else ``None``.
    """

    config: RunSettings
    params: object
    plant_params: object
    pin_model: object
    mj_model: object
    q0: np.ndarray
    target: object
    controller: Controller
    plan: Preplan | None


def build_models(config: RunConfig | RunSettings, **model_overrides: object
                 ) -> tuple[WamParams, WamParams, pin.Model, mujoco.MjModel]:  # fmt: skip
    """The planner's and the plant's parameters and models of a run, kept apart.

    The planner (and the estimator) get the preset with the model options; the plant gets
    those with the plant's mismatch on top, and the capture system's marker sites when an
    estimator runs.

    Returns:
        The planner's parameters, the plant's, the planner's Pinocchio model (from the
        first) and the plant's MuJoCo model (robot only, from the second).
    """
    conf = get_configuration(config.configuration)
    params = config.model.apply(preset_params(config.preset, conf.mount, **model_overrides))
    plant = resolved_plant(config)
    plant_params = params if plant.same_model else plant.apply(params)
    if config.sensing.resolved_estimator != "none":
        # The capture system's markers as sites of the plant's model.
        plant_params = replace(plant_params,
                               markers=marker_fractions(config.sensing.mocap().markers))
    mj_model = load_mujoco(plant_params)
    if plant.sample is not None:  # what the model files have no field for
        perturb_plant(mj_model, plant.sample)
    return params, plant_params, load_pinocchio(params), mj_model


def resolved_plant(config: RunConfig | RunSettings) -> PlantSettings:
    """The run's plant with its arm drawn (:meth:`~pacro.rig.PlantSettings.resolved`)."""
    markers = config.sensing.mocap().markers if config.sensing.resolved_estimator != "none" \
        else 0  # fmt: skip
    return config.plant.resolved(config.sensing.seed, markers)


def prepare(task: Task, config: RunConfig | RunSettings | None = None,
            **model_overrides: object) -> PreparedRun:  # fmt: skip
    """Build models, target, plan (PMPC) and controller of a run, without running it.

    :func:`run` is ``prepare`` plus the closed loop in MuJoCo; other loops (the Gymnasium
    environment's MPC policy) use the same controller.

    Args:
        task: What the tip should do.
        config: A request (resolved here, by its strategy) or resolved settings (used as
            they are: a replay).
        **model_overrides: Fields of :class:`~pacro.models.WamParams` to replace.
    """
    config = config or RunConfig()
    conf = get_configuration(config.configuration)
    params, plant_params, pin_model, mj_model = build_models(config, **model_overrides)
    sim_dt = float(mj_model.opt.timestep)
    if isinstance(config, RunConfig):
        settings = resolve_run(task, config, sim_dt)
    else:
        settings = config
        if settings.task_kind != task.kind:
            raise ParameterError("task", task.kind, f"a {settings.task_kind} task, as the "
                                 "settings were resolved for")  # fmt: skip
        if abs(settings.mpc.sim_dt - sim_dt) > 1e-12:
            raise ParameterError("mpc.sim_dt", settings.mpc.sim_dt,
                                 f"the plant's timestep {sim_dt}")  # fmt: skip
    cores = len(os.sched_getaffinity(0))
    if settings.mpc.problem.threads > cores:  # e.g. a record replayed on a pinned process
        problem = replace(settings.mpc.problem, threads=cores)
        settings = replace(settings, mpc=replace(settings.mpc, problem=problem))
    mpc = settings.mpc
    q0 = np.array(conf.q if settings.initial_q is None else settings.initial_q, dtype=float)
    x0 = np.concatenate([q0, np.zeros(pin_model.nv)])
    limits = np.array(params.torque_limits)
    factory = ProblemFactory(pin_model, x0, limits, mpc.problem)
    tip0 = factory.tip_position(x0)
    target = task.build(tip0, settings.duration, sim_dt)
    # A path goes on beyond the run's end for what the horizon sees there (two horizons, so
    # the plan's own end lies beyond it too): held, it asked for a stop within one horizon.
    reference = task.build(tip0, settings.duration, sim_dt, 2.0 * mpc.lookahead) if \
        task.kind == "path" else target  # fmt: skip
    check_reach(pin_model, reference.t, reference.p)
    plan = None
    if uses_plan(settings.controller):
        plan_factory = ProblemFactory(pin_model, x0, limits, settings.preplan_problem)
        plan = preplan(plan_factory, reference, settings.preplan)
        log.info("preplan: %d FDDP iterations in %.2f s", plan.iterations, plan.solve_time)
    controller = get_controller(settings.controller).build(ControllerInputs(
        factory, reference, mpc, plan, settings.preplan, limits))  # fmt: skip
    return PreparedRun(settings, params, plant_params, pin_model, mj_model, q0, target,
                       controller, plan)  # fmt: skip


def run(task: Task, config: RunConfig | RunSettings | None = None,
        progress: Callable[[int, int], None] | None = None,
        **model_overrides: object) -> RunResult:  # fmt: skip
    """Plan (PMPC), then control the robot in MuJoCo for the task's duration.

    Args:
        task: What the tip should do.
        config: A request (default: the report's headline PMPC run), or resolved settings
            (from :func:`resolve_run`, ``--show-settings`` or a record) to run as they are.
        progress: Called as ``progress(done, steps)`` while the loop runs (a progress bar).
        **model_overrides: Fields of :class:`~pacro.models.WamParams` to replace (e.g.
            ``pendulum=PendulumParams(length=0.4)``).

    Returns:
        The result; a fall is a result (``fell`` true, data kept up to the fall), not an error.
    """
    start = time.perf_counter()
    p = prepare(task, config, **model_overrides)
    config, controller, target = p.config, p.controller, p.target
    steps = target.t.size - 1  # the grid includes t = duration; 3000 steps for 6 s
    record = simulate(p.mj_model, controller, p.q0, target.p, steps, config.fall_angle_deg,
                      config.plant, config.sensing, config.disturbances,
                      p.pin_model, progress)  # fmt: skip
    return measure_run(task, p, record, controller.stats, time.perf_counter() - start)


def measure_run(task: Task, prepared: PreparedRun, record: SimulationRecord,
                stats: SolveStats | None, wall_time_s: float) -> RunResult:  # fmt: skip
    """The result of a run's record, measured as every run is (a wall-clock run's too).

    Args:
        task: The task.
        prepared: What ran (:func:`prepare`).
        record: Every step's data.
        stats: The controller's solve statistics (``None``: none known here, e.g. the robot
            side of a wall-clock run, whose solves happened in another process).
        wall_time_s: Wall time of the whole run [s].
    """
    p, config, plan = prepared, prepared.config, prepared.plan
    stats = stats or SolveStats()
    sim_dt = config.mpc.sim_dt
    pos, ang, window = tracking_errors(record.tip, record.tip_target, record.angle_deg, task.kind)
    timing = solve_metrics(stats.times, stats.iterations, record.t.size * sim_dt,
                           config.mpc.factor * sim_dt)  # fmt: skip
    rate, saturation = torque_metrics(record.tau, np.asarray(p.params.torque_limits))
    whole, whole_angle, _ = tracking_errors(record.tip, record.tip_target, record.angle_deg,
                                            "path")  # fmt: skip
    metrics = Metrics(pos, ang, window, **timing, torque_rate_nm=rate,
                      torque_saturation=saturation, run_position_error_m=whole,
                      run_angle_error_deg=whole_angle,
                      plan_angle_deg=window_mean(plan.angle_deg, record.t.size, task.kind)
                      if plan else math.nan,
                      angle_barrier_active=barrier_share(stats.barrier_active,
                                                         config.mpc.horizon),
                      **estimator_metrics(record.q, record.v, record.estimate,
                                          record.estimator_times, p.pin_model))  # fmt: skip
    return RunResult(task, config, record, metrics, plan.solve_time if plan else 0.0, plan,
                     record.fell, record.reason, wall_time_s,
                     tuple(p.params.torque_limits), tuple(stats.times))  # fmt: skip


def format_summary(result: RunResult) -> str:
    """The figures of a run as the aligned text table ``pacro run-*`` prints."""
    m, st = result.metrics, result.settings
    summary = result.summary()
    window = "last 0.6 s" if result.task.kind == "setpoint" else "whole run"
    rows = [
        ("task", summary["task"] + " " + ", ".join(
            f"{k}={v}" for k, v in summary["task_settings"].items())),
        ("controller", f"{st.controller} ({st.strategy}), H={st.mpc.horizon}, "
                       f"f={st.mpc.factor}, config={st.configuration}, preset={st.preset}"),
        *([("plant", st.plant.sample.text() + ("" if st.plant.armature_scale is None else
                                                f"; its armature x{st.plant.armature_scale:g}"))]
          if st.plant.sample is not None else []),
        (f"position error ({window})", f"{m.position_error_m:.4g} m"),
        (f"angle error ({window})", f"{m.angle_error_deg:.4g} deg"
         + ("" if math.isnan(m.plan_angle_deg) else f" (plan: {m.plan_angle_deg:.4g} deg)")),
        ("fell", f"{'YES: ' + result.reason if result.fell else 'no'}"),
        ("outcome", result.outcome),
        *([("position error (whole run)", f"{m.run_position_error_m:.4g} m"),
           ("angle error (whole run)", f"{m.run_angle_error_deg:.4g} deg")]
          if window != "whole run" else []),
        ("solver time (online)", f"{m.solver_time_s:.3f} s over {m.solves} solves"),
        ("per solve median / p95 / max", f"{m.solve_time_median_s * 1e3:.2f} / "
         f"{m.solve_time_p95_s * 1e3:.2f} / {m.solve_time_max_s * 1e3:.2f} ms"),
        ("iterations per solve", f"{m.iterations_mean:.2f} (at most "
                                 f"{st.mpc.solver.max_iterations})"),
        *([("angle barrier active", f"{100 * m.angle_barrier_active:.3g} % of nodes "
            f"(beta {st.mpc.angle_beta:g}, {st.mpc.pmpc_formulation} formulation)")]
          if not math.isnan(m.angle_barrier_active) else []),
        *([("estimator", f"{st.sensing.resolved_estimator}: hinge angle RMS error "
            f"{m.estimator_angle_rms_deg:.3g} deg (pole direction "
            f"{m.estimator_direction_rms_deg:.3g} deg), rate "
            f"{m.estimator_rate_rms_deg_s:.3g} deg/s, "
            f"median {m.estimator_step_median_ms:.3g} ms per step")]
          if not math.isnan(m.estimator_angle_rms_deg) else []),
        ("deadline misses", f"{m.deadline_misses} (deadline {m.deadline_s * 1e3:.0f} ms)"),
        ("real-time factor", f"{m.real_time_factor:.2f}"),
        ("torque rate J1..J4", " / ".join(f"{v:.3g}" for v in m.torque_rate_nm)
         + " N m per step (mean |delta tau|)"),
        ("torque saturation J1..J4", " / ".join(f"{100 * v:.2g} %" for v in
                                                m.torque_saturation) + " of steps"),
        ("preplan time (offline)", f"{result.preplan_time_s:.3f} s"),
    ]  # fmt: skip
    width = max(len(r[0]) for r in rows)
    return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)
