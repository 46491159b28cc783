"""A host-speed probe recorded beside every sweep run, to tell a slow run from a slow machine."""

from __future__ import annotations

import time

import numpy as np

PROBE_SIZE = 100_000
"""Elements of the probe's array (``exp`` of 1e5 numbers takes ~0.15 ms on one core here)."""


def host_probe_ms(repeats: int = 30, size: int = PROBE_SIZE) -> float:
    """Median wall time of ``exp`` over a fixed array of ``size`` numbers on this core [ms].

    Solve times, and so deadline misses, depend on how fast the machine runs at that moment:
    on a shared virtual machine the same run's solves took up to 2x as long an hour later.
    The probe runs just before each sweep run, in its process and on its core, so a sweep can
    tell misses of a slow host from misses of a slow strategy (``pacro sweep compare``).
    A ufunc, not a matrix product: it is single-threaded whatever BLAS does (on a pinned
    core a threaded BLAS product fights itself and times the threads, not the host).

    Args:
        repeats: Evaluations timed; the median is robust to a preempted one.
        size: Numbers per evaluation.
    """
    a = np.random.default_rng(0).random(size)
    out = np.empty_like(a)
    times = np.empty(repeats)
    for i in range(repeats):
        start = time.perf_counter()
        np.exp(a, out=out)
        times[i] = time.perf_counter() - start
    return float(np.median(times) * 1e3)
