"""What a controller is to the closed loop: the :class:`Controller` protocol and its statistics."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


@dataclass
class SolveStats:
    """Per-solve statistics, filled in by the controller.

    Attributes:
        times: Wall time of each online solve [s] (reference update + solve).
        iterations: Solver iterations of each solve.
        costs: Cost after each solve.
        barrier_active: PMPC: running nodes whose clipped angle barrier is active (the tilt
            beyond its bound) in each solve's solution; empty for plain MPC.
    """

    times: list[float] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    costs: list[float] = field(default_factory=list)
    barrier_active: list[int] = field(default_factory=list)


class Controller(Protocol):
    """What the closed loop needs of a controller (built once, no allocation in the loop).

    One that solves online may also take an estimator's learned rotor inertia into its own
    model: ``adapt_inertia(extra)`` (:meth:`~pacro.control.mpc.MpcController.adapt_inertia`),
    which the loop calls before each step when the estimator learns one.

    Attributes:
        stats: What its online solves did since the last reset (empty without any).
    """

    stats: SolveStats

    def reset(self, x0: np.ndarray) -> None:
        """Warm up at the initial state ``x0 = (q, v)`` (clears :attr:`stats`)."""
        ...

    def step(self, x: np.ndarray, t: float) -> np.ndarray:
        """Arm torques [N m] for the state the sensing reads, ``x``, at time ``t`` [s]."""
        ...
