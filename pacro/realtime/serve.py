"""``pacro serve``: the controller as its own process, on the robot's readings as they come.

At every joint reading (the robot sends one per 2 ms tick) it runs the estimator (the
reading, and the motion-capture frames that arrived since, each at its own time), applies the
controller's policy to the estimate, subtracts the estimated disturbance (the rig's
compensation) and sends the torques, stamped with the reading they answer. Frames of the
pole's markers become the pole's direction and hinge angles here, with the controller's own
model and its own joint readings (:class:`~pacro.rig.FrameMaker`): the robot sends only what a
capture system measures.

Nothing waits for anybody: a reading that does not come for ``watchdog_s`` stops the
controller, which says so (``status``) and commands nothing more.

A controller on standby (:attr:`ServeSettings.standby`) runs beside the active one: it
estimates from every reading and frame, tells its estimator the torques the robot says it
applied (the active controller's), solves and computes its own torques, and sends nothing.
When the robot says it holds safe (no command for its watchdog: the active controller died or
hung), it takes over from the next reading on, and the robot hands control back to it.
"""

from __future__ import annotations

import queue
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import ParameterError
from ..models import N_ARM
from ..rig import FrameMaker
from ..rig.sensing import EstimatedSensing
from ..wire import Gate, Link, Status, TorqueCommand, encode, middleware_threads, warm_up
from .clock import HelperThreads, check_seconds, loop_thread
from .robot import bounds_of
from .solver import SolverError, steps_for

if TYPE_CHECKING:
    from ..control.run import PreparedRun
    from .solver import SolverProcess


@dataclass(frozen=True)
class ServeSettings:
    """The controller side's behaviour on the wall clock.

    Attributes:
        watchdog_s: No joint reading for this long stops the controller [s].
        start_timeout_s: Wait this long for the robot's first reading [s].
        max_age_s: A reading or frame later than this beyond the fastest is stale [s].
        priority: ``SCHED_FIFO`` priority of the loop's thread where the OS allows it
            (``None``: the normal scheduler).
        standby: Stand by beside an active controller and take over when the robot holds
            safe (the module's docstring).
    """

    watchdog_s: float = 0.020  # [s]
    start_timeout_s: float = 60.0  # [s]
    max_age_s: float = 0.05  # [s]
    priority: int | None = 10
    standby: bool = False

    def __post_init__(self) -> None:
        check_seconds(self, "watchdog_s", "start_timeout_s", "max_age_s")
        if self.priority is not None and not (isinstance(self.priority, int)
                                              and 1 <= self.priority <= 99):  # fmt: skip
            raise ParameterError("priority", self.priority, "None or an integer in [1, 99]")


@dataclass
class ServeRecord:
    """What the controller side did, per reading it answered, and how it ended.

    Attributes:
        t: The readings' stamps [s].
        estimate: The estimated state (q, v) the policy acted on.
        tau: Torques sent (on standby: computed, sent once it took over) [N m].
        tick: Per reading, estimate + policy + send [s].
        estimator: Per reading, the estimator's share [s].
        reason: Why it stopped.
        dropped: Per topic, the gate's counts.
        skipped: Readings passed over because a newer one was already waiting.
        solves: Wall time of each solve of the solver process [s] (empty for the LQR).
        scheduling: What the loop's thread ran under.
        middleware: What the middleware's threads ran under
            (:class:`~pacro.realtime.clock.HelperThreads`).
        received: Per reading answered, when it arrived (``time.monotonic``, the clock the
            robot's :attr:`~pacro.realtime.robot.RobotRecord.sent` is on) [s].
        answered: Per reading answered, when its torques went out (same clock) [s].
        solver_threads: Crocoddyl's threads in the solver process (``None``: no solver
            process, or its build's default).
        took_over: On standby: the stamp of the first reading it answered itself [s]
            (``None``: it never took over, or it was not on standby).
        solve_iterations: FDDP iterations of each solve (beside :attr:`solves`).
    """

    t: np.ndarray
    estimate: np.ndarray
    tau: np.ndarray
    tick: np.ndarray
    estimator: np.ndarray
    reason: str
    dropped: dict[str, dict[str, int]]
    skipped: int = 0
    solves: np.ndarray = field(default_factory=lambda: np.zeros(0))
    scheduling: str = ""
    middleware: str = ""
    received: np.ndarray = field(default_factory=lambda: np.zeros(0))
    answered: np.ndarray = field(default_factory=lambda: np.zeros(0))
    solver_threads: int | None = None
    took_over: float | None = None
    solve_iterations: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))


