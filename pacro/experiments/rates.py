"""Outcome probabilities of a cell with their 95 % intervals (Wilson score).

A replicated grid (``--replicas K``) runs each point K times with seeded joint-reading noise;
a cell's fall probability is then its falls over its runs, and the interval says how far one
draw of the grid may be from another. Wilson's interval stays inside [0, 1] and is not empty
at 0 or K of K, where the normal approximation fails.
"""

from __future__ import annotations

import math

Z95 = 1.959963984540054
"""Two-sided 95 % quantile of the standard normal."""


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a proportion ``k / n`` (NaN, NaN for ``n = 0``)."""
    if n <= 0:
        return math.nan, math.nan
    if not 0 <= k <= n:
        raise ValueError(f"k = {k} outside [0, n = {n}]")
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def rate_text(k: int, n: int) -> str:
    """``k / n`` as ``"0.04 [0.01, 0.13]"`` (probability and its 95 % interval)."""
    if n <= 0:
        return "-"
    lo, hi = wilson(int(k), int(n))
    return f"{k / n:.2f} [{lo:.2f}, {hi:.2f}]"


def per_10k(misses: float, solves: float) -> float:
    """Deadline misses per 10^4 solves (NaN without solves)."""
    return 1e4 * float(misses) / float(solves) if solves else math.nan
