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
        if base.controller == "pmpc" and base.task in ("setpoint", "circle"):
            # the goal of the robustness issue: identified friction and a +-10 % pendulum mass
            specs += [replace(base, plant_friction="identified",
                              plant_pendulum_mass=round(mass * f, 6)) for f in (0.9, 1.1)]
    return specs


def factor_of(record: dict) -> tuple[str, object]:
    """(factor, level) of a robustness record: the settings that differ ('nominal': none)."""
    defaults = {f.name: f.default for f in fields(RunSpec)}
    found = []
    for name in FACTOR_NAMES:
        value = record.get(name)
        if value is not None and value == value and value != defaults[name]:
            found.append((name, value))
    if not found:
        return "nominal", ""
    if len(found) == 1:
        return found[0]
    return "+".join(n for n, _ in found), ", ".join(str(v) for _, v in found)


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
    goal = static[static["factor"] == "plant_friction+plant_pendulum_mass"]
    report = {"setpoint": 7.065e-3, "circle": 6.32e-3}  # Tables III and IV
    goal = goal.assign(**{"report error [m]": goal["task"].map(report)})
    goal = goal.assign(met=goal["ok"] & (goal["position_error_m"] <= goal["report error [m]"]))
    tables = {"per_factor": per_factor, "levels": levels, "delay": largest.reset_index(),
              "goal": goal[[*keys, "level", "status", "position_error_m", "report error [m]",
                            "met"]]}  # fmt: skip
    if pushes:
        tables["pushes"] = pd.DataFrame([{
            "label": p.base.label, "controller": p.base.controller, "strategy": p.base.strategy,
            "axis": p.axis, "largest impulse recovered [N s]": p.recovered,
            "smallest impulse that made it fall [N s]": p.failed} for p in pushes])  # fmt: skip
    return tables


def _levels_of(tables: dict[str, pd.DataFrame], factor: str) -> pd.DataFrame:
    rows = tables["levels"][tables["levels"]["factor"] == factor].copy()
    rows["value"] = pd.to_numeric(rows["level"], errors="coerce")
    return rows


def expectations(tables: dict[str, pd.DataFrame], sim_dt: float = 0.002) -> list[str]:
    """What the measurements say a user should expect on the real rig, one line per factor.

    Every statement is computed from the tables (nothing here is a fixed figure).
    """
    lines = []
    goal = tables["goal"]
    if len(goal):
        lines.append(f"- Identified friction with a +-10 % pendulum mass: {int(goal['met'].sum())}"
                     f" of {len(goal)} runs balance within the report's errors.")  # fmt: skip
    for row in tables["delay"].itertuples(index=False):
        steps = int(row[-1])
        who = f"- {row.label} ({row.controller}, {row.strategy})"
        lines.append(f"{who}: torques may arrive up to {steps} simulation steps "
                     f"({1e3 * steps * sim_dt:.0f} ms) late." if steps else
                     f"{who}: falls with one step ({1e3 * sim_dt:.0f} ms) of actuation delay.")
    latency = _levels_of(tables, "pendulum_latency_s")
    if len(latency):
        failed = latency[~latency["ok"].astype(bool)]
        if len(failed) == len(latency):
            lines.append(f"- A pendulum measurement {1e3 * latency['value'].min():.0f} ms old "
                         "(the smallest latency tried) already makes every task fall: on the "
                         "rig the pendulum angle has to reach the controller faster than that, "
                         "or be predicted forward by an estimator (pacro has none yet).")
        else:
            ok = latency[latency["ok"].astype(bool)]
            lines.append(f"- Pendulum latency: {len(ok)} of {len(latency)} runs balance (up to "
                         f"{1e3 * ok['value'].max():.0f} ms).")
    rate = _levels_of(tables, "pendulum_rate_hz")
    if len(rate):
        ok = rate[rate["ok"].astype(bool)]
        lines.append(f"- Pendulum measured at a lower rate: {len(ok)} of {len(rate)} runs balance"
                     + (f" (slowest that balanced: {ok['value'].min():g} Hz)." if len(ok)
                        else "; none does at the rates tried (down from "
                             f"{rate['value'].max():g} Hz)."))  # fmt: skip
    noise = _levels_of(tables, "joint_noise")
    if len(noise):
        bad = noise[~noise["ok"].astype(bool)]
        clean = noise[noise["value"] < bad["value"].min()] if len(bad) else noise
        lines.append("- Encoder noise: every task balances with noise up to "
                     f"{clean['value'].max():g} rad" if len(clean) else
                     "- Encoder noise: even the smallest level tried makes a task fall")
        lines[-1] += f" ({len(noise) - len(bad)} of {len(noise)} runs balance)."
    if "pushes" in tables:
        pushes = tables["pushes"]
        weakest = pushes.groupby(["label", "controller"])[
            "largest impulse recovered [N s]"].min()  # fmt: skip
        lines.append("- Tip pushes recovered in every direction tried: "
                     + ", ".join(f"{lab} ({c}) {v:.2f} N s" for (lab, c), v in weakest.items())
                     + ".")
    return lines


