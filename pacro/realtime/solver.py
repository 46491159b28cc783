"""The online solver as its own process beside ``pacro serve``'s loop (MPC, PMPC).

Crocoddyl's solve holds Python's GIL, so a solver thread would stall the 2 ms loop for the
whole solve; a process does not. :class:`SolverProcess` starts one (``spawn``) that builds
the same run (:func:`pacro.control.prepare`: the same model, plan and settings), lowers its own
priority (``nice`` 10: the loop's ticks come first on a shared core) and then answers
requests: a state forecast for when the solution will act, its time, the estimator's learned
rotor inertia; the answer is the solution's policy (its first nodes' torques, gains and
nominal states, :class:`pacro.control.mpc.Policy`) and how long the solve took. It exits when
its pipe closes, so it never outlives the server.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import time

import numpy as np
import pinocchio as pin

from ..exceptions import PacroError, ParameterError
from ..models import N_ARM

START_TIMEOUT_S = 300.0
"""How long the solver process may take to build the run (a PMPC plan included) [s]."""


class SolverError(PacroError):
    """The solver process failed or stopped answering."""


def _main(conn, task, settings, nodes: int,
          threads: int | None) -> None:  # pragma: no cover - a child process  # fmt: skip
    from ..control import prepare

    try:
        os.nice(10)
    except OSError:
        pass
    controller = prepare(task, settings).controller
    if threads is not None:
        controller.threads = threads
    policy = controller.policy(nodes)
    conn.send(("ready",))
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):  # the server is gone
            return
        if msg[0] == "stop":
            return
        if msg[0] == "reset":
            controller.reset(msg[1])
            conn.send(("reset",))
            continue
        _, x, t, extra = msg
        if extra is not None:
            controller.adapt_inertia(extra)
        start = time.perf_counter()
        done = controller.solve_policy(x, t, policy)
        conn.send(("policy", t, policy.u, policy.K, policy.nominal, done,
                   time.perf_counter() - start))  # fmt: skip


class SolverProcess:
    """A solver process for the run ``(task, settings)`` (started at once; :meth:`close`).

    Args:
        task: The run's task.
        settings: Its resolved settings (an MPC or PMPC controller).
        nodes: Nodes per policy: enough to act until the next solution arrives.
        threads: Crocoddyl's threads in the solve (``None``: its build's default;
            :attr:`pacro.control.mpc.MpcController.threads`).

    Raises:
        SolverError: The process did not come up within :data:`START_TIMEOUT_S`.
    """

    def __init__(self, task, settings, nodes: int, threads: int | None = 1) -> None:
        if threads is not None and not (isinstance(threads, int) and threads >= 1):
            raise ParameterError("threads", threads, "None or an integer >= 1")
        self.threads = threads
        ctx = mp.get_context("spawn")
        self._conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_main, args=(child, task, settings, nodes, threads),
                                   daemon=True, name="pacro-solver")  # fmt: skip
        self.process.start()
        child.close()
        self.busy = False
        if not self._conn.poll(START_TIMEOUT_S) or self._conn.recv()[0] != "ready":
            self.close()
            raise SolverError("the solver process did not start")

    def reset(self, x0: np.ndarray) -> None:
        """Warm up at ``x0`` (blocking)."""
        self._conn.send(("reset", np.asarray(x0, dtype=float)))
        if not self._conn.poll(START_TIMEOUT_S):
            raise SolverError("the solver process did not warm up")
        self._conn.recv()
        self.busy = False

    def request(self, x: np.ndarray, t: float, extra: np.ndarray | None) -> None:
        """Start a solve from ``x`` for time ``t`` [s] (non-blocking; one at a time)."""
        self._conn.send(("solve", np.array(x), float(t),
                         None if extra is None else np.array(extra)))  # fmt: skip
        self.busy = True

    def poll(self, timeout: float = 0.0):
        """The answer of the solve in flight, or ``None`` if it is not ready yet.

        Returns ``(t, u, K, nominal, iterations, seconds)``.
        """
        if not self.busy or not self._conn.poll(timeout):
            return None
        try:
            msg = self._conn.recv()
        except (EOFError, OSError) as e:
            raise SolverError("the solver process died") from e
        self.busy = False
        return msg[1:]

    def close(self) -> None:
        """Stop the process (idempotent)."""
        try:
            self._conn.send(("stop",))
        except (OSError, ValueError):
            pass
        self._conn.close()
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(timeout=5)


class Forecast:
    """The state ``steps`` ahead under a policy (the planner's model, MuJoCo's Euler; built once).

    Args:
        model: The controller's Pinocchio model.
        dt: The loop period [s].
        limits: The actuators' torque limits [N m].
        feedback: Whether the policy applies its gains between nodes.
    """

    def __init__(self, model: pin.Model, dt: float, limits: np.ndarray, feedback: bool) -> None:
        self.model, self.data, self.dt = model, model.createData(), dt
        self.limits, self.feedback = limits, feedback
        self._x = np.zeros(model.nq + model.nv)
        self._tau = np.zeros(model.nv)

    def __call__(self, x: np.ndarray, policy, i0: int, steps: int) -> np.ndarray:
        """``x`` advanced ``steps`` steps, applying ``policy`` from its step ``i0`` on."""
        xf, nq = self._x, self.model.nq
        xf[:] = x
        for i in range(steps):
            self._tau[:N_ARM] = np.clip(policy.torque(xf, i0 + i, self.feedback), -self.limits,
                                        self.limits)  # fmt: skip
            a = pin.aba(self.model, self.data, xf[:nq], xf[nq:], self._tau)
            xf[nq:] += self.dt * a
            xf[:nq] += self.dt * xf[nq:]
        return xf


def steps_for(seconds: float, dt: float, top: int) -> int:
    """A solve of ``seconds`` acts this many loop steps later (at least 1, at most ``top``)."""
    return int(min(max(1, math.ceil(seconds / dt)), top))
