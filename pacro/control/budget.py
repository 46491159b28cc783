"""Deadline-aware iteration budgets: how many BoxFDDP iterations fit in a control period."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._numbers import is_finite
from ..exceptions import ParameterError


@dataclass(frozen=True)
class SolveCost:
    """Worst-case wall time of a warm-started online solve, linear in nodes and iterations.

    ``time(H, n) = fixed + H * first_per_node + (n - 1) * (iteration + H * iteration_per_node)``.
    The defaults are upper envelopes (99th percentile per horizon and iteration count, pinned
    to an idle core) fitted by ``python benchmarks/solve_cost.py`` on the machine that ran the
    committed grids, at commit ``7e5f0ef`` (cold regularisation, at most 10 iterations per
    solve). With them neither experiment-1 grid has a solve slower than its control period.
    A refit now (``benchmarks/results/solve_cost.md``) also sees stalled 20-iteration solves
    and is more cautious (caps 4 / 10 / 20, 2 / 5 / 12, 1 / 3 / 6 at H 5 / 10 / 20 and
    f = 1 / 2 / 4, instead of 6 / 13 / 20, 3 / 6 / 13, 1 / 3 / 6).
    Refit them for another machine.
    Later iterations cost less than the first's references, warm start and rollout, but more
    where the line search fails (one rollout per step length tried).

    Attributes:
        fixed_s: Per solve, independent of the horizon [s].
        first_per_node_s: First iteration (references, derivatives, backward pass, line
            search), per node [s].
        iteration_s: Each further iteration, independent of the horizon [s].
        iteration_per_node_s: Each further iteration, per node [s].
    """

    fixed_s: float = 1.37e-4  # [s]
    first_per_node_s: float = 4.44e-5  # [s]
    iteration_s: float = 0.0  # [s]
    iteration_per_node_s: float = 4.27e-5  # [s]

    def __post_init__(self) -> None:
        for name in ("fixed_s", "first_per_node_s", "iteration_s", "iteration_per_node_s"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0 [s]")
        if self.iteration_s + self.iteration_per_node_s <= 0:
            raise ParameterError("iteration_s", self.iteration_s,
                                 "> 0 together with iteration_per_node_s")  # fmt: skip

    def _first(self, horizon: int) -> float:
        return self.fixed_s + horizon * self.first_per_node_s

    def _further(self, horizon: int) -> float:
        return self.iteration_s + horizon * self.iteration_per_node_s

    def time(self, horizon: int, iterations: int) -> float:
        """Predicted worst-case time of a solve of ``iterations`` on ``horizon`` nodes [s]."""
        return self._first(horizon) + (iterations - 1) * self._further(horizon)

    def budget(self, horizon: int, seconds: float, cap: int) -> int:
        """Iterations (1 to ``cap``) whose predicted time fits in ``seconds``.

        At least one: a solve that cannot fit one iteration still runs one (a late torque
        beats none).
        """
        first = self._first(horizon)
        more = math.floor((seconds - first) / self._further(horizon)) if seconds > first else 0
        return max(1, min(cap, 1 + more))
