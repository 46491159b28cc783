"""``pacro robot``: a stand-in for the robot's driver, MuJoCo stepping on the wall clock.

At every 2 ms tick it applies the latest torques the controller sent (held until the next),
steps the plant, and sends the arm's encoder reading; motion-capture frames of the pole's
markers go out when the capture system delivers them (taken at 120 Hz, late by the rig's
latency, noisy). Nothing waits for the controller: when no command has come for
``watchdog_s`` the robot switches to a safe hold (gravity compensation plus joint damping)
and records why; a command that comes again takes over (``resume``) or the run ends.

The plant, its sensors and actuators are the run's (:func:`pacro.control.prepare`): the same
models, task and rig options as ``pacro run-*``. A real robot's driver replaces this module by
speaking the same messages (:mod:`pacro.wire`).
"""

from __future__ import annotations

import threading
import time
from collections import deque
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError
from ..models import N_ARM
from ..rig import Actuator, MotionCapture, Sensor
from ..runs.record import pendulum_angle_deg
from ..wire import (
    Bounds,
    Gate,
    JointReading,
    Link,
    MarkerFrame,
    Status,
    encode,
    middleware_threads,
    warm_up,
)
from .clock import HelperThreads, Ticker, check_seconds, loop_thread

if TYPE_CHECKING:
    from ..control.run import PreparedRun

MODES: tuple[str, ...] = ("running", "safe-hold")
"""What the robot does at a tick (the record's ``mode`` column is the index)."""


@dataclass(frozen=True)
class RobotSettings:
    """The robot side's behaviour on the wall clock.

    Attributes:
        watchdog_s: No command for this long switches to the safe hold [s].
        hold_damping: Joint damping of the safe hold [N m s / rad].
        start_timeout_s: Wait this long for a controller to say it is ready [s].
        resume: A command after a safe hold takes over again (else the run ends).
        max_age_s: A command later than this beyond the fastest is stale [s].
        priority: ``SCHED_FIFO`` priority of the loop's thread where the OS allows it
            (``None``: the normal scheduler).
    """

    watchdog_s: float = 0.010  # [s]
    hold_damping: float = 5.0  # [N m s / rad]
    start_timeout_s: float = 60.0  # [s]
    resume: bool = True
    max_age_s: float = 0.05  # [s]
    priority: int | None = 10

    def __post_init__(self) -> None:
        check_seconds(self, "watchdog_s", "start_timeout_s", "max_age_s")
        if self.priority is not None and not (isinstance(self.priority, int)
                                              and 1 <= self.priority <= 99):  # fmt: skip
            raise ParameterError("priority", self.priority, "None or an integer in [1, 99]")
        if not (is_finite(self.hold_damping) and self.hold_damping >= 0):
            raise ParameterError("hold_damping", self.hold_damping, ">= 0 N m s / rad")


@dataclass
class RobotRecord:
    """What the robot side saw, per tick, and how the run ended.

    Attributes:
        t: Tick times on the run clock [s].
        q, v: The plant's true state [rad, rad/s].
        tau: Torques applied [N m].
        tip, pivot: The pendulum's sites [m].
        mode: Index into :data:`MODES` per tick.
        latency: Per command received, reading sent -> command received [s].
        work: Per tick, the robot's own work (step, sensors, send) [s].
        missed: Ticks that began more than a period late.
        events: ``(t, what)`` of every mode change.
        fell: The pendulum fell (or the plant went unstable).
        reason: Why the run ended.
        dropped: The command gate's counts.
        scheduling: What the loop's thread ran under.
        middleware: What the middleware's threads ran under
            (:class:`~pacro.realtime.clock.HelperThreads`).
        sent: Per tick, when its reading went out (``time.monotonic``, shared by the
            processes of a machine; NaN where none did) [s].
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    tip: np.ndarray
    pivot: np.ndarray
    mode: np.ndarray
    latency: np.ndarray
    work: np.ndarray
    missed: int
    events: list[tuple[float, str]]
    fell: bool
    reason: str
    dropped: dict[str, int]
    scheduling: str = ""
    middleware: str = ""
    sent: np.ndarray = field(default_factory=lambda: np.zeros(0))


def bounds_of(mj_model: mujoco.MjModel, torque_limits) -> Bounds:
    """The arm's joint ranges and torque limits, as the gates check them."""
    lo, hi = mj_model.jnt_range[:N_ARM, 0], mj_model.jnt_range[:N_ARM, 1]
    return Bounds(tuple(map(float, lo)), tuple(map(float, hi)),
                  tuple(float(t) for t in torque_limits))  # fmt: skip


