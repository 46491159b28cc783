"""Computation delay: how long a solve takes before its torques act, fixed, measured or drawn.

Three modes (``--compute-delay``):

- ``STEPS``: every solve's torques act that many 2 ms steps after the state it started from;
- ``measured``: after the solve's own wall time, rounded up to steps (as on a robot; not
  deterministic: the host's speed decides);
- ``drawn``: after a time drawn for each solve from a committed distribution of measured solve
  times (:data:`SOLVE_TIMES_FILE`, by controller and task kind, from
  ``python benchmarks/solve_times.py``), seeded: the measured delay, replayable. The rig's
  default.

Meanwhile the previous solution's torques and gains act (:mod:`pacro.control.mpc`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError

MEASURED, DRAWN = "measured", "drawn"
DELAY_SOURCES: tuple[str, ...] = ("wall", DRAWN)
"""Where a measured delay comes from: the solve's own wall time, or a draw."""
SOLVE_TIMES_FILE = "solve_times.json"
_STREAM = 0x44454C59  # the draws' own random stream ("DELY")


@dataclass(frozen=True)
class DelayChoice:
    """A ``--compute-delay`` value as the receding-horizon settings hold it.

    Attributes:
        steps: Fixed delay, or the first solve's expectation [steps].
        measured: The delay is each solve's time (its own or drawn).
        source: ``wall`` or ``drawn`` (:data:`DELAY_SOURCES`).
    """

    steps: int = 0
    measured: bool = False
    source: str = "wall"


def parse_compute_delay(value: int | str) -> DelayChoice:
    """``STEPS``, ``measured`` or ``drawn`` as settings fields.

    Raises:
        ParameterError: Anything else.
    """
    if value == MEASURED:
        return DelayChoice(0, True, "wall")
    if value == DRAWN:
        return DelayChoice(0, True, DRAWN)
    try:
        steps = int(value)
    except (TypeError, ValueError):
        steps = -1
    if isinstance(value, bool) or steps < 0 or str(steps) != str(value).strip():
        raise ParameterError("compute_delay", value,
                             f"steps >= 0, '{MEASURED}' or '{DRAWN}'")  # fmt: skip
    return DelayChoice(steps, False, "wall")


def delay_fields(value: int | str) -> dict[str, object]:
    """``--compute-delay``'s value as :class:`~pacro.control.MpcSettings` fields."""
    c = parse_compute_delay(value)
    return {"compute_delay": c.steps, "measured_delay": c.measured, "delay_source": c.source}


def delay_text(steps: int, measured: bool, source: str) -> str:
    """The delay as ``--compute-delay`` names it."""
    if not measured:
        return str(steps)
    return DRAWN if source == DRAWN else MEASURED


def preset_delay(overrides) -> int | str | None:
    """The ``--compute-delay`` value a rig preset's ``mpc`` overrides amount to, or ``None``."""
    mpc = {field: value for group, field, value in overrides if group == "mpc"}
    if not mpc:
        return None
    steps, measured = int(mpc.get("compute_delay", 0)), bool(mpc.get("measured_delay", False))
    return delay_text(steps, measured, str(mpc.get("delay_source", "wall"))) if measured \
        else steps  # fmt: skip


@cache
def _distributions() -> dict:
    path = resources.files(__package__).joinpath(SOLVE_TIMES_FILE)
    return json.loads(path.read_text())


def distribution_names() -> tuple[str, ...]:
    """The committed distributions, ``controller/task kind``."""
    return tuple(_distributions()["quantiles_s"])


def distribution_key(controller: str, task_kind: str) -> str:
    """The distribution a run draws from: its controller's on its task kind.

    A task kind not measured uses the path one; a controller not measured (no solves), ``""``.
    """
    names = distribution_names()
    kind = "setpoint" if task_kind == "setpoint" else "path"
    key = f"{controller}/{kind}"
    return key if key in names else ""


class DelayDraws:
    """Solve times drawn from a committed distribution, seeded (built once; :meth:`reset`).

    Inverse-CDF sampling of the distribution's quantiles, linear between them.
    """

    def __init__(self, key: str, seed: int) -> None:
        table = _distributions()["quantiles_s"]
        if key not in table:
            raise ParameterError("delay_distribution", key,
                                 f"one of {', '.join(table)}")  # fmt: skip
        if not (isinstance(seed, int) and seed >= 0):
            raise ParameterError("delay_seed", seed, "an integer >= 0")
        self.quantiles = np.asarray(table[key], dtype=float)
        if not (np.all(np.isfinite(self.quantiles)) and np.all(np.diff(self.quantiles) >= 0)):
            raise ParameterError("delay_distribution", key, "non-decreasing finite quantiles")
        self._levels = np.linspace(0.0, 1.0, self.quantiles.size)
        self.key, self.seed = key, seed
        self.reset()

    def reset(self) -> None:
        """Start the draws again (the same sequence)."""
        self._rng = np.random.default_rng([_STREAM, self.seed])

    def draw(self) -> float:
        """The next solve's time [s]."""
        return float(np.interp(self._rng.uniform(), self._levels, self.quantiles))


def steps_of(seconds: float, dt: float, low: int, high: int) -> int:
    """A solve time as whole steps, in ``[low, high]``."""
    if not is_finite(seconds):
        return high
    return min(high, max(low, math.ceil(seconds / dt)))
