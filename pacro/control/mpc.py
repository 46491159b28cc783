"""Receding-horizon controllers: MPC and preplanned MPC (PMPC) on Crocoddyl's BoxFDDP."""

from __future__ import annotations

import math
import time
from collections import deque

import crocoddyl
import numpy as np
import pinocchio as pin

from ..exceptions import ParameterError
from ..tasks.trajectories import Trajectory
from .controller import SolveStats
from .delays import DRAWN, DelayDraws, steps_of
from .problem import N_ARM, ProblemFactory
from .settings import ControllerSettings


class MpcController:
    """MPC (tracking a tip trajectory) or PMPC (plus the preplanned angle bounds).

    Built once; :meth:`reset` warm-starts it at an initial state, :meth:`step` returns the arm
    torques for the current MuJoCo state and time. Problems, data and the solver are created in
    the constructor; the loop only updates references and warm starts.

    Args:
        factory: Problem factory of the robot.
        reference: Tip trajectory to follow.
        settings: The resolved controller settings (:func:`pacro.control.strategy.resolve`).
        angle_profile: PMPC: per-simulation-step absolute rotation vector of the preplanned
            pendulum (N x 3); ``None`` for plain MPC.
        state_plan: PMPC: per-simulation-step preplanned state (N x nx), the reference of the
            terminal ``terminal_plan`` cost.
    """

    def __init__(self, factory: ProblemFactory, reference: Trajectory,
                 settings: ControllerSettings,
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
        # The angle barrier's cost data of each running node, read after each solve (outside
        # its timing): the cost is positive exactly where the tilt is beyond the bound.
        self._barrier_data = [d.differential.costs.costs["angle_barrier"]
                              for d in self.problem.runningDatas] if self.pmpc else []  # fmt: skip
        # Acceleration references: the plan's mean acceleration over each node (else zero).
        nv = factory.model.nv
        has_plan = self._state_plan is not None and bool(self.handles.acceleration)
        # Contiguous: np.take of rows from a column slice is several times slower.
        self._v_plan = np.ascontiguousarray(self._state_plan[:, -nv:]) if has_plan else None
        # Per solve, all nodes at once: (v[s + o[k+1]] - v[s + o[k]]) / dt_k into buffers
        # (the same operations per element as node by node; a third of the solve's Python time
        # was these 40 small ufunc calls).
        self._node_dts = np.asarray(dts)[:, None]
        self._a_refs = np.zeros((h, nv))
        self._a_rows = list(self._a_refs)  # row views, built once
        self._v_next = np.zeros((h, nv))
        self._node_steps = np.zeros(h, dtype=int), np.zeros(h, dtype=int)
        f = settings.factor
        self.solver = crocoddyl.SolverBoxFDDP(self.problem)
        solver = settings.solver
        self.solver.alphas = list(solver.line_search)
        self.solver.th_stop = solver.stop_threshold
        self._xs: list[np.ndarray] = []
        self._us: list[np.ndarray] = []
        self.nu = factory.nu
        self.stats = SolveStats()
        self._step = 0
        self._u = np.zeros(N_ARM)
        self._u0 = np.zeros(self.nu)
        self._gain = np.zeros((self.nu, factory.state.ndx))
        self._x_nominal = np.zeros((f + 1, factory.state.nx))
        self._nominal_weights = (np.arange(f + 1) / f)[:, None]  # j / f, as a column
        self._last_solve_step = n_total - 1 - int(self._offsets[-1])
        self._limits = factory.torque_limits  # the actuators' (plans keep a margin)
        # The model's own rotor inertia, and the one in use (plus an estimate: adapt_inertia).
        self._armature0 = np.array(factory.model.armature[:N_ARM])
        self._armature = self._armature0.copy()
        self._iterations = solver.max_iterations
        self._warm_reg = solver.warm_regularization
        self._reg_decay = solver.regularization_decay
        self._feedback = settings.feedback
        self._reg_min = float(self.solver.reg_min)
        self._reg = self._reg_min
        # Computation delay: the policy of a solve (its first two nodes' torques, gains and
        # nominal states) acts from `delay` steps after the state it started from.
        self._delay = settings.compute_delay
        self._measured = settings.measured_delay
        self._max_delay = (settings.horizon - 1) * f
        if self._measured:
            self._delay = max(1, self._delay)  # the first forecast's expectation
        self._delay0 = self._delay
        # A drawn delay: each solve acts after a time drawn from the measured distribution
        # (replayable), not after its own wall time.
        self._draws = DelayDraws(settings.delay_distribution, settings.delay_seed) if (
            self._measured and settings.delay_source == DRAWN) else None
        if self._delay:
            nx, ndx = factory.state.nx, factory.state.ndx
            top = self._max_delay if self._measured else self._delay
            # Nodes per policy: those until the next solution acts, and one; slots: solutions
            # in flight (one solve every f steps, each acting `delay` steps later). Same count.
            slots = top // f + 2
            self._policies = [Policy(f, slots, self.nu, nx, ndx) for _ in range(slots)]
            # (slot, step it acts from, step its plan starts at)
            self._pending: deque[tuple[int, int, int]] = deque()
            self._active, self._active_start = 0, 0
            self._model, self._data = factory.model, factory.model.createData()
            self._tau = np.zeros(factory.model.nv)
            self._xf = np.zeros(nx)

    # -- internals --------------------------------------------------------------------------
    def _set_references(self, sim_step: int) -> None:
        offsets = self._offsets
        for k, residual in enumerate(self.handles.tip):
            residual.reference = self._targets[sim_step + offsets[k]]
        if self.pmpc:
            for k, activation in enumerate(self.handles.angle):
                activation.bounds = self._angle_bounds[sim_step + offsets[k]]
        if self._v_plan is not None:
            a, v_next, (start, end) = self._a_refs, self._v_next, self._node_steps
            np.add(offsets[:-1], sim_step, out=start)
            np.add(offsets[1:], sim_step, out=end)
            np.take(self._v_plan, end, axis=0, out=v_next)
            np.take(self._v_plan, start, axis=0, out=a)
            np.subtract(v_next, a, out=a)
            np.divide(a, self._node_dts, out=a)
            for residual, row in zip(self.handles.acceleration, self._a_rows, strict=True):
                residual.reference = row
        self._set_terminal(sim_step)

    def _set_terminal(self, sim_step: int) -> None:
        if self.handles.plan is not None and self._state_plan is not None:
            self.handles.plan.reference = self._state_plan[sim_step + self._offsets[-1]]

    def _solve(self, x: np.ndarray, sim_step: int, iterations: int, warm: bool) -> int:
        """Solve from state ``x`` at ``sim_step``; returns the iterations done."""
        self._set_references(sim_step)
        self.problem.x0 = x
        if warm:  # shift the previous solution by one node, the measured state first
            us = self._us[1:] + [self._us[-1]]
            xs = [x] + self._xs[2:] + [self._xs[-1]]
        else:
            xs = [x] * (self.settings.horizon + 1)
            us = [self.factory.u_ref] * self.settings.horizon
        # NaN: Crocoddyl starts from its minimum regularisation.
        init_reg = self._reg if self._warm_reg and warm else math.nan
        self.solver.solve(xs, us, iterations, False, init_reg)
        done = int(self.solver.iter)
        self._reg = max(float(self.solver.preg) / self._reg_decay, self._reg_min)
        # Each access to solver.xs/us/K converts the whole trajectory: read them once.
        self._xs, self._us = self.solver.xs, self.solver.us
        self._u0[:] = self._us[0]
        if self._feedback:
            self._gain[:] = self.solver.K[0]
            # Nominal states between this solve and the next: x + (j / f) (x_next - x).
            nominal = self._x_nominal
            np.multiply(self._nominal_weights, self._xs[1] - x, out=nominal)
            np.add(nominal, x, out=nominal)
        return done

    def _forecast(self, x: np.ndarray, step: int) -> np.ndarray:
        """The state ``delay`` steps after ``step`` under the policies that will act then.

        That is where the next solution's torques will act: the acting policy, then each
        solution in flight from the step it acts (the planner's model, MuJoCo's Euler).
        """
        dt, xf, nq = self.settings.sim_dt, self._xf, self._model.nq
        xf[:] = x
        slot, start = self._active, self._active_start
        pending = list(self._pending)
        for i in range(self._delay):
            while pending and pending[0][1] <= step + i:
                slot, _, start = pending.pop(0)
            u = self._policies[slot].torque(xf, step + i - start, self._feedback)
            self._tau[:N_ARM] = np.clip(u, -self._limits, self._limits)
            a = pin.aba(self._model, self._data, xf[:nq], xf[nq:], self._tau)
            xf[nq:] += dt * a
            xf[:nq] += dt * xf[nq:]
        return xf

    # -- public API -------------------------------------------------------------------------
    @property
    def threads(self) -> int:
        """Crocoddyl's threads for the nodes' dynamics and derivatives (its build's default).

        ``pacro serve``'s solver process sets it (``--solver-threads``): two threads on a core
        the loop shares wait on each other.
        """
        return int(self.problem.nthreads)

    @threads.setter
    def threads(self, n: int) -> None:
        if not (isinstance(n, int) and n >= 1):
            raise ParameterError("threads", n, "an integer >= 1")
        self.problem.nthreads = n

    def adapt_inertia(self, extra: np.ndarray) -> None:
        """Solve with the arm joints' rotor inertia raised by ``extra`` [kg m^2] (4 values).

        An estimator's learned inertia beyond the model's (``Estimator.armature``): it enters
        the problems' dynamics, their feedback gains and the delay's forecast, which share
        the factory's Pinocchio model, from the next solve on. Never below no inertia;
        :meth:`reset` returns to the model's own.
        """
        np.add(self._armature0, extra, out=self._armature)
        np.maximum(self._armature, 0.0, out=self._armature)
        self.factory.model.armature[:N_ARM] = self._armature

    def policy(self, nodes: int) -> Policy:
        """A policy buffer of ``nodes`` nodes for :meth:`solve_policy` (built once)."""
        s = self.factory.state
        return Policy(self.settings.factor, nodes, self.nu, s.nx, s.ndx)

    def solve_policy(self, x: np.ndarray, t: float, out: Policy) -> int:
        """One online solve from state ``x`` for time ``t`` [s], its policy into ``out``.

        For a solver that runs beside the loop (``pacro serve``): the state is where the
        solution will act (forecast by the caller), the policy its first nodes' torques, gains
        and nominal states. Warm-started from the previous solve; returns the iterations.
        """
        sim_step = min(int(round(t / self.settings.sim_dt)), self._last_solve_step)
        done = self._solve(np.asarray(x, dtype=float), sim_step, self._iterations, True)
        out.load(self.solver, x, self.settings.factor)
        return done

    def reset(self, x0: np.ndarray) -> None:
        """Forget the past and solve the first problem at ``x0`` (warm-up, not timed online)."""
        self.stats = SolveStats()
        self.factory.model.armature[:N_ARM] = self._armature0
        self._step = 0
        self._u[:] = self.factory.u_ref[:N_ARM]
        self._solve(np.asarray(x0, dtype=float), 0, self.settings.solver.warmup_iterations,
                    False)  # fmt: skip
        if self._draws is not None:
            self._draws.reset()
        if self._delay:
            self._delay = self._delay0
            self._pending.clear()
            self._active, self._active_start = 0, 0
            self._policies[0].load(self.solver, x0, self.settings.factor)

    def _step_delayed(self, x: np.ndarray, t: float) -> np.ndarray:
        """:meth:`step` with a computation delay."""
        f, s = self.settings.factor, self._step
        while self._pending and self._pending[0][1] <= s:  # a solution acts from now
            self._active, _, self._active_start = self._pending.popleft()
        if s % f == 0:
            start = time.perf_counter()
            sim_step = min(int(round(t / self.settings.sim_dt)) + self._delay,
                           self._last_solve_step)  # fmt: skip
            x_act = self._forecast(x, s)
            done = self._solve(x_act, sim_step, self._iterations, True)
            busy = {self._active, *(p[0] for p in self._pending)}
            slot = next(i for i in range(len(self._policies)) if i not in busy)
            self._policies[slot].load(self.solver, x_act, f)
            elapsed = time.perf_counter() - start
            if self._measured:  # it acts once computed, on the step its plan starts from
                took = elapsed if self._draws is None else self._draws.draw()
                late = steps_of(took, self.settings.sim_dt, self._delay, self._max_delay)
                self._pending.append((slot, s + late, s + self._delay))
                self._delay = min(late, self._max_delay)  # the next forecast's expectation
            else:
                self._pending.append((slot, s + self._delay, s + self._delay))
            self.stats.times.append(elapsed)
            self.stats.iterations.append(done)
            self.stats.costs.append(float(self.solver.cost))
            if self._barrier_data:
                self.stats.barrier_active.append(sum(d.cost > 0.0 for d in self._barrier_data))
        policy = self._policies[self._active]
        self._u[:] = policy.torque(x, s - self._active_start, self._feedback)
        self._step += 1
        np.clip(self._u, -self._limits, self._limits, out=self._u)
        return self._u

    def step(self, x: np.ndarray, t: float) -> np.ndarray:
        """Arm torques for state ``x`` (q, v) at simulation time ``t`` [s].

        Re-solves every ``factor`` calls (from the state given), holding the torque or applying
        the feedback gains in between. The returned array is reused by the next call.
        """
        if self._delay:
            return self._step_delayed(x, t)
        f = self.settings.factor
        j = self._step % f
        if j == 0:
            start = time.perf_counter()
            # References are indexed by the time given (held after the end of the task).
            sim_step = min(int(round(t / self.settings.sim_dt)), self._last_solve_step)
            done = self._solve(x, sim_step, self._iterations, True)
            self.stats.times.append(time.perf_counter() - start)
            self.stats.iterations.append(done)
            self.stats.costs.append(float(self.solver.cost))
            if self._barrier_data:
                self.stats.barrier_active.append(sum(d.cost > 0.0 for d in self._barrier_data))
            self._u[:] = self._u0[:N_ARM]
        elif self._feedback:
            u = self._u0 - self._gain @ (x - self._x_nominal[j])
            self._u[:] = u[:N_ARM]
        self._step += 1
        np.clip(self._u, -self._limits, self._limits, out=self._u)
        return self._u


class Policy:
    """A solution's first nodes as a policy over its first ``nodes x f`` steps (built once).

    Step ``i`` applies node ``n = i // f``'s torque, with its feedback gains about the nominal
    state interpolated between that node's state and the next.
    """

    def __init__(self, f: int, nodes: int, nu: int, nx: int, ndx: int) -> None:
        self.f, self.nodes = f, nodes
        self.u = np.zeros((nodes, nu))
        self.K = np.zeros((nodes, nu, ndx))
        self.nominal = np.zeros((nodes * f + 1, nx))
        self._w = (np.arange(f + 1) / f)[:, None]

    def load(self, solver, x0: np.ndarray, f: int) -> None:
        """Take the solver's solution that starts at ``x0``."""
        xs, us, K = solver.xs, solver.us, solver.K
        last = len(us) - 1
        prev = x0
        for i in range(self.nodes):
            n = min(i, last)
            self.u[i], self.K[i] = us[n], K[n]
            nxt = xs[min(i + 1, len(xs) - 1)]
            self.nominal[i * f : (i + 1) * f + 1] = prev + self._w * (nxt - prev)
            prev = nxt

    def torque(self, x: np.ndarray, i: int, feedback: bool) -> np.ndarray:
        """The torque of step ``i`` at state ``x`` (arm joints)."""
        i = min(i, self.nodes * self.f - 1)
        n = i // self.f
        if not feedback:
            return self.u[n, :N_ARM]
        return (self.u[n] - self.K[n] @ (x - self.nominal[i]))[:N_ARM]
