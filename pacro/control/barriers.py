"""Log-barrier activations (report VIII-D) for Crocoddyl, strict and relaxed.

For a residual r and bounds ``lower <= w * r <= upper`` (any side may be infinite) the barrier is

    phi(r) = -(1 / beta) * sum_i [ln(upper_i - w_i r_i) + ln(w_i r_i - lower_i)],

with the closed-form gradient ``(1/beta) * w / s`` per side (s = slack) and the diagonal Hessian
``(1/beta) * w^2 / s^2``. The one-sided form of the report is ``lower = -inf``.

The strict form raises :class:`~pacro.exceptions.BarrierDomainError` outside its domain. The
relaxed form replaces ``-ln(s)`` for ``s <= delta`` by the quadratic that matches its value, slope
and curvature at ``delta`` (Feller & Ebenbauer), so infeasible FDDP iterates get finite values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import crocoddyl
import numpy as np

from .._numbers import is_finite
from ..exceptions import BarrierDomainError, ParameterError


@dataclass(frozen=True)
class LogBarrier:
    """Parameters of a (two-sided) log barrier.

    Attributes:
        lower: Lower bounds on ``w * r`` (``-inf`` for none) [unit of the residual].
        upper: Upper bounds on ``w * r`` (``+inf`` for none) [unit of the residual].
        beta: Sharpness; the barrier is scaled by ``1 / beta`` [-].
        weights: Component weights ``w`` (0 switches a component off) [-].
        delta: Relaxation slack; ``None`` for the strict barrier [unit of the residual].
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    beta: float = 1.0
    weights: tuple[float, ...] | None = None
    delta: float | None = None

    def __post_init__(self) -> None:
        if len(self.lower) != len(self.upper):
            raise ParameterError("lower/upper", (self.lower, self.upper), "of equal length")
        if self.weights is not None and len(self.weights) != len(self.lower):
            raise ParameterError("weights", self.weights, f"{len(self.lower)} values")
        if not (is_finite(self.beta) and self.beta > 0):
            raise ParameterError("beta", self.beta, "a finite number > 0")
        if self.delta is not None and not (is_finite(self.delta) and self.delta > 0):
            raise ParameterError("delta", self.delta, "a finite number > 0, or None (strict)")
        for i, (lo, hi) in enumerate(zip(self.lower, self.upper, strict=True)):
            if math.isnan(lo) or math.isnan(hi) or not lo < hi:
                raise ParameterError(f"bounds[{i}]", (lo, hi), "lower < upper")

    @property
    def size(self) -> int:
        """Dimension of the residual."""
        return len(self.lower)


class _Evaluator:
    """Vectorised value, gradient and Hessian diagonal of a :class:`LogBarrier`.

    Both sides are stacked into one list of slacks ``s = c + g r_i`` over the finite bounds
    (``g = -w_i`` for an upper bound, ``+w_i`` for a lower one).
    """

    def __init__(self, barrier: LogBarrier) -> None:
        n = barrier.size
        w = np.ones(n) if barrier.weights is None else np.asarray(barrier.weights, float)
        lo, hi = np.asarray(barrier.lower, float), np.asarray(barrier.upper, float)
        active = w != 0.0
        hi_idx = np.nonzero(active & np.isfinite(hi))[0]
        lo_idx = np.nonzero(active & np.isfinite(lo))[0]
        self.n = n
        self.idx = np.concatenate([hi_idx, lo_idx])  # component of each slack
        self.bound = np.concatenate([hi[hi_idx], lo[lo_idx]])
        # s = hi - w r (ds/dr = -w) and s = w r - lo (ds/dr = +w)
        self.offset = np.concatenate([hi[hi_idx], -lo[lo_idx]])
        self.dsdr = np.concatenate([-w[hi_idx], w[lo_idx]])
        self.inv_beta = 1.0 / barrier.beta
        self.delta = barrier.delta
        self._log_delta = math.log(barrier.delta) if barrier.delta is not None else 0.0
        self.grad = np.zeros(n)
        self.hess = np.zeros(n)
        self._terms = list(
            zip(self.idx.tolist(), self.offset.tolist(), self.dsdr.tolist(), strict=True)
        )

    def evaluate(self, r: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """Value, gradient and Hessian diagonal at ``r`` (the arrays are reused buffers).

        A scalar loop: with a handful of bounded components it is several times faster than
        numpy's per-call overhead, and it runs on Crocoddyl's hot path.
        """
        rl = r.tolist()
        d, log_delta = self.delta, self._log_delta
        grad, hess = [0.0] * self.n, [0.0] * self.n
        value = 0.0
        for i, c, g in self._terms:
            s = c + g * rl[i]
            if s > (d or 0.0):
                value -= math.log(s)
                inv = 1.0 / s
                grad[i] -= g * inv
                hess[i] += g * g * inv * inv
            elif d is None:
                raise BarrierDomainError(i, rl[i], c if g < 0 else -c)
            else:  # quadratic extension matching value, slope and curvature at s = delta
                quad = (s - 2.0 * d) / d
                value += 0.5 * (quad * quad - 1.0) - log_delta
                grad[i] += g * quad / d
                hess[i] += g * g / (d * d)
        b = self.inv_beta
        self.grad[:] = grad
        self.hess[:] = hess
        self.grad *= b
        self.hess *= b
        return value * b, self.grad, self.hess


def barrier_value(barrier: LogBarrier, r: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Value, gradient and Hessian diagonal of ``barrier`` at ``r`` (for tests and plots)."""
    value, grad, hess = _Evaluator(barrier).evaluate(np.asarray(r, dtype=float))
    return value, grad.copy(), hess.copy()


class ActivationModelLogBarrier(crocoddyl.ActivationModelAbstract):
    """Crocoddyl activation of a :class:`LogBarrier` (a Python-derived model)."""

    def __init__(self, barrier: LogBarrier) -> None:
        crocoddyl.ActivationModelAbstract.__init__(self, barrier.size)
        self.barrier = barrier
        self._eval = _Evaluator(barrier)

    def calc(self, data, r) -> None:  # noqa: D102
        data.a_value = self._eval.evaluate(r)[0]

    def calcDiff(self, data, r) -> None:  # noqa: D102, N802
        _, grad, hess = self._eval.evaluate(r)
        data.Ar[:] = grad
        data.Arr = np.diag(hess)  # exposed by copy: must be assigned, not written in place
