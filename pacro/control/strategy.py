"""Strategies: everything that decides how a run solves, in one place, resolved once per run.

A strategy takes the request (:class:`~pacro.control.MpcSettings`: horizon, factor and any
setting the user fixed), the controller and the task kind, and returns a :class:`Resolution`:
the online controller's settings (solver, problem formulation with its cost weights, feedback,
tail nodes) and, for PMPC, the offline plan's. Nothing is left ``None`` there. The builders
(:class:`~pacro.control.ProblemFactory`, :func:`~pacro.control.preplan`,
:class:`~pacro.control.MpcController`) receive the resolution and never see the strategy.

Each rule below states its reason and the evidence it was chosen on; the ablations behind
them are in ``benchmarks/results/ablations/`` and the docs' design-decisions page.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Protocol

from ..exceptions import UnknownNameError
from .controllers import get_controller, uses_plan
from .delays import DRAWN, distribution_key
from .preplan import PreplanSettings
from .problem import CostWeights, ProblemSettings
from .settings import (
    STRATEGIES,
    ControllerSettings,
    MpcSettings,
    SolverSettings,
    available_threads,
)

CROCODDYL_STOP_THRESHOLD = 5e-5
"""Crocoddyl 3.2's default ``th_stop`` (a test checks it against the solver)."""

CROCODDYL_LINE_SEARCH: tuple[float, ...] = tuple(0.5**k for k in range(10))
"""Crocoddyl's default step lengths: ten halvings from 1 (a test checks it)."""

BASELINE_ITERATIONS = 100
"""The report's iteration limit per online solve."""

MAX_FAST_ITERATIONS = 20
"""Fast iteration cap where the deadline budget allows it (H 5 at f = 4): in the standard
configuration's far setpoints at H 5 f 4 the solves stall at 10 iterations and the pendulum
falls; with up to 20 they balance."""

FAST_STOP_THRESHOLD = 1e-3
"""Fast: a warm-started solve stops after the iteration that brings it within this of a
stationary point (mostly after one iteration); Crocoddyl's 5e-5 spends iterations on
precision that the next solve, 2-8 ms later, discards."""

FAST_TORQUE_MARGIN = 0.1
"""Share of the torque limits the fast strategy's problems keep free (10 %): on the default
circle the time at a limit drops from 10 % of the steps (J3) to below 1 % at the same error;
20 % costs the spiral its accuracy (benchmarks/results/ablations/README.md)."""

REGULARIZATION_DECAY = 10.0
"""Fast, plain MPC: the warm regularisation is divided by this between solves that may take
two iterations or more. Kept whole, a regularisation raised by one hard solve lingers: the
next solves take small steps and stall at their cap, and far setpoints fall where the
baseline balances (experiment 1: 6 falls, two cells worse than the baseline; with the decay 1,
none). With one iteration per solve (H 20, f = 1) a solve started too low has no second
iteration to recover in: there the decay made 15 runs fall, so it is kept whole. PMPC keeps it
whole: on its experiment-1 grid the decay changed no fall, on the paths it made the standard
configuration's figure-eight (xy) fall (benchmarks/results/ablations/FORMER_STRATEGY.md)."""

SETPOINT_PREPLAN = PreplanSettings(node_dt=0.008)
"""The report's plan of a setpoint (velocity penalty 0.5, crop at step 1500), on 8 ms nodes."""

PATH_PREPLAN = PreplanSettings(node_dt=0.008, velocity_penalty=0.0, crop_step=None)
"""The report's plan of a path (no velocity penalty, no crop), on 8 ms nodes."""


@dataclass(frozen=True)
class Resolution:
    """What a strategy decided for one run.

    Attributes:
        strategy: The strategy's name.
        controller: ``"pmpc"``, ``"mpc"`` or ``"lqr"`` (the LQR resolves as PMPC's plan).
        task_kind: ``"setpoint"`` or ``"path"``.
        mpc: The online controller, fully explicit.
        preplan: PMPC's offline plan settings (``None``: plain MPC has no plan).
        preplan_problem: PMPC's offline problem, its weights included (``None`` likewise).
    """

    strategy: str
    controller: str
    task_kind: str
    mpc: ControllerSettings
    preplan: PreplanSettings | None
    preplan_problem: ProblemSettings | None


class Strategy(Protocol):
    """A rule set that turns a request into explicit settings."""

    name: str

    def resolve(self, request: MpcSettings, controller: str, task_kind: str,
                weights: CostWeights | None = None, preplan: PreplanSettings | None = None,
                preplan_weights: CostWeights | None = None) -> Resolution:  # fmt: skip
        """Resolve ``request`` for a controller on a task kind (user choices win)."""
        ...


def _pick(value, default):
    return default if value is None else value


def report_pmpc_weights(weights: CostWeights) -> CostWeights:
    """The report's PMPC online costs from ``weights``.

    The tilt is bounded only by the clipped barrier at beta x the plan's tilt: no quadratic
    upright cost, running or terminal, and no terminal pull towards the plan's state. The yaw
    weight stays; it is not a tilt.
    """
    return replace(weights, upright=0.0, terminal_upright=0.0, terminal_plan=0.0)


