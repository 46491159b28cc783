"""Robustness: one factor at a time around the headline tasks, and the largest push recovered.

The plant is perturbed, the planner is not (mass and length of the pendulum, joint friction),
or the controller reads sensors instead of the exact state, or its torques arrive late. Pushes
on the tip are searched by bisection: per task and direction, the largest impulse after which
the pendulum still balances.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, fields, replace

import pandas as pd

from .executors import Executor, RunFn
from .grid import RunSpec
from .record import execute
from .store import ResultStore

BASE_TASKS: tuple[RunSpec, ...] = (
    RunSpec(controller="pmpc", direction="x", distance=0.1, orientation=-1),
    RunSpec(controller="mpc", direction="x", distance=0.1, orientation=-1),
    RunSpec(controller="pmpc", task="circle", plane="xz", radius=0.1, revolutions=4),
    RunSpec(controller="pmpc", task="spiral", plane="xy", radius=0.1, revolutions=2,
            height=0.12),
)  # fmt: skip
"""The headline PMPC setpoint, the MPC setpoint, the circle and the spiral (H = 20, f = 4)."""

STEPS = (-0.2, -0.15, -0.1, -0.05, 0.05, 0.1, 0.15, 0.2)
"""Relative pendulum mass and length errors of the plant."""
FACTORS = {
    "joint_noise": (1e-4, 3e-4, 1e-3, 3e-3),  # [rad]
    "delay_steps": (1, 2, 3, 4),  # [2 ms steps]
    "pendulum_rate_hz": (250.0, 120.0, 60.0, 30.0),  # [Hz]
    "pendulum_latency_s": (0.004, 0.008, 0.016, 0.032),  # [s]
}
PUSH_AXES: tuple[str, ...] = ("x", "-x", "y", "-y")
PUSH_TIME = 3.0
"""Pushes hit at 3 s: setpoints have settled, paths are mid-way."""
FACTOR_NAMES = ("plant_friction", "plant_pendulum_mass", "plant_pendulum_length",
                *FACTORS, "push_impulse")  # fmt: skip


def _bases(strategies: Sequence[str], duration: float) -> list[RunSpec]:
    return [replace(b, strategy=s, duration=duration) for b in BASE_TASKS for s in strategies]


def robustness_grid(strategies: Sequence[str] = ("fast",), duration: float = 6.0,
                    mass: float = 0.5, length: float = 0.3) -> list[RunSpec]:  # fmt: skip
    """Every one-factor variant of every base task (and the base itself).

    Args:
        strategies: Solver strategies.
        duration: Simulated time [s].
        mass: The planner's pendulum mass [kg] (the plant's is varied around it).
        length: The planner's pendulum length [m].
    """
    specs = []
    for base in _bases(strategies, duration):
        specs.append(base)
        specs.append(replace(base, plant_friction="identified"))
        for d in STEPS:
            specs.append(replace(base, plant_pendulum_mass=round(mass * (1 + d), 6)))
            specs.append(replace(base, plant_pendulum_length=round(length * (1 + d), 6)))
        for name, levels in FACTORS.items():
            specs += [replace(base, **{name: level}) for level in levels]
    return specs


def factor_of(record: dict) -> tuple[str, object]:
    """(factor, level) of a robustness record: the one setting that differs ('nominal')."""
    defaults = {f.name: f.default for f in fields(RunSpec)}
    for name in FACTOR_NAMES:
        value = record.get(name)
        if value is not None and value == value and value != defaults[name]:
            return name, value
    return "nominal", ""


@dataclass(frozen=True)
class PushResult:
    """Bisection result of one task and direction.

    Attributes:
        base: The task.
        axis: Push direction.
        recovered: Largest impulse tried that the controller recovered from [N s].
        failed: Smallest impulse tried that made it fall [N s] (``None``: none did).
    """

    base: RunSpec
    axis: str
    recovered: float
    failed: float | None


def push_search(store: ResultStore, executor: Executor, strategies: Sequence[str] = ("fast",),
                duration: float = 6.0, high: float = 0.4, iterations: int = 6,
                fn: RunFn = execute) -> Iterator[PushResult | dict]:  # fmt: skip
    """Bisect the largest tip impulse recovered, per base task and direction, all in parallel.

    Yields every run's record as it arrives (stored like any sweep run, so a rerun reuses
    them) and then one :class:`PushResult` per chain.
    """
    chains = {(b.key, axis): [b, axis, 0.0, high, None] for b in _bases(strategies, duration)
              for axis in PUSH_AXES}  # fmt: skip
    for _ in range(iterations):
        specs = {}
        for key, (base, axis, lo, hi, _) in chains.items():
            mid = round(0.5 * (lo + hi), 6)
            specs[key] = replace(base, push_impulse=mid, push_axis=axis, push_time=PUSH_TIME)
        todo = [s for s in specs.values() if store.status(s) is None]
        for _, record in executor.map(fn, todo):
            store.write(record)
            yield record
        for key, spec in specs.items():
            balanced = store.status(spec) == "ok"
            chain = chains[key]
            if balanced:
                chain[2] = spec.push_impulse
            else:
                chain[3] = spec.push_impulse
                chain[4] = spec.push_impulse
    for base, axis, lo, _, failed in chains.values():
        yield PushResult(base, axis, lo, failed)


def robustness_tables(frame: pd.DataFrame, pushes: list[PushResult] | None = None
                      ) -> dict[str, pd.DataFrame]:  # fmt: skip
    """Success rate, errors and the largest delay survived, per task, controller and strategy."""
    marked = frame.copy()
    factors = [factor_of(r) for r in marked.to_dict("records")]
    marked["factor"] = [f for f, _ in factors]
    marked["level"] = [str(level) for _, level in factors]
    marked["ok"] = marked["status"] == "ok"
    keys = ["label", "controller", "strategy"]
    static = marked[marked["factor"] != "push_impulse"]
    per_factor = static.groupby([*keys, "factor"], sort=True).agg(
        runs=("key", "size"), balanced=("ok", "sum"),
        median_error_m=("position_error_m", "median"),
        worst_error_m=("position_error_m", "max")).reset_index()  # fmt: skip
    per_factor["success"] = per_factor["balanced"] / per_factor["runs"]
    levels = static.pivot_table(index=[*keys, "factor", "level"], values=["ok",
                                "position_error_m", "angle_error_deg"],
                                aggfunc="first").reset_index()  # fmt: skip
    delay = static[(static["factor"].isin(["delay_steps", "nominal"]))]
    survived = delay[delay["ok"]].assign(delay=lambda d: d["delay_steps"].fillna(0))
    largest = survived.groupby(keys)["delay"].max().rename("largest delay survived [steps]")
    tables = {"per_factor": per_factor, "levels": levels, "delay": largest.reset_index()}
    if pushes:
        tables["pushes"] = pd.DataFrame([{
            "label": p.base.label, "controller": p.base.controller, "strategy": p.base.strategy,
            "axis": p.axis, "largest impulse recovered [N s]": p.recovered,
            "smallest impulse that made it fall [N s]": p.failed} for p in pushes])  # fmt: skip
    return tables


def robustness_markdown(tables: dict[str, pd.DataFrame], commands: list[str]) -> str:
    """The robustness page: what the controllers survive, factor by factor."""
    fmt = {"index": False, "floatfmt": ".3g"}
    lines = ["# Robustness: a plant that differs from the planner", "",
             "Produced by:", "", *[f"    {c}" for c in commands], "",
             "One factor at a time around each task (H = 20, f = 4, rotated, default preset); "
             "plant-only mismatches: the planner keeps the nominal 0.5 kg, 0.3 m pendulum "
             "and no friction. Errors: setpoints over the last 0.6 s, paths over the whole run.",
             "", "## Success per factor", "", tables["per_factor"].to_markdown(**fmt), "",
             "## Largest actuation delay survived", "", tables["delay"].to_markdown(**fmt), ""]
    if "pushes" in tables:
        lines += ["## Largest tip push recovered (bisection)", "",
                  f"A constant force for 10 ms on the pendulum tip at t = {PUSH_TIME:g} s.", "",
                  tables["pushes"].to_markdown(**fmt), ""]
    lines += ["## Every level", "", tables["levels"].to_markdown(**fmt), ""]
    return "\n".join(lines)