def robustness_markdown(tables: dict[str, pd.DataFrame], commands: list[str]) -> str:
    """The robustness page: what the controllers survive, factor by factor."""
    fmt = {"index": False, "floatfmt": ".3g"}
    lines = ["# Robustness: a plant that differs from the planner", "",
             "Produced by:", "", *[f"    {c}" for c in commands], "",
             "One factor at a time around each task (H = 20, f = 4, rotated, default preset); "
             "plant-only mismatches: the planner keeps the nominal 0.5 kg, 0.3 m pendulum "
             "and no friction. Errors: setpoints over the last 0.6 s, paths over the whole run.",
             "", "## What to expect on the rig", "", *expectations(tables), "",
             "## Success per factor", "", tables["per_factor"].to_markdown(**fmt), "",
             "![position error against the plant's pendulum error](figures/mismatch.png)", "",
             "## Goal: identified friction and a +-10 % pendulum mass", "",
             "No fall, and a position error within the report's Table III / IV values.", "",
             tables["goal"].to_markdown(**fmt), "",
             "## Largest actuation delay survived", "", tables["delay"].to_markdown(**fmt), ""]
    if "pushes" in tables:
        lines += ["## Largest tip push recovered (bisection)", "",
                  f"A constant force for 10 ms on the pendulum tip at t = {PUSH_TIME:g} s.", "",
                  tables["pushes"].to_markdown(**fmt), ""]
    lines += ["## Every level", "", tables["levels"].to_markdown(**fmt), ""]
    return "\n".join(lines)


def robustness_png(frame: pd.DataFrame, mass: float = 0.5, length: float = 0.3) -> bytes:
    """Position error against the plant's pendulum mass and length error, per task (x: fell)."""
    import io

    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained", sharey=True)
    for ax, (name, nominal, title) in zip(axes, (("plant_pendulum_mass", mass, "mass"),
                                                 ("plant_pendulum_length", length, "length")),
                                          strict=True):  # fmt: skip
        for (label, controller, strategy), sub in frame.groupby(["label", "controller",
                                                                 "strategy"]):  # fmt: skip
            values = sub[name] if name in sub else pd.Series(dtype=float)
            nominal_rows = sub[values.isna()] if len(values) else sub.iloc[:0]
            part = sub[values.notna()] if len(values) else sub.iloc[:0]
            part = part[[factor_of(r)[0] == name for r in part.to_dict("records")]]
            base = nominal_rows[[factor_of(r)[0] == "nominal"
                                 for r in nominal_rows.to_dict("records")]]  # fmt: skip
            x = list(100 * (part[name] / nominal - 1)) + [0.0] * len(base)
            y = list(part["position_error_m"]) + list(base["position_error_m"])
            ok = list(part["status"] == "ok") + list(base["status"] == "ok")
            order = sorted(range(len(x)), key=x.__getitem__)
            line = ax.plot([x[i] for i in order], [y[i] for i in order], marker="o",
                           label=f"{controller} {label} ({strategy})")[0]  # fmt: skip
            ax.plot([x[i] for i in order if not ok[i]], [y[i] for i in order if not ok[i]],
                    "x", color=line.get_color(), markersize=10)  # fmt: skip
        ax.set_xlabel(f"plant pendulum {title} error [%]")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("position error [m] (x: fell)")
    axes[1].legend(fontsize=7)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()
