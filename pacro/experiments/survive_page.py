"""The survival sweep's page: which stress cases each controller survives, and how well.

Per stress case (:data:`~pacro.experiments.survive.STRESS_CASES`) and controller: the runs that
failed (fell or crashed) of all, over the rig's four tasks and the lab's eight, and the hold's
whole-run tip error against issue 33's goal (at most 5e-3 m).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .._io import write_atomic
from .rates import wilson
from .store import ResultStore
from .survive import (
    LAB_COMBINATION,
    STRESS_CASES,
    SURVIVAL_CONTROLLERS,
    is_lab_combination,
    stress_case,
)

HOLD_GOAL_M = 5e-3
"""Issue 33: the hold's whole-run tip error under each stress case [m]."""


def _task(row: pd.Series) -> str:
    if row["task"] == "reference":
        return "eight"
    if row["task"] == "setpoint":
        return "hold" if float(row["distance"]) == 0.0 else "headline"
    return str(row["task"])


def survival_page(frame: pd.DataFrame, commands: list[str]) -> str:
    """The page of a survival sweep's records."""
    if frame.empty:
        return "# Survival sweep\n\nNo records yet.\n"
    frame = frame.assign(case=[stress_case(int(s)) for s in frame["noise_seed"]],
                         name=frame.apply(_task, axis=1),
                         failed=~frame["outcome"].isin(("balanced", "missed")))  # fmt: skip
    lab = frame["estimator"].map(is_lab_combination) if "estimator" in frame else \
        pd.Series(False, index=frame.index)  # fmt: skip
    combination, frame = frame[lab], frame[~lab]
    commits = sorted({str(c)[:8] for c in frame.get("provenance.git_commit", [])})
    names = [n for n in ("hold", "headline", "circle", "spiral", "eight")
             if n in set(frame["name"])]  # fmt: skip
    tuned = []
    for name, what in (("estimator_disturbance_rate", "disturbance rate [N m / s^0.5]"),
                       ("estimator_armature", "learned rotor inertia [kg m^2]")):
        column = frame.get(f"settings.sensing.{name}")
        values = sorted({float(v) for v in column.dropna()}) if column is not None else []
        if values:
            tuned.append(f"{what} {', '.join(f'{v:g}' for v in values)}")
    tuning = (" The EKF's own tuning on every run: " + "; ".join(tuned) + ".") if tuned \
        else ""  # fmt: skip
    lines = ["# Survival sweep: what the real arm may be, and the controller does not know", "",
             "Under `--rig lab` (the plant drawn per seed around the identified arm), each seed "
             f"with one stress case in turn; tasks: {', '.join(names)}. "
             f"{len(frame) + len(combination)} runs ({len(combination)} of them the lab's "
             f"combination on the hold), code version {', '.join(commits) or '-'}.{tuning}", "",
             "Made by:", "", "```bash", *commands, "```", "",
             "## Failed runs (fell or crashed) per stress case", "",
             "| stress case | " + " | ".join(SURVIVAL_CONTROLLERS) + " |",
             "|---|" + "---|" * len(SURVIVAL_CONTROLLERS)]  # fmt: skip
    for case in STRESS_CASES:
        cells = []
        for c in SURVIVAL_CONTROLLERS:
            part = frame[(frame["case"] == case) & (frame["controller"] == c)]
            k, n = int(part["failed"].sum()), len(part)
            cells.append(f"{k} of {n}" if n else "-")
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    lines += ["", "## The hold's whole-run tip error per stress case [m]", "",
              f"Each seed's (goal: at most {HOLD_GOAL_M:g} m); `fell`: fell or crashed.", "",
              "| stress case | " + " | ".join(SURVIVAL_CONTROLLERS) + " |",
              "|---|" + "---|" * len(SURVIVAL_CONTROLLERS)]  # fmt: skip
    hold = frame[frame["name"] == "hold"]
    for case in STRESS_CASES:
        cells = []
        for c in SURVIVAL_CONTROLLERS:
            part = hold[(hold["case"] == case) & (hold["controller"] == c)].sort_values(
                "noise_seed")  # fmt: skip
            cells.append(", ".join("fell" if f else f"{float(e):.2g}" for f, e in zip(
                part["failed"], part["run_position_error_m"], strict=True)) or "-")
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    lines += ["", "## Per controller and task", "", "Torque change: each balanced run's "
              "largest mean |delta tau| per 2 ms step over the joints, their median.", "",
              "| controller | task | failed | P(fail) 95 % | tip error, median of the balanced [m] "
              "| torque change, median of the balanced [N m per step] |",
              "|---|---|---|---|---|---|"]  # fmt: skip
    rates = [f"torque_rate_nm.j{j}" for j in range(1, 5)]
    for c in SURVIVAL_CONTROLLERS:
        for name in ("hold", "headline", "circle", "spiral", "eight"):
            part = frame[(frame["controller"] == c) & (frame["name"] == name)]
            if part.empty:
                continue
            k, n = int(part["failed"].sum()), len(part)
            lo, hi = wilson(k, n)
            column = "run_position_error_m" if name == "hold" else "position_error_m"
            ok = part[~part["failed"]][column].astype(float)
            med = f"{np.median(ok):.3g}" if len(ok) else "-"
            rate = part[~part["failed"]].reindex(columns=rates).astype(float).max(axis=1)
            dtau = f"{np.median(rate):.3g}" if rate.notna().any() else "-"
            lines.append(f"| {c} | {name} | {k} of {n} | [{lo:.2f}, {hi:.2f}] | {med} | "
                         f"{dtau} |")
    lines += ["", "## Goals (issue 33, item 5)", "", "| goal | measured | verdict |",
              "|---|---|---|"]
    total = frame.groupby("controller")["failed"].agg(["sum", "count"])
    for c in SURVIVAL_CONTROLLERS:
        if c in total.index:
            k, n = int(total.loc[c, "sum"]), int(total.loc[c, "count"])
            lines.append(f"| {c}: no fall or crash on any plant and task | {k} of {n} failed | "
                         f"{'met' if k == 0 else 'not met'} |")
        hold = frame[(frame["controller"] == c) & (frame["name"] == "hold")]
        if not hold.empty:
            worst = float(hold["run_position_error_m"].astype(float)
                          .where(~hold["failed"], np.inf).max())  # fmt: skip
            verdict = "met" if worst <= HOLD_GOAL_M else "not met"
            measured = f"worst {worst:.3g} m" if np.isfinite(worst) else \
                f"{int(hold['failed'].sum())} of {len(hold)} holds fail"  # fmt: skip
            lines.append(f"| {c}: hold tip error <= 5e-3 m under every stress case | "
                         f"{measured} | {verdict} |")
    lines += _combination_lines(combination)
    return "\n".join(lines) + "\n"


