"""A periodic schedule on the wall clock: ticks at absolute times, misses counted, never caught up.

:class:`Ticker` waits for each tick ``start + k period`` (sleeping, then spinning the last
``spin_s`` because a sleep on Linux wakes 50-100 us late). A tick that could only begin more
than one period late is missed: :meth:`Ticker.wait` returns how many periods passed, so a
plant steps its physics through them (time does not wait) while the loop runs once.
"""

from __future__ import annotations

import gc
import os
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager

from .._numbers import is_finite
from ..exceptions import ParameterError


class Ticker:
    """Ticks every ``period`` seconds from :meth:`start` on (``time.monotonic``).

    Args:
        period: Tick period [s].
        spin_s: Busy-wait this long before each tick instead of sleeping [s].
    """

    def __init__(self, period: float, spin_s: float = 2e-4) -> None:
        if not (is_finite(period) and period > 0):
            raise ParameterError("period", period, "a positive number of seconds")
        if not (is_finite(spin_s) and 0 <= spin_s < period):
            raise ParameterError("spin_s", spin_s, f"in [0, {period})")
        self.period, self.spin_s = float(period), float(spin_s)
        self.t0 = time.monotonic()
        self.k = 0
        self.missed = 0

    def start(self) -> None:
        """Tick 0 is now."""
        self.t0, self.k, self.missed = time.monotonic(), 0, 0

    def now(self) -> float:
        """Seconds since :meth:`start`."""
        return time.monotonic() - self.t0

    def wait(self) -> int:
        """Wait for the next tick due; the periods since the last (more than 1: missed ticks).

        :attr:`k` is then the index of the tick that began.
        """
        self.k += 1
        due = self.t0 + self.k * self.period
        late = time.monotonic() - due
        skip = int(late // self.period) if late > self.period else 0
        if skip:  # behind: those ticks are gone
            self.missed += skip
            self.k += skip
            due += skip * self.period
        rest = due - time.monotonic() - self.spin_s
        if rest > 0:
            time.sleep(rest)
        while time.monotonic() < due:
            pass
        return 1 + skip


class RunClock:
    """Seconds since it was made (``time.monotonic``): a process's run clock for stamps."""

    def __init__(self) -> None:
        self.t0 = time.monotonic()

    def __call__(self) -> float:
        """Seconds since creation."""
        return time.monotonic() - self.t0


def check_seconds(settings: object, *names: str) -> None:
    """Each field ``names`` of ``settings`` is a positive, finite number of seconds.

    Raises:
        ParameterError: The first that is not.
    """
    for name in names:
        value = getattr(settings, name)
        if not (is_finite(value) and value > 0):
            raise ParameterError(name, value, "a positive number of seconds")


def realtime_priority(priority: int | None) -> str:
    """Run the calling thread under ``SCHED_FIFO`` at ``priority`` where the OS allows.

    The calling thread only (the middleware's threads: :class:`HelperThreads`). Returns what
    the thread runs under, for the record.
    """
    if priority is None:
        return "normal (not asked)"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (AttributeError, OSError) as e:  # no permission, or not Linux
        return f"normal (SCHED_FIFO refused: {e})"
    return f"SCHED_FIFO {priority}"


@contextmanager
def loop_thread(priority: int | None, helpers: HelperThreads | None = None) -> Iterator[str]:
    """The calling thread as a wall-clock loop's, for the ``with`` block; yields its scheduling.

    ``SCHED_FIFO`` at ``priority`` where the OS allows it (:func:`realtime_priority`), and
    Python's garbage collector off (a full collection can stall the loop for milliseconds;
    the loops allocate little). Both are put back afterwards, and so are the ``helpers``
    (:class:`HelperThreads`) the block raised.
    """
    previous = (os.sched_getscheduler(0), os.sched_getparam(0)) \
        if hasattr(os, "sched_getscheduler") else None  # fmt: skip
    scheduling = realtime_priority(priority)
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield scheduling
    finally:
        if helpers is not None:
            helpers.restore()
        gc.enable()
        gc.unfreeze()
        if previous is not None and scheduling.startswith("SCHED_FIFO"):
            os.sched_setscheduler(0, *previous)


class HelperThreads:
    """Other threads of this process that a loop depends on, raised to ``SCHED_FIFO`` (restore).

    The middleware's receive and transmit threads: at the normal scheduler, any busy process
    on the core takes their turn and the loop hears nothing for tens of milliseconds. They run
    one level below the loop (they wait on sockets and do little), so they preempt everything
    but the loop and never interrupt a tick.

    Args:
        priority: The loop's ``SCHED_FIFO`` priority (``None``: leave every thread alone).
        find: The threads to raise, thread id to name, as they exist when :meth:`take` is
            called (e.g. :func:`pacro.wire.middleware_threads`).
    """

    def __init__(self, priority: int | None, find: Callable[[], Mapping[int, str]]) -> None:
        self.priority = None if priority is None else max(1, priority - 1)
        self.find = find
        self._previous: dict[int, tuple[int, os.sched_param]] = {}
        self.names: list[str] = []
        self.refused = ""

    def take(self) -> str:
        """Raise the threads that exist now (again after a reconnect); what they run under."""
        if self.priority is None:
            return self.describe()
        for tid, name in self.find().items():
            if tid in self._previous:
                continue
            try:
                previous = os.sched_getscheduler(tid), os.sched_getparam(tid)
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(self.priority))
            except ProcessLookupError:  # it ended meanwhile
                continue
            except (AttributeError, OSError) as e:
                self.refused = f"middleware threads normal (SCHED_FIFO refused: {e})"
                return self.refused
            self._previous[tid] = previous
            self.names.append(name)
        return self.describe()

    def describe(self) -> str:
        """What the raised threads run under, for the record."""
        if self.priority is None:
            return "middleware threads normal (not asked)"
        if self.refused:
            return self.refused
        return f"middleware threads ({', '.join(sorted(self.names)) or 'none'}) " \
            f"SCHED_FIFO {self.priority}"  # fmt: skip

    def restore(self) -> None:
        """Put every raised thread's scheduler back (the ones still alive)."""
        for tid, previous in self._previous.items():
            try:
                os.sched_setscheduler(tid, *previous)
            except OSError:
                pass
        self._previous.clear()
        self.names.clear()