class _Common:
    """What both strategies share: the weights rules, the plan settings and the assembly."""

    name = ""
    smooth = False

    def online_weights(self, controller: str, setpoint: bool) -> CostWeights:
        """Online cost weights.

        Plain MPC on a setpoint: :meth:`CostWeights.setpoint` (an acceleration cost about
        zero slows its approach: median final errors up to 10x larger, ablation
        exp1_mpc_acc_setpoint); else the tracking weights, smooth for fast.
        """
        if controller == "mpc" and setpoint:
            return CostWeights.setpoint()
        return CostWeights.smooth_tracking() if self.smooth else CostWeights.tracking()

    def plan_weights(self, setpoint: bool) -> CostWeights:
        """The offline plan: a gentle plan to a setpoint, tight tracking of a path."""
        if setpoint:
            return CostWeights.smooth_setpoint() if self.smooth else CostWeights.setpoint()
        return CostWeights.smooth_tracking() if self.smooth else CostWeights.tracking()

    def resolve(self, request: MpcSettings, controller: str, task_kind: str,
                weights: CostWeights | None = None, preplan: PreplanSettings | None = None,
                preplan_weights: CostWeights | None = None) -> Resolution:  # fmt: skip
        """Resolve ``request``; every field the user gave wins over the strategy's choice."""
        if task_kind not in ("setpoint", "path"):
            raise UnknownNameError("task kind", task_kind, ("setpoint", "path"))
        setpoint = task_kind == "setpoint"
        problem = request.problem or self.problem()
        if weights is None:  # an explicit formulation brings its own weights
            weights = problem.weights if request.problem else self.online_weights(
                controller, setpoint)  # fmt: skip
        formulation = request.pmpc_formulation if controller == "pmpc" else "pacro"
        if formulation == "report":
            weights = report_pmpc_weights(weights)
        problem = replace(problem, weights=weights,
                          threads=_pick(request.threads, available_threads()))  # fmt: skip
        cap, rule = self.iterations(request)
        if request.max_iterations is not None:
            cap, rule = request.max_iterations, "given"
        warm = _pick(request.warm_regularization, self.warm_regularization())
        # Without warm regularisation there is nothing to decay.
        decay = _pick(request.regularization_decay, self.decay(controller, cap)) if warm else 1.0
        solver = SolverSettings(
            max_iterations=cap,
            iterations_rule=rule,
            stop_threshold=_pick(request.stop_threshold, self.stop_threshold()),
            warm_regularization=warm,
            regularization_decay=float(decay),
            warmup_iterations=request.warmup_iterations,
            line_search=_pick(request.line_search, CROCODDYL_LINE_SEARCH),
        )
        mpc = ControllerSettings(
            horizon=request.horizon,
            factor=request.factor,
            sim_dt=request.sim_dt,
            tail_nodes=self.tail_nodes(request, controller, setpoint),
            tail_factor=_pick(request.tail_factor, 2 * request.factor),
            feedback=_pick(request.feedback, self.feedback(controller, setpoint)),
            angle_beta=request.angle_beta,
            angle_margin=request.angle_margin,
            solver=solver,
            problem=problem,
            pmpc_formulation=formulation,
            compute_delay=request.compute_delay,
            measured_delay=request.measured_delay,
            delay_source=request.delay_source,
            delay_distribution=distribution_key(controller, task_kind)
            if request.measured_delay and request.delay_source == DRAWN else "",
        )
        plan = plan_problem = None
        own = get_controller(controller).plan_formulation
        if own is not None:  # a controller with a plan of its own (the lab's LQR)
            plan, plan_problem = own(setpoint, request.factor * request.sim_dt)
            plan = preplan or plan
            if preplan_weights is not None:
                plan_problem = replace(plan_problem, weights=preplan_weights)
        elif uses_plan(controller):  # LQR runs along the plan PMPC would follow
            plan = preplan or (SETPOINT_PREPLAN if setpoint else PATH_PREPLAN)
            # The plan keeps the online problem's torque margin, so the MPC can follow it.
            plan_problem = ProblemSettings(
                weights=preplan_weights or self.plan_weights(setpoint),
                torque_margin=problem.torque_margin,
            )
        return Resolution(self.name, controller, task_kind, mpc, plan, plan_problem)

    def tail_nodes(self, request: MpcSettings, controller: str, setpoint: bool) -> int:
        """No stretched tail unless asked."""
        return _pick(request.tail_nodes, 0)


class BaselineStrategy(_Common):
    """The report's solving.

    Full actuation with zero hinge bounds, up to 100 cold BoxFDDP iterations per solve at
    Crocoddyl's stopping threshold, each solve's torque held, the report's cost weights.
    """

    name = "baseline"
    smooth = False

    def problem(self) -> ProblemSettings:
        """The report's formulation: all six joints actuated, hinge torques bounded to 0."""
        return ProblemSettings(actuation="full")

    def iterations(self, request: MpcSettings) -> tuple[int, str]:
        """The report's 100."""
        return BASELINE_ITERATIONS, f"baseline: the report's {BASELINE_ITERATIONS}"

    def stop_threshold(self) -> float:
        """Crocoddyl's default."""
        return CROCODDYL_STOP_THRESHOLD

    def warm_regularization(self) -> bool:
        """Each solve starts at Crocoddyl's minimum regularisation."""
        return False

    def decay(self, controller: str, cap: int) -> float:
        """Unused (no warm regularisation) unless asked."""
        return 1.0

    def feedback(self, controller: str, setpoint: bool) -> bool:
        """The report holds each solve's torque."""
        return False


