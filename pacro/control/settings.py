"""What a run asks for (:class:`MpcSettings`) and what it runs with (:class:`ControllerSettings`).

:class:`MpcSettings` is the request: horizon, factor, strategy, and any setting the user wants
to fix; a field left ``None`` is the strategy's to choose. :mod:`pacro.control.strategy`
resolves a request, once per run, into a :class:`ControllerSettings`, where every field is
explicit. The builders (problem factory, preplanner, controller) receive only the resolved
settings and never consult the strategy.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from .budget import SolveCost
from .delays import DELAY_SOURCES
from .problem import ProblemSettings

STRATEGIES: tuple[str, ...] = ("fast", "baseline")
"""Names of the strategies (:mod:`pacro.control.strategy` says what each does)."""

PMPC_FORMULATIONS: tuple[str, ...] = ("pacro", "report")
"""PMPC's online tilt costs. ``pacro``: the quadratic upright cost (running and terminal), the
terminal pull towards the plan and the clipped angle barrier at ``angle_beta`` x the plan's
tilt. ``report``: the report's (Sec. V): the tilt is penalised only by that clipped barrier,
only where it exceeds the bound (no upright cost, no terminal pull towards the plan)."""

MAX_THREADS = 2
"""Most threads a run's problem is evaluated with. Two threads over the 20 nodes of the
headline run cut its median online solve by about 15 % where the second core is free
(``benchmarks/results/node_costs.md``); the nodes are too small for more to pay."""


def _check_delay(delay: object, factor: int, horizon: int) -> None:
    top = (horizon - 1) * factor
    if not (isinstance(delay, int) and not isinstance(delay, bool) and 0 <= delay <= top):
        raise ParameterError("compute_delay", delay,
                             f"an integer in [0, (H - 1) x f = {top}] [steps]")  # fmt: skip


def available_threads() -> int:
    """Threads a problem of this process may use: its cores, at most :data:`MAX_THREADS`."""
    import os

    return max(1, min(MAX_THREADS, len(os.sched_getaffinity(0))))


def _positive_int(name: str, value: object, allow_none: bool = False) -> None:
    if value is None and allow_none:
        return
    if not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
        raise ParameterError(name, value, "an integer >= 1" + (", or None" if allow_none else ""))


def _optional_bool(name: str, value: object) -> None:
    if value is not None and not isinstance(value, bool):
        raise ParameterError(name, value, "True, False or None")


@dataclass(frozen=True)
class MpcSettings:
    """The receding-horizon request: what the user fixes; ``None`` leaves it to the strategy.

    Attributes:
        horizon: Number of nodes H.
        factor: Integration factor f: node dt = f x sim_dt; one solve every f simulation steps.
        strategy: One of :data:`STRATEGIES`.
        max_iterations: BoxFDDP iterations per online solve (``None``: the strategy's cap).
        deadline_share: Fast: share of the control period (f x sim_dt) the iteration cap is
            sized to [-].
        deadline_budget: Fast: size the iteration cap with ``solve_cost`` to fit in
            ``deadline_share`` of the control period (off: the fast cap, 20).
        solve_cost: Worst-case solve-time model the cap is sized with.
        warm_regularization: Start each solve at the regularisation the previous one ended with.
        regularization_decay: Divide that regularisation by this between solves [-] (>= 1).
        warmup_iterations: Iterations of the first solve at reset (not online time).
        feedback: Apply the solver's feedback gains between solves.
        sim_dt: Simulation (MuJoCo) timestep [s] (a run takes its plant's).
        tail_nodes: The last ``tail_nodes`` nodes last ``tail_factor`` x sim_dt each.
        tail_factor: Integration factor of the tail nodes.
        stop_threshold: Crocoddyl's stopping threshold ``th_stop`` [-].
        line_search: Step lengths the line search tries [-].
        angle_beta: PMPC: scale of the preplanned angle profile that bounds the tilt [-].
        angle_margin: PMPC: added to the bound [rad].
        pmpc_formulation: PMPC's tilt costs, one of :data:`PMPC_FORMULATIONS`.
        compute_delay: Simulation steps between the state a solve starts from and the instant
            its torques act (the solve's own time on the rig; 0: none; at most (H - 1) f).
        measured_delay: The delay is each solve's time, rounded up to steps;
            ``compute_delay`` is the first solve's expectation.
        delay_source: Where a measured delay comes from: ``wall`` (the solve's own wall
            time, not deterministic) or ``drawn`` (a seeded draw from the committed
            distribution of measured solve times, :mod:`pacro.control.delays`).
        problem: Problem formulation (``None``: the strategy's; an explicit one brings its own
            weights unless the run gives weights too).
        threads: Threads Crocoddyl evaluates the nodes with (``None``: one per core this
            process may use, at most :data:`MAX_THREADS`; a sweep pins each run to one core).
            The results are bit-identical whatever the number; only the time changes.
    """

    horizon: int = 20
    factor: int = 4
    strategy: str = "fast"
    max_iterations: int | None = None
    deadline_share: float = 0.75  # [-]
    deadline_budget: bool = True
    solve_cost: SolveCost = field(default_factory=SolveCost)
    warm_regularization: bool | None = None
    regularization_decay: float | None = None  # [-]
    warmup_iterations: int = 100
    feedback: bool | None = None
    sim_dt: float = 0.002  # [s]
    tail_nodes: int | None = None
    tail_factor: int | None = None
    stop_threshold: float | None = None  # [-]
    line_search: tuple[float, ...] | None = None  # [-]
    angle_beta: float = 1.0  # [-]
    angle_margin: float = 0.002  # [rad]
    pmpc_formulation: str = "pacro"
    problem: ProblemSettings | None = None
    threads: int | None = None
    compute_delay: int = 0
    measured_delay: bool = False
    delay_source: str = "wall"

    def __post_init__(self) -> None:
        if self.delay_source not in DELAY_SOURCES:
            raise UnknownNameError("delay source", self.delay_source, DELAY_SOURCES)
        if self.strategy not in STRATEGIES:
            raise UnknownNameError("strategy", self.strategy, STRATEGIES)
        if self.pmpc_formulation not in PMPC_FORMULATIONS:
            raise UnknownNameError("PMPC formulation", self.pmpc_formulation, PMPC_FORMULATIONS)
        for name in ("horizon", "factor", "warmup_iterations"):
            _positive_int(name, getattr(self, name))
        _check_delay(self.compute_delay, self.factor, self.horizon)
        _positive_int("max_iterations", self.max_iterations, allow_none=True)
        _positive_int("tail_factor", self.tail_factor, allow_none=True)
        _positive_int("threads", self.threads, allow_none=True)
        for name in ("warm_regularization", "feedback"):
            _optional_bool(name, getattr(self, name))
        if not isinstance(self.deadline_budget, bool):
            raise ParameterError("deadline_budget", self.deadline_budget, "True or False")
        if self.tail_nodes is not None and not (
            isinstance(self.tail_nodes, int) and 0 <= self.tail_nodes < self.horizon
        ):
            raise ParameterError("tail_nodes", self.tail_nodes, f"in [0, {self.horizon - 1}]")
        if not isinstance(self.solve_cost, SolveCost):
            raise ParameterError("solve_cost", self.solve_cost, "a SolveCost")
        if not (is_finite(self.deadline_share) and 0 < self.deadline_share <= 1):
            raise ParameterError("deadline_share", self.deadline_share, "in (0, 1]")
        decay = self.regularization_decay
        if decay is not None and not (is_finite(decay) and decay >= 1):
            raise ParameterError("regularization_decay", decay, "a finite number >= 1")
        th = self.stop_threshold
        if th is not None and not (is_finite(th) and th > 0):
            raise ParameterError("stop_threshold", th, "a finite number > 0")
        if self.line_search is not None:
            _check_line_search(self.line_search)
        for name in ("sim_dt", "angle_beta"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        if not (is_finite(self.angle_margin) and self.angle_margin >= 0):
            raise ParameterError("angle_margin", self.angle_margin, "a finite number >= 0 [rad]")
        if self.problem is not None and not isinstance(self.problem, ProblemSettings):
            raise ParameterError("problem", self.problem, "a ProblemSettings or None")

    @property
    def node_dt(self) -> float:
        """Duration of the first node(s) [s]."""
        return self.factor * self.sim_dt


def _check_line_search(alphas: tuple[float, ...]) -> None:
    if not (isinstance(alphas, tuple) and alphas
            and all(is_finite(a) and 0 < a <= 1 for a in alphas)):  # fmt: skip
        raise ParameterError("line_search", alphas, "a non-empty tuple of step lengths in (0, 1]")


@dataclass(frozen=True)
class SolverSettings:
    """How each online solve runs, resolved: no field is left to a default.

    Attributes:
        max_iterations: BoxFDDP iterations per online solve (a warm-started solve stops
            earlier once within ``stop_threshold`` of a stationary point) [-].
        iterations_rule: Why the cap is what it is (the rule and its inputs).
        stop_threshold: Crocoddyl's ``th_stop`` [-].
        warm_regularization: Each solve starts at the regularisation the previous one ended
            with (else at Crocoddyl's minimum).
        regularization_decay: That regularisation divided by this between solves [-].
        warmup_iterations: Iterations of the first solve at reset [-].
        line_search: Step lengths the line search tries, in order [-].
    """

    max_iterations: int
    iterations_rule: str
    stop_threshold: float  # [-]
    warm_regularization: bool
    regularization_decay: float  # [-]
    warmup_iterations: int
    line_search: tuple[float, ...]  # [-]

    def __post_init__(self) -> None:
        _positive_int("solver.max_iterations", self.max_iterations)
        _positive_int("solver.warmup_iterations", self.warmup_iterations)
        if not (is_finite(self.stop_threshold) and self.stop_threshold > 0):
            raise ParameterError("solver.stop_threshold", self.stop_threshold, "> 0")
        if not isinstance(self.warm_regularization, bool):
            raise ParameterError("solver.warm_regularization", self.warm_regularization,
                                 "True or False")  # fmt: skip
        if not (is_finite(self.regularization_decay) and self.regularization_decay >= 1):
            raise ParameterError("solver.regularization_decay", self.regularization_decay,
                                 "a finite number >= 1")  # fmt: skip
        _check_line_search(self.line_search)


@dataclass(frozen=True)
class ControllerSettings:
    """One controller of one run, resolved: what :class:`~pacro.control.MpcController` builds.

    Attributes:
        horizon: Number of nodes H.
        factor: Integration factor f of the first ``horizon - tail_nodes`` nodes.
        sim_dt: Simulation timestep [s].
        tail_nodes: Nodes at the end of the horizon that last ``tail_factor`` x sim_dt.
        tail_factor: Integration factor of the tail nodes.
        feedback: Feedback gains applied at the simulation rate between solves (else each
            solve's torque is held until the next).
        angle_beta: PMPC: scale of the preplanned angle profile bounding the tilt [-].
        angle_margin: PMPC: added to that bound [rad].
        solver: How each solve runs.
        problem: The online problem's formulation, its cost weights included (the
            ``report`` formulation's zero tilt weights among them).
        pmpc_formulation: PMPC's tilt costs (:data:`PMPC_FORMULATIONS`; plain MPC:
            ``"pacro"``).
        compute_delay: Steps from the state a solve starts from to the instant its torques
            act; meanwhile the previous solution's torques and gains act.
        measured_delay: Each solve's time, rounded up, is its delay (the previous one's is
            the next forecast's; ``compute_delay`` the first's).
        delay_source: ``wall`` (the solve's own wall time) or ``drawn``.
        delay_distribution: The committed distribution drawn from (``controller/kind``;
            ``""``: none).
        delay_seed: Seed of the draws (the run's noise seed).
    """

    horizon: int
    factor: int
    sim_dt: float  # [s]
    tail_nodes: int
    tail_factor: int
    feedback: bool
    angle_beta: float  # [-]
    angle_margin: float  # [rad]
    solver: SolverSettings
    problem: ProblemSettings
    pmpc_formulation: str = "pacro"
    compute_delay: int = 0
    measured_delay: bool = False
    delay_source: str = "wall"
    delay_distribution: str = ""
    delay_seed: int = 0

    def __post_init__(self) -> None:
        _positive_int("horizon", self.horizon)
        if self.delay_source not in DELAY_SOURCES:
            raise UnknownNameError("delay source", self.delay_source, DELAY_SOURCES)
        if not (isinstance(self.delay_seed, int) and self.delay_seed >= 0):
            raise ParameterError("delay_seed", self.delay_seed, "an integer >= 0")
        if self.pmpc_formulation not in PMPC_FORMULATIONS:
            raise UnknownNameError("PMPC formulation", self.pmpc_formulation, PMPC_FORMULATIONS)
        _positive_int("factor", self.factor)
        _check_delay(self.compute_delay, self.factor, self.horizon)
        _positive_int("tail_factor", self.tail_factor)
        if not (isinstance(self.tail_nodes, int) and 0 <= self.tail_nodes < self.horizon):
            raise ParameterError("tail_nodes", self.tail_nodes, f"in [0, {self.horizon - 1}]")
        if not isinstance(self.feedback, bool):
            raise ParameterError("feedback", self.feedback, "True or False")
        if not (is_finite(self.sim_dt) and self.sim_dt > 0):
            raise ParameterError("sim_dt", self.sim_dt, "a finite number > 0 [s]")
        if not (is_finite(self.angle_beta) and self.angle_beta > 0):
            raise ParameterError("angle_beta", self.angle_beta, "a finite number > 0")
        if not (is_finite(self.angle_margin) and self.angle_margin >= 0):
            raise ParameterError("angle_margin", self.angle_margin, "a finite number >= 0")
        if not isinstance(self.solver, SolverSettings):
            raise ParameterError("solver", self.solver, "a SolverSettings")
        if not isinstance(self.problem, ProblemSettings):
            raise ParameterError("problem", self.problem, "a ProblemSettings")

    @property
    def node_dt(self) -> float:
        """Duration of the first node(s) [s]."""
        return self.factor * self.sim_dt

    @property
    def node_factors(self) -> list[int]:
        """Duration of each node in simulation steps."""
        n = self.horizon - self.tail_nodes
        return [self.factor] * n + [self.tail_factor] * self.tail_nodes

    @property
    def lookahead(self) -> float:
        """Time covered by the horizon [s]."""
        return sum(self.node_factors) * self.sim_dt

    @property
    def iterations(self) -> int:
        """Iteration cap per online solve."""
        return self.solver.max_iterations