class ControllerServer:
    """The estimator and controller of a run behind a link (built once; :meth:`run`).

    Args:
        prepared: The run (:class:`~pacro.control.run.PreparedRun`): its controller, the
            controller's model and the sensing settings its estimator is tuned with.
        link: This side's link (connecting to the robot).
        settings: Watchdog and staleness.
        stop: Set it to end early (SIGINT, SIGTERM).
        solver: For MPC and PMPC, the :class:`~pacro.realtime.solver.SolverProcess` that
            solves beside the loop; the loop applies the latest solution's policy (torques
            plus gains on the estimate) and asks for the next one from the state forecast for
            when it will act. ``None``: the controller's own ``step`` (the LQR).
    """

    def __init__(self, prepared: PreparedRun, link: Link, settings: ServeSettings | None = None,
                 stop: threading.Event | None = None,
                 solver: SolverProcess | None = None) -> None:  # fmt: skip
        self.p, self.link, self.solver = prepared, link, solver
        warm_up()  # the codecs are built now, not on the loop's first messages
        self.s = settings or ServeSettings()
        self.scheduling = ""  # what the loop's thread ran under (set by run)
        self.helpers = HelperThreads(self.s.priority, middleware_threads)
        self.stop = stop or threading.Event()
        cfg = prepared.config
        self.dt = float(cfg.mpc.sim_dt)
        self.steps = prepared.target.t.size - 1
        nq = prepared.pin_model.nq
        self.sensing = EstimatedSensing(cfg.sensing, prepared.pin_model, nq, self.dt)
        self.filter = self.sensing.filter
        self.fractions = cfg.sensing.mocap().fractions
        self.frames = FrameMaker(prepared.pin_model)
        self.compensate = cfg.sensing.compensate_disturbance
        self.limits = np.asarray(prepared.params.torque_limits, dtype=float)
        bounds = bounds_of(prepared.mj_model, self.limits)
        self.gates = {t: Gate(t, bounds, self.s.max_age_s) for t in ("joint_states", "markers")}
        self._readings: queue.SimpleQueue = queue.SimpleQueue()
        self._markers: deque = deque()
        self._ended = threading.Event()
        self._t0 = time.monotonic()
        self.skipped = 0  # readings passed over because a newer one was waiting
        self.x0 = np.concatenate([prepared.q0, np.zeros(prepared.pin_model.nv)])
        armature = self.filter.armature
        adapt = getattr(prepared.controller, "adapt_inertia", None)
        self._adapt = adapt if armature.size else None
        self.solve_times: list[float] = []
        self.solve_iterations: list[int] = []
        if solver is not None:
            from .solver import Forecast

            mpc = prepared.config.mpc
            self.factor, self.feedback = mpc.factor, mpc.feedback
            self.top = (mpc.horizon - 1) * mpc.factor
            self.active = prepared.controller.policy(mpc.horizon)
            self.forecast = Forecast(prepared.pin_model, self.dt, self.limits, self.feedback)
        link.subscribe("joint_states", self._on_reading)
        link.subscribe("markers", self._on_markers)
        link.on_status(self._on_status)
        self._robot_holds = threading.Event()  # the robot said: safe hold
        self.took_over: float | None = None

    def _clock(self) -> float:
        return time.monotonic() - self._t0

    def _on_reading(self, data: bytes, arrival: float) -> None:
        received = time.monotonic()  # the machine's clock: the robot's send times are on it
        msg = self.gates["joint_states"].admit(data, arrival)
        if msg is not None:
            self._readings.put((msg, received))

    def _on_markers(self, data: bytes, arrival: float) -> None:
        msg = self.gates["markers"].admit(data, arrival)
        if msg is not None and len(msg.ids) == len(msg.markers) and max(msg.ids) < len(
                self.fractions):  # fmt: skip
            self._markers.append(msg)

    def _on_status(self, msg: Status) -> None:
        if msg.side == "robot" and msg.state == "ended":
            self._ended.set()
        elif msg.side == "robot" and msg.state == "safe-hold":
            self._robot_holds.set()

    def _status(self, state: str, level: int = 0, reason: str = "") -> None:
        self.link.send_status(Status(self._clock(), "controller", state, level, reason))

    def run(self) -> ServeRecord:
        """Say ready, then answer every reading until the robot ends or the watchdog fires.

        The loop's thread runs as :func:`~pacro.realtime.clock.loop_thread` sets it up.
        """
        with loop_thread(self.s.priority, self.helpers) as self.scheduling:
            return self._run()

    def _run(self) -> ServeRecord:
        n = self.steps + 1
        t, est = np.zeros(n), np.zeros((n, 2 * self.p.pin_model.nq))
        tau, tick, est_time = np.zeros((n, N_ARM)), np.zeros(n), np.zeros(n)
        self._received, self._answered = received, answered = np.zeros(n), np.zeros(n)
        controller, f = self.p.controller, self.filter
        for _ in range(2):  # one step of each at rest first: the first real one is not slower
            controller.reset(self.x0.copy())
            f.reset(self.x0, 0.0, np.zeros(N_ARM))
            f.predict(self.dt) if f.uneven else f.predict()
            f.update_joints(self.x0[:N_ARM])
            controller.step(f.state, 0.0)
        self.solve_times, self.solve_iterations = [], []
        for gate in self.gates.values():  # a new run: the robot's clock starts again
            gate.reset()
        while not self._readings.empty():
            self._readings.get_nowait()
        self._markers.clear()
        self._ended.clear()
        history: deque = deque(maxlen=64)  # (stamp, q_arm): the joints when a frame was taken
        waited = time.monotonic()
        first = None
        waiting = "standby" if self.s.standby else "ready"  # the robot starts on "ready"
        active, self.took_over = not self.s.standby, None  # active: this side sends torques
        self._robot_holds.clear()
        while first is None:  # ready, until the robot's first reading
            self._status(waiting)
            try:
                first, arrived = self._readings.get(timeout=0.05)
            except queue.Empty:
                if self.stop.is_set():
                    return self._record(t, est, tau, tick, est_time, 0, "stopped (signal)")
                if time.monotonic() - waited > self.s.start_timeout_s:
                    return self._record(t, est, tau, tick, est_time, 0, "no robot came")
        self.helpers.take()  # the link is up: its threads exist now
        # Start where the robot is (a restarted controller joins a run under way): the arm at
        # its reading, the pendulum upright and everything at rest until the filter knows more.
        x_init = self.x0.copy()
        x_init[:N_ARM] = first.q
        f.reset(x_init, first.stamp, np.zeros(N_ARM))
        if self.solver is None:
            controller.reset(x_init.copy())
        else:  # the first solution, from where the arm is, before the first torque
            self.solver.reset(x_init)
            self.solver.request(x_init, first.stamp, None)
            self._take(self.solver.poll(timeout=self.s.start_timeout_s))
            next_solve = round(first.stamp / self.dt) + self.factor
        self._status("standby" if self.s.standby else "running")
        reading, i, reason = first, 0, ""

        stamp = first.stamp
        sent = np.zeros(N_ARM)
        while True:
            begin = time.perf_counter()
            last = stamp
            stamp, q_arm = reading.stamp, reading.q
            history.append((stamp, q_arm))
            e0 = time.perf_counter()
            frames = []
            while self._markers and self._markers[0].stamp <= stamp:
                m = self._markers.popleft()
                frames.append(self.frames.make(m.stamp, m.markers, self.fractions[list(m.ids)],
                                               _joints_at(history, m.stamp), stamp))
            if f.uneven:
                for frame in frames:
                    f.predict(frame.arrives)
                    f.update_capture(frame)
                if i:
                    f.predict(stamp)
                    f.update_joints(q_arm)
            else:
                if i:  # one step of dt per tick the robot ran (more when it missed some)
                    for _ in range(max(1, round((stamp - last) / self.dt))):
                        f.predict()
                    f.update_joints(q_arm)
                for frame in frames:
                    f.update_capture(frame)
            x = f.state
            e1 = time.perf_counter()
            if self.solver is None:
                if self._adapt is not None:
                    self._adapt(f.armature)
                u = controller.step(x, stamp)
            else:
                k = round(stamp / self.dt)
                answer = self.solver.poll()
                if answer is not None:
                    self._take(answer)
                u = self.active.torque(x, k - self.start, self.feedback)
                if not self.solver.busy and k >= next_solve:
                    late = steps_for(self.expected, self.dt, self.top)
                    x_act = self.forecast(x, self.active, k - self.start, late)
                    self.solver.request(x_act, (k + late) * self.dt,
                                        f.armature if self._adapt is not None else None)
                    next_solve = k + self.factor
            if self.compensate:
                np.subtract(u, f.unmodelled_torque, out=sent)
            else:
                sent[:] = u
            np.clip(sent, -self.limits, self.limits, out=sent)
            if not active and self._robot_holds.is_set():  # the active one is gone
                active, self.took_over = True, stamp
                self._status("running", 1, f"took over at t = {stamp:.3f} s: the robot held "
                                           "safe")  # fmt: skip
            if active:
                f.apply(sent)
                self.link.publish("joint_commands", encode("joint_commands",
                                                           TorqueCommand(stamp, sent.copy())))
            else:  # what acts on the plant: the active one's torques, as the robot applied them
                f.apply(reading.tau)
            if i < n:
                t[i], est[i], tau[i] = stamp, x, sent
                received[i], answered[i] = arrived, time.monotonic()
                tick[i], est_time[i] = time.perf_counter() - begin, e1 - e0
            i += 1
            try:
                reading, arrived = self._readings.get(timeout=self.s.watchdog_s)
                while not self._readings.empty():  # behind: act on the newest reading
                    reading, arrived = self._readings.get_nowait()
                    self.skipped += 1
            except queue.Empty:
                if self._ended.is_set():
                    reason = "the robot ended the run"
                elif self.stop.is_set():
                    reason = "stopped (signal)"
                else:
                    reason = f"no joint reading for {1e3 * self.s.watchdog_s:g} ms"
                break
            if self.stop.is_set():
                reason = "stopped (signal)"
                break
        self._status("stopped", 0 if "robot ended" in reason else 1, reason)
        return self._record(t, est, tau, tick, est_time, min(i, n), reason)

    def _take(self, answer) -> None:
        """A solution from the solver process becomes the acting policy."""
        if answer is None:
            raise SolverError("the solver process did not answer")
        t, u, K, nominal, iterations, seconds = answer
        self.active.u[:], self.active.K[:], self.active.nominal[:] = u, K, nominal
        self.start = round(t / self.dt)  # the step its plan starts from
        self.expected = seconds  # the next forecast's expectation
        self.solve_times.append(seconds)
        self.solve_iterations.append(int(iterations))

    def _record(self, t, est, tau, tick, est_time, n, reason) -> ServeRecord:
        return ServeRecord(t[:n], est[:n], tau[:n], tick[:n], est_time[:n], reason,
                           {k: g.counts() for k, g in self.gates.items()}, self.skipped,
                           np.array(self.solve_times), self.scheduling,
                           self.helpers.describe(), self._received[:n].copy(),
                           self._answered[:n].copy(),
                           None if self.solver is None else self.solver.threads,
                           self.took_over, np.array(self.solve_iterations, dtype=int))


def _joints_at(history: deque, stamp: float) -> np.ndarray:
    """The arm's joint reading at ``stamp``, interpolated between the two around it."""
    after = None
    for s, q in reversed(history):
        if s <= stamp:
            if after is None or after[0] == s:
                return q
            w = (stamp - s) / (after[0] - s)
            return q + w * (after[1] - q)
        after = (s, q)
    return history[0][1]