class FastStrategy(_Common):
    """pacro's solving.

    Warm-started BoxFDDP that stops at convergence or at the deadline budget, penalised hinge
    inputs, a 10 % torque margin, smooth cost presets where a plan or a path is tracked,
    feedback gains between solves (PMPC and paths).
    """

    name = "fast"
    smooth = True

    def problem(self) -> ProblemSettings:
        """Penalised hinge inputs.

        The native equivalent of a 4-input selection (-38 % solver time on the headline task
        against the Python selection actuation), 10 % of each torque limit kept free
        (:data:`FAST_TORQUE_MARGIN`).
        """
        return ProblemSettings(actuation="penalized", torque_margin=FAST_TORQUE_MARGIN)

    def iterations(self, request: MpcSettings) -> tuple[int, str]:
        """The deadline budget.

        As many iterations as the solve-cost model says fit in 75 % of the control period, at
        most :data:`MAX_FAST_ITERATIONS`. Deterministic: the same cap for every solve of a run,
        whatever the machine's load.
        """
        if not request.deadline_budget:
            return MAX_FAST_ITERATIONS, f"fast cap {MAX_FAST_ITERATIONS} (no deadline budget)"
        seconds = request.deadline_share * request.node_dt
        cap = request.solve_cost.budget(request.horizon, seconds, MAX_FAST_ITERATIONS)
        return cap, (f"deadline budget: {cap} iterations at H {request.horizon} fit in "
                     f"{seconds * 1e3:.3g} ms ({request.deadline_share:g} of the "
                     f"{request.node_dt * 1e3:.3g} ms period; SolveCost), cap "
                     f"{MAX_FAST_ITERATIONS}")  # fmt: skip

    def stop_threshold(self) -> float:
        """:data:`FAST_STOP_THRESHOLD`."""
        return FAST_STOP_THRESHOLD

    def warm_regularization(self) -> bool:
        """On.

        Where the task changes fast, a solve that starts at the minimum first rejects every step
        length of several line searches (each a full set of rollouts) while its regularisation
        grows tenfold per iteration.
        """
        return True

    def decay(self, controller: str, cap: int) -> float:
        """:data:`REGULARIZATION_DECAY` for plain MPC where a solve may iterate; else 1."""
        return REGULARIZATION_DECAY if controller == "mpc" and cap > 1 else 1.0

    def feedback(self, controller: str, setpoint: bool) -> bool:
        """PMPC and paths.

        On. Plain MPC on a setpoint holds each solve's torque: after a far step the gains,
        clipped at J1's limit while the other joints got their whole correction, drove the light
        J3 to tens of rad/s within one control period, and one run of experiment 1's MPC grid
        fell where the baseline balances (standard H 10 f = 4, (y, 0.15, -1);
        benchmarks/results/ablations/exp1_mpc_feedback). Held, no run falls where the baseline
        balances, at the same median error.
        """
        return not (controller == "mpc" and setpoint)

    def tail_nodes(self, request: MpcSettings, controller: str, setpoint: bool) -> int:
        """Plain MPC on a moving path has no plan to look beyond its horizon.

        The last half of the nodes last twice as long. PMPC gets its look-ahead from the plan
        (the terminal pull towards the preplanned state, ``CostWeights.terminal_plan``).
        """
        default = request.horizon // 2 if controller == "mpc" and not setpoint else 0
        return _pick(request.tail_nodes, default)


_REGISTRY: dict[str, Strategy] = {s.name: s for s in (FastStrategy(), BaselineStrategy())}
assert tuple(_REGISTRY) == STRATEGIES


def get_strategy(name: str) -> Strategy:
    """The strategy called ``name`` (one of :data:`~pacro.control.STRATEGIES`)."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise UnknownNameError("strategy", name, STRATEGIES) from None


def resolve(request: MpcSettings, controller: str, task_kind: str,
            weights: CostWeights | None = None, preplan: PreplanSettings | None = None,
            preplan_weights: CostWeights | None = None) -> Resolution:  # fmt: skip
    """Resolve a request with its own strategy (``request.strategy``).

    Args:
        request: Horizon, factor, strategy and the settings the user fixed.
        controller: ``"pmpc"``, ``"mpc"`` or ``"lqr"`` (the LQR resolves as PMPC's plan).
        task_kind: ``"setpoint"`` or ``"path"``.
        weights: Online cost weights (``None``: the strategy's).
        preplan: PMPC's plan settings (``None``: the report's for the task kind).
        preplan_weights: PMPC's plan weights (``None``: the strategy's).
    """
    return get_strategy(request.strategy).resolve(request, controller, task_kind, weights,
                                                  preplan, preplan_weights)  # fmt: skip