def _combination_lines(part: pd.DataFrame) -> list[str]:
    """The goal row of the lab's own combination on the hold (no stress case)."""
    if part.empty:
        return []
    part = part.sort_values("noise_seed")
    k, n = int(part["failed"].sum()), len(part)
    errors = ", ".join("fell" if f else f"{float(e):.2g}" for f, e in zip(
        part["failed"], part["run_position_error_m"], strict=True))  # fmt: skip
    what = f"`--controller {LAB_COMBINATION['controller']} --estimator " \
        f"{LAB_COMBINATION['estimator']}`"  # fmt: skip
    return [f"| the lab's combination ({what}) balances the hold on the drawn plants, seeds "
            f"0-{n - 1} | {n - k} of {n} balance; whole-run tip error [m] {errors} | "
            f"{'met' if k == 0 else 'not met'} |"]


def write_survival_page(store: ResultStore) -> Path | None:
    """Write ``README.md`` of the sweep's folder (``None`` when it holds no records)."""
    frame = store.load()
    if frame.empty:
        return None
    path = store.root / "README.md"
    commands = [line for line in (store.root / "commands.txt").read_text().splitlines()
                if line.strip()] if (store.root / "commands.txt").is_file() else []  # fmt: skip
    write_atomic(path, survival_page(frame, commands))
    return path