class RobotStandIn:
    """The plant on the wall clock behind a link (built once; :meth:`run`).

    Args:
        prepared: The run (:class:`~pacro.control.run.PreparedRun`): plant, sensors, task.
        link: This side's link (listening).
        settings: Watchdog and safe hold.
        stop: Set it to end the run early (SIGINT, SIGTERM).
    """

    def __init__(self, prepared: PreparedRun, link: Link, settings: RobotSettings | None = None,
                 stop: threading.Event | None = None) -> None:  # fmt: skip
        self.p, self.link = prepared, link
        warm_up()  # the codecs are built now, not on the loop's first messages
        self.s = settings or RobotSettings()
        self.scheduling = ""  # what the loop's thread ran under (set by run)
        self.helpers = HelperThreads(self.s.priority, middleware_threads)
        self.stop = stop or threading.Event()
        cfg = prepared.config
        self.model = prepared.mj_model
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self.steps = prepared.target.t.size - 1
        sensing = cfg.sensing
        joints_only = replace(sensing, pendulum_rate_hz=None, pendulum_latency_s=0.0,
                              velocity_filter_hz=None, markers=None)  # fmt: skip
        self.encoders = Sensor(joints_only, self.model.nq, self.dt)
        self.markers = sensing.mocap().markers if sensing.resolved_estimator != "none" else 0
        self.mocap = MotionCapture(sensing.mocap(), prepared.pin_model, self.dt) \
            if self.markers else None  # fmt: skip
        self._sites = [self.model.site(f"marker_{i}").id for i in range(self.markers)]
        self.actuator = Actuator(cfg.plant, cfg.disturbances.delay_steps, self.model.nu)
        self.limits = np.asarray(prepared.params.torque_limits, dtype=float)
        self.gate = Gate("joint_commands", bounds_of(self.model, self.limits), self.s.max_age_s)
        self._tip = self.model.site("pendulum_tip").id
        self._pivot = self.model.site("pendulum_base").id
        self.fall_angle = float(cfg.fall_angle_deg)
        self.clock = Ticker(self.dt)
        self._command: tuple[np.ndarray, float, float] | None = None  # tau, stamp, arrival
        self._ready = threading.Event()
        self._ended_by_peer = ""
        self._latency: deque = deque()
        self._sent_at = np.zeros(0)  # per step, when its reading went out (time.monotonic)
        link.subscribe("joint_commands", self._on_command)
        link.on_status(self._on_status)

    def _on_command(self, data: bytes, arrival: float) -> None:
        msg = self.gate.admit(data, arrival)
        if msg is None:
            return
        now = time.monotonic()
        self._command = (np.clip(msg.tau, -self.limits, self.limits), msg.stamp, now)
        k, sent_at = round(msg.stamp / self.dt), self._sent_at
        if 0 <= k < sent_at.size and sent_at[k] == sent_at[k]:  # its reading went out then
            self._latency.append(now - sent_at[k])

    def _on_status(self, msg: Status) -> None:
        if msg.side == "controller" and msg.state == "ready":
            self._ready.set()
        elif msg.side == "controller" and msg.state == "stopped":
            self._ended_by_peer = msg.reason or "the controller stopped"

    def _status(self, state: str, level: int = 0, reason: str = "") -> None:
        self.link.send_status(Status(self.clock.now(), "robot", state, level, reason))

    def _safe_hold(self) -> np.ndarray:
        """Gravity compensation (MuJoCo's bias forces) plus joint damping, on the arm."""
        d = self.data
        return d.qfrc_bias[:N_ARM] - self.s.hold_damping * d.qvel[:N_ARM]

    def run(self) -> RobotRecord:
        """Wait for the controller, then run the task's duration on the wall clock.

        The loop's thread runs as :func:`~pacro.realtime.clock.loop_thread` sets it up.
        """
        with loop_thread(self.s.priority, self.helpers) as self.scheduling:
            return self._run()

    def _run(self) -> RobotRecord:
        m, d = self.model, self.data
        n = self.steps
        t = np.zeros(n)
        q, v = np.zeros((n, m.nq)), np.zeros((n, m.nv))
        tau, tip, pivot = np.zeros((n, m.nu)), np.zeros((n, 3)), np.zeros((n, 3))
        mode, work = np.zeros(n, dtype=np.int8), np.zeros(n)
        self._sent_at = np.full(max(n, 1), np.nan)
        events: list[tuple[float, str]] = []
        mujoco.mj_resetData(m, d)
        d.qpos[:] = self.p.q0
        mujoco.mj_forward(m, d)
        x = np.concatenate([d.qpos, d.qvel])
        self.encoders.reset(x)
        self.actuator.reset()
        if self.mocap is not None:
            self.mocap.reset()
        self.clock.start()
        waited = time.monotonic()
        while not self._ready.is_set():  # the plant waits at rest, as the real rig by hand
            self._status("waiting")
            if self.stop.wait(0.05) or time.monotonic() - waited > self.s.start_timeout_s:
                return self._record(t[:0], q[:0], v[:0], tau[:0], tip[:0], pivot[:0], mode[:0],
                                    work[:0], events, False,
                                    "stopped before a controller was ready"
                                    if self.stop.is_set() else "no controller came")
        self.helpers.take()  # the link is up: its threads exist now
        self._send(0, x)
        first = self._sent_at[0]
        while self._command is None:  # the pendulum is let go once the controller answers
            if self.stop.wait(0.002) or time.monotonic() - waited > self.s.start_timeout_s:
                return self._record(t[:0], q[:0], v[:0], tau[:0], tip[:0], pivot[:0], mode[:0],
                                    work[:0], events, False, "stopped before the first command"
                                    if self.stop.is_set() else "no command came")
            if time.monotonic() - first > 0.02:  # in case the first went before a subscriber
                self._publish_reading(0, self.encoders.measure(x, 0)[:N_ARM])
                first = time.monotonic()
        self.clock.start()
        started = time.monotonic()
        held = "running"
        fell, reason, k = False, "", 0
        mocap_k = 0
        while k < n:
            elapsed = self.clock.wait()  # step k begins one tick after its reading went out
            begin = time.perf_counter()
            command = self._command
            heard = started if command is None else command[2]
            stale = time.monotonic() - heard > self.s.watchdog_s
            want = "safe-hold" if stale else "running"
            if want != held:
                if want == "running" and not self.s.resume:
                    reason = "a command came after the safe hold (resume is off)"
                    break
                why = f"no command for {1e3 * self.s.watchdog_s:g} ms" if stale else \
                    "commands again"  # fmt: skip
                events.append((k * self.dt, f"{want}: {why}"))
                self._status(want, 1 if stale else 0, why)
                held = want
            for _ in range(elapsed):  # the physics does not wait for a late tick
                if k >= n:
                    break
                # before the first command, as in a safe hold: gravity compensated, damped
                u = self._safe_hold() if held == "safe-hold" or command is None else command[0]
                applied = self.actuator.apply(u)
                d.ctrl[:] = applied
                t[k], q[k], v[k], tau[k], mode[k] = k * self.dt, d.qpos, d.qvel, applied, \
                    MODES.index(held)  # fmt: skip
                tip[k], pivot[k] = d.site_xpos[self._tip], d.site_xpos[self._pivot]
                mujoco.mj_step(m, d)
                k += 1
                if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0 or not np.all(
                        np.isfinite(d.qpos)):  # fmt: skip
                    fell, reason = True, f"simulation unstable at t = {k * self.dt:.3f} s"
                    break
            if fell:
                break
            x[: m.nq], x[m.nq :] = d.qpos, d.qvel
            mujoco.mj_kinematics(m, d)
            angle = float(pendulum_angle_deg(d.site_xpos[self._pivot], d.site_xpos[self._tip])[0])
            if angle > self.fall_angle:
                fell, reason = True, f"pendulum fell ({angle:.1f} deg) at t = {k * self.dt:.3f} s"
                break
            if self._ended_by_peer and held == "safe-hold" and not self.s.resume:
                reason = self._ended_by_peer
                break
            if self.stop.is_set():
                reason = "stopped (signal)"
                break
            if k < n:
                mocap_k = self._send(k, x, mocap_k)
            work[k - 1] = time.perf_counter() - begin
        self._status("ended", 2 if fell else 0, reason or "the run's duration")
        k = min(k, n)
        return self._record(t[:k], q[:k], v[:k], tau[:k], tip[:k], pivot[:k], mode[:k], work[:k],
                            events, fell, reason)  # fmt: skip

    def _send(self, k: int, x: np.ndarray, mocap_k: int = 0) -> int:
        """The encoders' reading of step ``k`` and the frames delivered by then."""
        stamp = k * self.dt
        self._publish_reading(k, self.encoders.measure(x, k)[:N_ARM])
        if self.mocap is None:
            return mocap_k
        self.mocap.observe(stamp, self.data.site_xpos[self._sites], x[:N_ARM])
        log = self.mocap.log
        frames = self.mocap.deliver(stamp)
        taken = {round(tk, 9): pts for tk, pts in log[mocap_k:]} if frames else {}
        for frame in frames:
            points = taken.get(round(frame.taken, 9))
            if points is None or len(points) != self.markers:  # a frame with markers lost
                continue
            self.link.publish("markers", encode("markers", MarkerFrame(
                frame.taken, points, tuple(range(self.markers)))))  # fmt: skip
        # frames still in flight were logged after those delivered: keep their entries
        while mocap_k < len(log) and log[mocap_k][0] < stamp - 0.1:
            mocap_k += 1
        return mocap_k

    def _publish_reading(self, k: int, reading: np.ndarray) -> None:
        stamp = k * self.dt
        if k < self._sent_at.size:
            self._sent_at[k] = time.monotonic()
        self.link.publish("joint_states", encode("joint_states", JointReading(
            stamp, np.array(reading), np.array(self.actuator.commanded))))  # fmt: skip

    def _record(self, t, q, v, tau, tip, pivot, mode, work, events, fell, reason) -> RobotRecord:
        return RobotRecord(t, q, v, tau, tip, pivot, mode, np.array(self._latency), work,
                           self.clock.missed, events, fell, reason, self.gate.counts(),
                           self.scheduling, self.helpers.describe(),
                           self._sent_at[: t.size].copy())
