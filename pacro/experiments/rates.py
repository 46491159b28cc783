"""Rates, differences and ratios of sweep outcomes, each with its 95 % interval.

A cell's fall probability is its falls over its runs (over every replica of a ``--replicas``
grid); the interval says how far another draw of the runs may be. Wilson's interval stays
inside [0, 1] and is not empty at 0 or n of n, where the normal approximation fails; the
difference of two rates uses Newcombe's hybrid score interval built from the two Wilson
intervals (his method 10, with the correlation of paired runs), which keeps those properties.
Error ratios use a seeded percentile bootstrap of medians: the same data and seed give the
same interval.
"""

from __future__ import annotations

import math

import numpy as np

Z95 = 1.959963984540054
"""Two-sided 95 % quantile of the standard normal."""
RESAMPLES = 2000
"""Bootstrap resamples of a median ratio (the interval's ends move by < 1 % between seeds)."""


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


def difference(k1: int, n1: int, k2: int, n2: int) -> tuple[float, float, float]:
    """``k1/n1 - k2/n2`` of two independent samples, with Newcombe's 95 % interval."""
    return _newcombe(k1, n1, k2, n2, 0.0)


def paired_difference(both: int, only_1: int, only_2: int, n: int
                      ) -> tuple[float, float, float]:  # fmt: skip
    """Difference of two rates over the same ``n`` pairs, with Newcombe's paired interval.

    Args:
        both: Pairs where both have the event.
        only_1: Pairs where only the first has it.
        only_2: Pairs where only the second has it.
        n: All pairs.
    """
    a, b, c = int(both), int(only_1), int(only_2)
    d = n - a - b - c
    if min(a, b, c, d) < 0:
        raise ValueError(f"counts {a}, {b}, {c} exceed the {n} pairs")
    denominator = (a + b) * (c + d) * (a + c) * (b + d)
    cross = a * d - b * c
    # Newcombe's correction: a positive correlation counts only beyond n / 2.
    cross = cross - n / 2 if cross > n / 2 else min(cross, 0)
    phi = 0.0 if denominator == 0 else cross / math.sqrt(denominator)
    return _newcombe(a + b, n, a + c, n, phi)


def _newcombe(k1: int, n1: int, k2: int, n2: int, phi: float) -> tuple[float, float, float]:
    if n1 <= 0 or n2 <= 0:
        return math.nan, math.nan, math.nan
    p1, p2 = k1 / n1, k2 / n2
    (l1, u1), (l2, u2) = wilson(k1, n1), wilson(k2, n2)
    delta = p1 - p2
    lo = delta - math.sqrt(max(0.0, (p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2)
                               + (u2 - p2) ** 2))  # fmt: skip
    hi = delta + math.sqrt(max(0.0, (u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2)
                               + (p2 - l2) ** 2))  # fmt: skip
    return delta, max(-1.0, lo), min(1.0, hi)


def mcnemar_p(worse: int, better: int) -> float:
    """One-sided exact McNemar p: the chance of ``worse`` or more of the discordant pairs."""
    from scipy.stats import binomtest

    n = worse + better
    return 1.0 if n == 0 else float(binomtest(worse, n, 0.5, alternative="greater").pvalue)


def median_ratio(a: np.ndarray, b: np.ndarray, resamples: int = RESAMPLES, seed: int = 0
                 ) -> tuple[float, float, float]:  # fmt: skip
    """Median of ``a / b`` over pairs, with a bootstrap 95 % interval (NaN without pairs)."""
    ratio = np.asarray(a, dtype=float) / np.asarray(b, dtype=float)
    ratio = ratio[np.isfinite(ratio)]
    if ratio.size == 0:
        return math.nan, math.nan, math.nan
    rng = np.random.default_rng(seed)
    boot = np.median(ratio[rng.integers(0, ratio.size, (resamples, ratio.size))], axis=1)
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return float(np.median(ratio)), float(lo), float(hi)


def ratio_of_medians(a: np.ndarray, b: np.ndarray, resamples: int = RESAMPLES, seed: int = 0
                     ) -> tuple[float, float, float]:  # fmt: skip
    """``median(a) / median(b)`` of two independent samples, with a bootstrap 95 % interval.

    Each sample is resampled on its own (NaN when either is empty).
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if a.size == 0 or b.size == 0:
        return math.nan, math.nan, math.nan
    rng = np.random.default_rng(seed)
    ma = np.median(a[rng.integers(0, a.size, (resamples, a.size))], axis=1)
    mb = np.median(b[rng.integers(0, b.size, (resamples, b.size))], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        lo, hi = np.percentile(ma / mb, [2.5, 97.5])
    return float(np.median(a) / np.median(b)), float(lo), float(hi)


def interval_text(value: tuple[float, float, float], fmt: str = ".2f") -> str:
    """``(estimate, low, high)`` as ``"0.52 [0.31, 0.80]"`` (``-`` when not estimable)."""
    x, lo, hi = value
    if math.isnan(x):
        return "-"
    return f"{x:{fmt}} [{lo:{fmt}}, {hi:{fmt}}]"


def per_10k(misses: float, solves: float) -> float:
    """Deadline misses per 10^4 solves (NaN without solves)."""
    return 1e4 * float(misses) / float(solves) if solves else math.nan
