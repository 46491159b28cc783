"""Receding-horizon controllers: MPC and preplanned MPC (PMPC) on Crocoddyl's BoxFDDP."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import crocoddyl
import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from .budget import SolveCost
from .problem import N_ARM, ProblemFactory, ProblemSettings
from .trajectories import Trajectory

STRATEGIES: tuple[str, ...] = ("fast", "baseline")
"""``baseline``: the report's way (full actuation with zero hinge bounds, up to 100 BoxFDDP
iterations per solve, default stopping threshold); ``fast``: pacro's: warm-started BoxFDDP
(previous solution and regularisation, a tenth of it in plain MPC) that stops at convergence
(mostly one iteration) or at the deadline budget, feedback gains between solves (PMPC and
paths; plain MPC on a setpoint holds each solve's torque), plans with a 10 % torque margin,
and (chosen in :func:`pacro.control.run`) the smooth cost presets
:meth:`CostWeights.smooth_tracking` / :meth:`CostWeights.smooth_setpoint` wherever a plan or a
path is tracked."""
WARM_STARTS: tuple[str, ...] = ("shift", "rollout")
"""How a solve is warm-started from the previous solution: ``shift``: its states and controls
shifted by one node, the first state replaced by the measured one (a gap wherever the plant
left the prediction; the report's way); ``rollout``: its controls shifted, the states rolled
out from the measured state through the model (a feasible start). Both strategies shift: on
experiment 1's MPC grid (with the gains applied between solves on setpoints, as then) the
rollout balanced the one run the shift dropped where the baseline balances, but fell in 10
runs (shift: 1), in 6 where the baseline balances, and its extra
forward pass missed 159 deadlines (shift: 0)
(benchmarks/results/ablations/exp1_mpc_rollout_warm_start)."""


MAX_FAST_ITERATIONS = 20
"""Iteration cap of the fast strategy where the deadline budget allows it (H 5 at f = 4): in
the standard configuration's far setpoints at H 5 f 4 the solves stall at 10 iterations and
the pendulum falls; with up to 20 they balance."""


FAST_TORQUE_MARGIN = 0.1
"""Share of the torque limits the fast strategy's plans keep free (10 %): on the default
circle the time at a limit drops from 10 % of the steps (J3) to below 1 % at the same error;
20 % costs the spiral its accuracy (benchmarks/results/ablations/README.md)."""


REGULARIZATION_DECAY = 10.0
"""Factor plain MPC (fast) divides the warm regularisation by between solves that may take
two iterations or more (Crocoddyl's own decrease factor). Kept whole, a regularisation
raised by one hard solve lingers: the next solves take small steps and stall at their cap,
and far setpoints fall where the baseline balances (experiment 1: 6 falls, two cells worse
than the baseline; with the decay 1 fall, none). With a single iteration per solve (H 20,
f = 1) a solve started too low has no second iteration to recover in: there the decay made
15 runs fall, so it is kept whole. PMPC keeps it whole too (:meth:`MpcSettings.for_run`):
on its experiment-1 grid the decay changed no fall, on the paths it made the standard
configuration's figure-eight (xy) fall (benchmarks/results/ablations/FORMER_STRATEGY.md)."""


@dataclass(frozen=True)
class MpcSettings:
    """Receding-horizon settings.

    Attributes:
        horizon: Number of nodes H.
        factor: Integration factor f: node dt = f x sim_dt; one solve every f simulation steps.
        strategy: ``"fast"`` or ``"baseline"`` (see :data:`STRATEGIES`).
        max_iterations: BoxFDDP iterations per solve (``None``: 100 for baseline, up to
            :data:`MAX_FAST_ITERATIONS` for fast, fewer where the deadline budget says they
            would not fit: a warm-started solve stops as soon as it converges, mostly after
            one iteration, and spends more where the task changes).
        deadline_share: Fast: share of the control period (f x sim_dt) a solve may spend
            iterating; the rest absorbs timing jitter [-].
        deadline_budget: Fast: cap the iterations at what ``solve_cost`` predicts fits in
            ``deadline_share`` of the control period (on by default; deterministic: the same
            cap for every solve of a run, whatever the machine's load).
        solve_cost: Worst-case solve times the budget is computed from (see
            :class:`~pacro.control.budget.SolveCost`; fitted on the benchmark machine).
        deadline_guard: Fast: enforce ``deadline_share`` with the clock (off by default).
            A solve then depends on the machine's speed wherever the guard cuts it (counted
            in :attr:`SolveStats.cuts`); off, every run is bit-reproducible. On the 145
            experiment-1 MPC runs where one iteration per solve fell and the baseline
            balanced, the guarded budget falls in 69, the unguarded one in 4
            (benchmarks/results/ablations/README.md).
        warm_regularization: Start each solve at the regularisation the previous one ended
            with instead of Crocoddyl's minimum (``None``: on for fast, off for baseline).
            Where the task changes fast, a solve that starts at the minimum first rejects
            every step length of several line searches (each a full set of rollouts) while
            its regularisation grows tenfold per iteration.
        regularization_decay: With ``warm_regularization``: a solve starts at the
            regularisation the previous one ended with divided by this [-] (at least
            Crocoddyl's minimum; 1 keeps it; ``None``: :data:`REGULARIZATION_DECAY` where a
            solve may take two iterations or more, 1 where it has one, and 1 for PMPC, see
            :meth:`for_run`).
        warm_start: One of :data:`WARM_STARTS` (``None``: ``shift``). After a large
            disturbance the shifted start has a gap at its first node that FDDP spends
            iterations closing; the rollout starts feasible, but from controls planned for
            another state, and measured worse on experiment 1 (:data:`WARM_STARTS`).
        warmup_iterations: Iterations of the first solve at reset (not counted as online time).
        feedback: Apply the solver's feedback gains at the simulation rate between solves
            (``None``: on for fast, off for baseline; off for plain MPC on a setpoint, see
            :meth:`for_run`).
        feedback_scaling: With ``feedback``: where the correction would push a joint past
            its torque limit, scale the whole correction down (every joint alike) until that
            joint just reaches it, instead of clipping that joint alone (``None``: off). On
            plain MPC's setpoints it balanced the run the clipped gains drop, but dropped
            another where the baseline balances (standard H 5 f = 4, (x, 0.1, -1);
            benchmarks/results/ablations/exp1_mpc_feedback_scaled).
        sim_dt: Simulation (MuJoCo) timestep [s].
        tail_nodes: The last ``tail_nodes`` nodes last ``tail_factor`` x sim_dt each instead of
            ``factor`` x sim_dt: a longer look-ahead for the same number of nodes (``None``:
            none). PMPC gets its look-ahead from the plan instead (``terminal_plan``).
        tail_factor: Integration factor of the tail nodes (``None``: 2 x factor).
        stop_threshold: Crocoddyl's stopping threshold ``th_stop`` (``None``: Crocoddyl's
            default 5e-5 for baseline, 1e-3 for fast: a warm-started solve stops after the
            iteration that brings it within this of a stationary point).
        line_search: Step lengths the line search tries (``None``: Crocoddyl's ten halvings).
            Near convergence a failed line search costs one rollout per step length; cutting
            it short costs robustness (small steps are what converges the hard solves).
        angle_beta: PMPC: scale of the preplanned angle profile that bounds the tilt [-].
        angle_margin: PMPC: added to the bound [rad].
        problem: Problem formulation (``None``: the strategy's default).
    """

    horizon: int = 20
    factor: int = 4
    strategy: str = "fast"
    max_iterations: int | None = None
    warmup_iterations: int = 100
    deadline_share: float = 0.75  # [-]
    deadline_budget: bool = True
    solve_cost: SolveCost = field(default_factory=SolveCost)
    deadline_guard: bool = False
    warm_regularization: bool | None = None
    regularization_decay: float | None = None  # [-]
    warm_start: str | None = None
    feedback: bool | None = None
    feedback_scaling: bool | None = None
    sim_dt: float = 0.002  # [s]
    tail_nodes: int | None = None
    tail_factor: int | None = None
    stop_threshold: float | None = None
    line_search: tuple[float, ...] | None = None
    angle_beta: float = 1.0
    angle_margin: float = 0.002  # [rad]
    problem: ProblemSettings | None = None

    def __post_init__(self) -> None:
        if self.strategy not in STRATEGIES:
            raise UnknownNameError("strategy", self.strategy, STRATEGIES)
        for name in ("horizon", "factor", "warmup_iterations"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise ParameterError(name, value, "an integer >= 1")
        for name in ("warm_regularization", "feedback", "feedback_scaling"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, bool):
                raise ParameterError(name, value, "True, False or None")
        if self.warm_start is not None and self.warm_start not in WARM_STARTS:
            raise UnknownNameError("warm_start", self.warm_start, WARM_STARTS)
        if self.max_iterations is not None and not (
            isinstance(self.max_iterations, int) and self.max_iterations >= 1
        ):
            raise ParameterError("max_iterations", self.max_iterations, "an integer >= 1")
        if self.tail_nodes is not None and not (
            isinstance(self.tail_nodes, int) and 0 <= self.tail_nodes < self.horizon
        ):
            raise ParameterError("tail_nodes", self.tail_nodes, f"in [0, {self.horizon - 1}]")
        if self.tail_factor is not None and not (
            isinstance(self.tail_factor, int) and self.tail_factor >= 1
        ):
            raise ParameterError("tail_factor", self.tail_factor, "an integer >= 1")
        if not isinstance(self.solve_cost, SolveCost):
            raise ParameterError("solve_cost", self.solve_cost, "a SolveCost")
        if not (is_finite(self.deadline_share) and 0 < self.deadline_share <= 1):
            raise ParameterError("deadline_share", self.deadline_share, "in (0, 1]")
        decay = self.regularization_decay
        if decay is not None and not (is_finite(decay) and decay >= 1):
            raise ParameterError("regularization_decay", self.regularization_decay,
                                 "a finite number >= 1")  # fmt: skip
        for name in ("sim_dt", "angle_beta"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")
        if not (is_finite(self.angle_margin) and self.angle_margin >= 0):
            raise ParameterError("angle_margin", self.angle_margin, "a finite number >= 0 [rad]")

    def for_run(self, controller: str, moving_path: bool) -> MpcSettings:
        """The settings the strategy uses for a controller on a task.

        Plain MPC on a moving path has no plan to look beyond its horizon: with the fast
        strategy (and no tail given) it gets a stretched horizon (the last half of the nodes
        twice as long). PMPC keeps the warm regularisation whole (no
        ``regularization_decay`` given): its solves follow a plan, the decay changed no fall
        of experiment 1's PMPC grid and made a path fall (:data:`REGULARIZATION_DECAY`).
        Plain MPC on a setpoint holds each solve's torque until the next (no ``feedback``
        given): after a far step the gains, clipped at J1's limit while the other joints got
        their whole correction, drove the light J3 to tens of rad/s within one control
        period, and one run of experiment 1's MPC grid fell where the baseline balances
        (standard H 10 f = 4, (y, 0.15, -1); benchmarks/results/ablations/exp1_mpc_feedback).
        Held, no run falls where the baseline balances, at the same median error; scaling the
        correction into the limits instead (``feedback_scaling``) dropped another run. Paths
        and PMPC keep the gains.
        """
        settings = self
        fast = self.strategy == "fast"
        if controller == "mpc" and moving_path and fast and self.tail_nodes is None:
            settings = replace(settings, tail_nodes=self.horizon // 2)
        if controller == "pmpc" and fast and self.regularization_decay is None:
            settings = replace(settings, regularization_decay=1.0)
        if controller == "mpc" and not moving_path and fast and self.feedback is None:
            settings = replace(settings, feedback=False)
        return settings

    @property
    def node_dt(self) -> float:
        """Duration of the first node(s) [s]."""
        return self.factor * self.sim_dt

    @property
    def node_factors(self) -> list[int]:
        """Duration of each node in simulation steps."""
        n_tail = self.tail_nodes or 0
        tail = self.tail_factor or 2 * self.factor
        return [self.factor] * (self.horizon - n_tail) + [tail] * n_tail

    @property
    def lookahead(self) -> float:
        """Time covered by the horizon [s]."""
        return sum(self.node_factors) * self.sim_dt

    @property
    def iterations(self) -> int:
        """Iteration budget per online solve."""
        if self.max_iterations is not None:
            return self.max_iterations
        if self.strategy == "baseline":
            return 100
        if not self.deadline_budget:
            return MAX_FAST_ITERATIONS
        seconds = self.deadline_share * self.node_dt
        return self.solve_cost.budget(self.horizon, seconds, MAX_FAST_ITERATIONS)

    @property
    def smooth(self) -> bool:
        """Whether runs use the smooth cost presets (the fast strategy does)."""
        return self.strategy == "fast"

    @property
    def use_warm_regularization(self) -> bool:
        """Whether a solve starts at the regularisation the previous one ended with."""
        if self.warm_regularization is not None:
            return self.warm_regularization
        return self.strategy == "fast"

    @property
    def reg_decay(self) -> float:
        """Factor the warm regularisation is divided by between solves (1: kept whole)."""
        if not self.use_warm_regularization:
            return 1.0
        if self.regularization_decay is not None:
            return float(self.regularization_decay)
        return REGULARIZATION_DECAY if self.iterations > 1 else 1.0

    @property
    def warm_start_mode(self) -> str:
        """The warm start actually used (one of :data:`WARM_STARTS`)."""
        return self.warm_start if self.warm_start is not None else "shift"

    @property
    def use_feedback(self) -> bool:
        """Whether feedback gains are applied between solves."""
        return self.feedback if self.feedback is not None else self.strategy == "fast"

    @property
    def use_feedback_scaling(self) -> bool:
        """Whether the feedback correction is scaled (not clipped) at the torque limits."""
        return self.use_feedback and bool(self.feedback_scaling)

    @property
    def problem_settings(self) -> ProblemSettings:
        """The problem formulation actually used."""
        if self.problem is not None:
            return self.problem
        if self.strategy == "baseline":
            return ProblemSettings(actuation="full")
        return ProblemSettings(actuation="penalized", torque_margin=FAST_TORQUE_MARGIN)


@dataclass
class SolveStats:
    """Per-solve statistics, filled in by the controller.

    Attributes:
        times: Wall time of each online solve [s] (reference update + solve).
        iterations: Solver iterations of each solve.
        costs: Cost after each solve.
        cuts: Solves whose iterations the deadline guard stopped before convergence or the
            iteration cap.
    """

    times: list[float] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    costs: list[float] = field(default_factory=list)
    cuts: int = 0


class MpcController:
    """MPC (tracking a tip trajectory) or PMPC (plus the preplanned angle bounds).

    Built once; :meth:`reset` warm-starts it at an initial state, :meth:`step` returns the arm
    torques for the current MuJoCo state and time. Problems, data and the solver are created in
    the constructor; the loop only updates references and warm starts.

    Args:
        factory: Problem factory of the robot.
        reference: Tip trajectory to follow.
        settings: Horizon, factor, strategy.
        angle_profile: PMPC: per-simulation-step absolute rotation vector of the preplanned
            pendulum (N x 3); ``None`` for plain MPC.
        state_plan: PMPC: per-simulation-step preplanned state (N x nx), the reference of the
            terminal ``terminal_plan`` cost.
    """

    def __init__(self, factory: ProblemFactory, reference: Trajectory, settings: MpcSettings,
                 angle_profile: np.ndarray | None = None,
                 state_plan: np.ndarray | None = None) -> None:  # fmt: skip
        if abs(reference.dt - settings.sim_dt) > 1e-12:
            raise ParameterError("reference.dt", reference.dt, f"= sim_dt ({settings.sim_dt})")
        self.factory = factory
        self.settings = settings
        self.reference = reference
        h = settings.horizon
        factors = settings.node_factors
        # Simulation-step offset of each node (and the terminal one) from the solve time.
        self._offsets = np.concatenate([[0], np.cumsum(factors)]).astype(int)
        # Targets for every simulation step plus one horizon beyond the end (held).
        n_total = reference.t.size + int(self._offsets[-1]) + 1
        self._targets = reference.at(np.arange(n_total) * settings.sim_dt)
        self.pmpc = angle_profile is not None
        if self.pmpc:
            profile = np.abs(np.asarray(angle_profile, dtype=float))
            pad = np.repeat(profile[-1:], n_total - profile.shape[0], axis=0)
            bound = (
                settings.angle_beta * np.vstack([profile, pad])[:n_total] + settings.angle_margin
            )
            self._angle_bounds = [crocoddyl.ActivationBounds(-b, b) for b in bound]
        self._state_plan = None
        if state_plan is not None:
            plan = np.asarray(state_plan, dtype=float)
            pad = np.repeat(plan[-1:], max(0, n_total - plan.shape[0]), axis=0)
            self._state_plan = np.vstack([plan, pad])[:n_total]
        dts = [k * settings.sim_dt for k in factors]
        self.problem, self.handles = factory.build(h, dts, with_angle_barrier=self.pmpc)
        # Acceleration references: the plan's mean acceleration over each node (else zero).
        nv = factory.model.nv
        has_plan = self._state_plan is not None and bool(self.handles.acceleration)
        self._v_plan = self._state_plan[:, -nv:] if has_plan else None  # a view, not a copy
        self._node_dts = np.asarray(dts)
        self._a_ref = np.zeros(nv)
        f = settings.factor
        self.solver = crocoddyl.SolverBoxFDDP(self.problem)
        if settings.line_search is not None:
            self.solver.alphas = list(settings.line_search)
        th_stop = settings.stop_threshold
        if th_stop is None and settings.strategy == "fast":
            th_stop = 1e-3
        if th_stop is not None:
            self.solver.th_stop = th_stop
        self._xs: list[np.ndarray] = []
        self._us: list[np.ndarray] = []
        self.nu = factory.nu
        self.stats = SolveStats()
        self._step = 0
        self._u = np.zeros(N_ARM)
        self._u0 = np.zeros(self.nu)
        self._u_last = factory.u_ref.copy()  # arm part: the torque applied last
        self._gain = np.zeros((self.nu, factory.state.ndx))
        self._x_nominal = np.zeros((f + 1, factory.state.nx))
        self._last_solve_step = n_total - 1 - int(self._offsets[-1])
        self._guard = settings.strategy == "fast" and settings.deadline_guard
        self._budget_s = settings.deadline_share * settings.node_dt
        self._limits = factory.torque_limits  # the actuators' (plans keep a margin)
        self._warm_reg = settings.use_warm_regularization
        self._reg_decay = settings.reg_decay
        self._rollout = settings.warm_start_mode == "rollout"
        self._feedback = settings.use_feedback
        self._scale_feedback = settings.use_feedback_scaling
        self._reg_min = float(self.solver.reg_min)
        self._reg = self._reg_min

    # -- internals --------------------------------------------------------------------------
    def _set_references(self, sim_step: int) -> None:
        offsets = self._offsets
        for k, residual in enumerate(self.handles.tip):
            residual.reference = self._targets[sim_step + offsets[k]]
        if self.pmpc:
            for k, activation in enumerate(self.handles.angle):
                activation.bounds = self._angle_bounds[sim_step + offsets[k]]
        if self._v_plan is not None:
            v, a = self._v_plan, self._a_ref
            for k, residual in enumerate(self.handles.acceleration):
                np.subtract(v[sim_step + offsets[k + 1]], v[sim_step + offsets[k]], out=a)
                a /= self._node_dts[k]
                residual.reference = a
        self._set_terminal(sim_step)

    def _set_rate_reference(self) -> None:
        if self.handles.rate is not None:
            self._u_last[:N_ARM] = self._u
            self.handles.rate.reference = self._u_last

    def _set_terminal(self, sim_step: int) -> None:
        if self.handles.plan is not None and self._state_plan is not None:
            self.handles.plan.reference = self._state_plan[sim_step + self._offsets[-1]]

    def _iterate(self, xs: list, us: list, iterations: int, deadline: float,
                 init_reg: float, feasible: bool) -> int:  # fmt: skip
        """One iteration per call until converged, capped, or the next would miss ``deadline``.

        Returns the iterations done.

        Continuing a solve with the previous iterate, its feasibility and regularisation is
        the same iteration a longer solve would take next (plus one rollout).
        """
        solver = self.solver
        start = time.perf_counter()
        solver.solve(xs, us, 1, feasible, init_reg)
        n, now = 1, time.perf_counter()
        while n < iterations and solver.stop >= solver.th_stop:
            if now + (now - start) / n > deadline:
                self.stats.cuts += 1
                break
            solver.solve(solver.xs, solver.us, 1, solver.isFeasible, solver.preg)
            n, now = n + 1, time.perf_counter()
        return n

    def _solve(self, x: np.ndarray, sim_step: int, iterations: int, warm: bool,
               deadline: float | None = None) -> int:  # fmt: skip
        """Solve from state ``x`` at ``sim_step``; returns the iterations done."""
        self._set_references(sim_step)
        self.problem.x0 = x
        feasible = False
        if warm:  # shift the previous solution by one node
            us = self._us[1:] + [self._us[-1]]
            if self._rollout:
                xs = self.problem.rollout(us)
                # A rollout that diverged (non-finite at its end) falls back to the shift.
                feasible = bool(np.isfinite(xs[-1]).all())
            if not feasible:
                xs = [x] + self._xs[2:] + [self._xs[-1]]
        else:
            xs = [x] * (self.settings.horizon + 1)
            us = [self.factory.u_ref] * self.settings.horizon
        # NaN: Crocoddyl starts from its minimum regularisation.
        init_reg = self._reg if self._warm_reg and warm else math.nan
        if deadline is None:
            self.solver.solve(xs, us, iterations, feasible, init_reg)
            done = int(self.solver.iter)
        else:
            done = self._iterate(xs, us, iterations, deadline, init_reg, feasible)
        self._reg = max(float(self.solver.preg) / self._reg_decay, self._reg_min)
        # Each access to solver.xs/us/K converts the whole trajectory: read them once.
        self._xs, self._us = self.solver.xs, self.solver.us
        self._u0[:] = self._us[0]
        if self._feedback:
            self._gain[:] = self.solver.K[0]
            x_next = self._xs[1]
            f = self.settings.factor
            for j in range(f + 1):  # nominal states between this solve and the next
                self._x_nominal[j] = x + (j / f) * (x_next - x)
        return done

    def _scale_correction(self, u: np.ndarray) -> None:
        """Scale ``u``'s feedback correction (about the feedforward) into the torque limits.

        The largest share of the correction, the same for every joint, that keeps each joint
        within its limit: the correction keeps its direction where clipping one joint alone
        would leave the others their whole share.
        """
        ff, lim = self._u0[:N_ARM], self._limits
        arm = u[:N_ARM]
        over = np.abs(arm) > lim
        if not over.any():
            return
        fb = arm - ff
        room = (np.copysign(lim, fb) - ff)[over] / fb[over]  # fb != 0 where over: ff is inside
        arm[:] = ff + max(0.0, min(1.0, float(room.min()))) * fb

    # -- public API -------------------------------------------------------------------------
    def reset(self, x0: np.ndarray) -> None:
        """Forget the past and solve the first problem at ``x0`` (warm-up, not timed online)."""
        self.stats = SolveStats()
        self._step = 0
        self._u[:] = self.factory.u_ref[:N_ARM]  # the rate cost starts from gravity torques
        self._set_rate_reference()
        self._solve(np.asarray(x0, dtype=float), 0, self.settings.warmup_iterations, False)

    def step(self, x: np.ndarray, t: float) -> np.ndarray:
        """Arm torques for state ``x`` (q, v) at simulation time ``t`` [s].

        Re-solves every ``factor`` calls (from the state given), holding the torque or applying
        the feedback gains in between. The returned array is reused by the next call.
        """
        f = self.settings.factor
        j = self._step % f
        if j == 0:
            start = time.perf_counter()
            # References are indexed by the time given (held after the end of the task).
            sim_step = min(int(round(t / self.settings.sim_dt)), self._last_solve_step)
            self._set_rate_reference()
            deadline = start + self._budget_s if self._guard else None
            done = self._solve(x, sim_step, self.settings.iterations, True, deadline)
            self.stats.times.append(time.perf_counter() - start)
            self.stats.iterations.append(done)
            self.stats.costs.append(float(self.solver.cost))
            self._u[:] = self._u0[:N_ARM]
        elif self._feedback:
            u = self._u0 - self._gain @ (x - self._x_nominal[j])
            if self._scale_feedback:
                self._scale_correction(u)
            self._u[:] = u[:N_ARM]
        self._step += 1
        np.clip(self._u, -self._limits, self._limits, out=self._u)
        return self._u
