"""The twin's page: the lab's controller in the twin beside the real arm, then pacro's.

Read from a folder of ``pacro sweep twin`` (its records and run folders): per real log one
validation table (:func:`pacro.twin.statistics.compare`: real, twin mean and range over the
sampled plants, ratio, match), the ablations of the lab's controller on the hold (what the
twin is without one thing at a time: the evidence for the causes of what does not match),
and the predictions: pacro's controllers on the same tasks and plants, with the falls' Wilson
interval and the tip error's range, against the goals of issue 33.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from .._io import write_atomic
from ..experiments.rates import wilson
from ..experiments.store import ResultStore
from ..experiments.twin import TWIN_ABLATIONS, TwinUnknowns, twin_ablation_grid, twin_spec
from ..logs import EXAMPLES
from .calibrate import candidates
from .plan import compare_plans, lab_eight_plan, read_lab_plan
from .statistics import FIGURES, compare, log_statistics, run_statistics

HOLD_GOAL_M, EIGHT_GOAL_M = 5.0e-3, 3.1e-3
"""Prediction goals: 10x below the real LQR's 5.03e-2 m (hold) and 3.09e-2 m (eight)."""
REAL_DTAU_NM = (0.63, 0.83, 0.23, 0.34)
"""The real LQR's mean |delta tau| per 8 ms sample on the eight (``rig.md``) [N m]."""
PREDICTED = ("pmpc", "mpc", "lqr")


def _records(root: Path) -> dict[str, dict]:
    out = {}
    for f in sorted((root / "records").glob("*.json")):
        r = json.loads(f.read_text())
        out[r["key"]] = r
    return out


def _twins(root: Path, records: dict[str, dict], task: str, controller: str,
           seeds: range, **changes: object) -> tuple[list, list[dict]]:  # fmt: skip
    figs, recs = [], []
    for s in seeds:
        key = twin_spec(task, controller, s, **changes).key
        if key not in records:
            continue
        recs.append(records[key])
        folder = root / "runs" / key
        if (folder / "run.npz").is_file():
            figs.append(run_statistics(folder))
    return figs, recs


def _fmt(x: float) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.3g}"


def _table(frame: pd.DataFrame) -> list[str]:
    lines = ["| figure | real | twin mean | twin min | twin max | ratio | matches |",
             "|---|---|---|---|---|---|---|"]
    for r in frame.itertuples(index=False):
        lines.append(f"| {r.figure} | {_fmt(r.real)} | {_fmt(r[2])} | {_fmt(r[3])} | "
                     f"{_fmt(r[4])} | {_fmt(r.ratio)} | {'yes' if r.matches else 'no'} |")
    return lines


def _falls(recs: list[dict]) -> tuple[int, int]:
    return sum(r["status"] != "ok" for r in recs), len(recs)


def _fall_text(k: int, n: int) -> str:
    lo, hi = wilson(k, n)
    return f"{k} of {n} (P(fail) 95 % interval [{lo:.2f}, {hi:.2f}])"


def twin_page(root: str | Path, plants: int, command: str = "", calibration_seeds: int = 3
              ) -> str:  # fmt: skip
    """The page of a ``pacro twin`` folder with ``plants`` sampled plants."""
    root = Path(root)
    records = _records(root)
    seeds = range(plants)
    found = candidates(root, calibration_seeds)
    unknowns = found[0].unknowns if found else TwinUnknowns()
    u = unknowns.changes()
    commits = sorted({str(r.get("provenance.git_commit", ""))[:8] for r in records.values()})
    lines = ["# The twin against the real arm", "",
             "The lab's two real runs (`example:hold`, 40 s; `example:eight`, 65 s; "
             "`shared/data/lab-real-wam`) beside the twin: the same tasks under `--rig lab` "
             "(its plant drawn per seed from the real arm's identified 95 % intervals and "
             "stated ranges, `pacro.rig.uncertainty`; the controller's model the identified "
             "arm's nominal one; 4 markers at 120 Hz; drawn computation delay; the frame "
             "latency and marker noise calibrated below) with the rig's pendulum (0.4675 m, "
             f"0.1032 kg), one plant per seed, {plants} seeds. Code version: "
             f"{', '.join(commits) or '-'}.", "",
             "Made by:", "", "```bash", command or f"pacro twin --out {root}", "```", ""]
    goals = []
    # -- calibration ------------------------------------------------------------------------
    if found:
        lines += ["## Calibration on the real hold", "",
                  "The unknowns never measured on the rig, frame latency and marker noise "
                  "(the filter stays tuned to 1 mm), tried on the hold with the lab's "
                  f"controller and observer, {calibration_seeds} plants each; best first "
                  "(all balancing before any that fails, then the score: mean |log(twin / "
                  "real)| over the figures). The eight is not used: it is the held-out judge.",
                  "", "| latency [ms] | marker noise [mm] | failed | score |", "|---|---|---|---|"]
        lines += [f"| {c.unknowns.latency_s * 1e3:g} | {c.unknowns.marker_noise_m * 1e3:g} | "
                  f"{c.failed} of {c.runs} | {_fmt(c.score)} |" for c in found]
        lines += ["", f"Chosen: **{unknowns.text()}**; every run below has it.", ""]
    # -- validation -------------------------------------------------------------------------
    lines += ["## The lab's controller and observer in the twin", "",
              "`--controller lab-lqr --estimator luenberger` (the lab's LQR as it ran, "
              "`pacro.control.lab_lqr`; its observer, gains 0.25 / 25 / 0). A twin run that "
              "falls contributes its figures until the fall. The J1/J3 correlation's ratio "
              "column is the difference twin - real.", ""]
    for task in ("hold", "eight"):
        real = log_statistics(task)
        figs, recs = _twins(root, records, task, "lab-lqr", seeds, **u)
        k, n = _falls(recs)
        held_out = " (held out)" if task == "eight" else ""
        lines += [f"### {task}{held_out}", "", f"Failed (fell or crashed): {_fall_text(k, n)}; "
                  f"covered {np.mean([f.duration_s for f in figs]) if figs else 0:.1f} s on "
                  f"average of the real {real.duration_s:.1f} s.", ""]
        if figs:
            table = compare(real, figs)
            lines += _table(table) + [""]
            goals.append((f"lab's controller balances the whole {task} on every plant",
                          f"{n - k} of {n} balance", k == 0 and n > 0))
            goals.append((f"{task}: every figure within a factor 2 (correlation +-0.15)",
                          f"{int(table['matches'].sum())} of {len(table)} match",
                          bool(table["matches"].all())))  # fmt: skip
    # -- ablations --------------------------------------------------------------------------
    ablations = twin_ablation_grid(3, unknowns)
    rows = []
    base = [records.get(twin_spec("hold", "lab-lqr", s, **u).key) for s in range(3)]
    base = [r for r in base if r]
    if base:
        rows.append(("as run (the rows above)", base))
    for name, specs in ablations.items():
        recs = [records[s.key] for s in specs if s.key in records]
        if recs:
            rows.append((f"without: {name}", recs))
    if rows:
        lines += ["## Why: the lab's controller on the hold without one thing at a time", "",
                  "Seeds 0-2, the same plants; ranked by how long the runs last.", "",
                  "| variant | balanced | mean time to fall or end [s] | whole-run tip error "
                  "[m], mean |", "|---|---|---|---|"]
        ranked = sorted(rows, key=lambda r: -np.mean([x["simulated_time_s"] for x in r[1]]))
        for name, recs in ranked:
            ok = sum(r["status"] == "ok" for r in recs)
            t = np.mean([r["simulated_time_s"] for r in recs])
            e = np.mean([r["run_position_error_m"] for r in recs])
            lines.append(f"| {name} | {ok} of {len(recs)} | {t:.1f} | {e:.3g} |")
        lines += ["", "Variants: " + "; ".join(f"{k}: `{v}`" for k, v in
                                                TWIN_ABLATIONS.items()) + ".", ""]  # fmt: skip
    # -- the lab's plan -----------------------------------------------------------------------
    plan = compare_plans(lab_eight_plan().us, read_lab_plan(EXAMPLES["eight"].plan))
    lines += ["## The lab's LQR plan of the eight", "",
              "pacro's plan of the lab's eight (`--controller lab-lqr`: the lab's weights, the "
              "rig's pendulum, the real log's first sample, the reference played 6 times) "
              "against the plan the lab logged on the real arm (`solver_results.npy`), node by "
              f"node over {plan.nodes} nodes: RMS torque difference "
              f"{plan.rms_difference_nm:.3g} N m, {100 * plan.ratio:.1f} % of the logged plan's "
              f"RMS torque {plan.rms_theirs_nm:.3g} N m (per joint J1..J4: "
              + " / ".join(f"{v:.2g}" for v in plan.per_joint_rms_difference_nm) + " N m).",
              ""]  # fmt: skip
    goals.append(("pacro's plan of the eight within 15 % RMS of the lab's logged plan",
                  f"{100 * plan.ratio:.1f} %", plan.ratio <= 0.15))
    # -- predictions ------------------------------------------------------------------------
    lines += ["## Predictions: pacro's controllers on the same tasks and plants", "",
              "With the EKF (the rig's default). Tip error: whole run (hold) and the eight's "
              "run; the real LQR: 5.03e-2 m (hold) and 3.09e-2 m (eight).", "",
              "| task | controller | failed | tip error mean [min, max] [m] | mean abs delta "
              "tau per 8 ms J1..J4 [N m] |", "|---|---|---|---|---|"]
    for task, goal in (("hold", HOLD_GOAL_M), ("eight", EIGHT_GOAL_M)):
        for c in PREDICTED:
            figs, recs = _twins(root, records, task, c, seeds, **u)
            if not recs:
                continue
            k, n = _falls(recs)
            err = np.array([f.values["tip_error_m"] for f in figs])
            dtau = np.array([[f.values[f"dtau_j{j}_nm"] for j in range(1, 5)] for f in figs])
            mean_dtau = dtau.mean(axis=0) if len(dtau) else np.full(4, np.nan)
            lines.append(f"| {task} | {c} | {_fall_text(k, n)} | {_fmt(err.mean())} "
                         f"[{_fmt(err.min())}, {_fmt(err.max())}] | "
                         f"{' / '.join(_fmt(v) for v in mean_dtau)} |")
            goals.append((f"{c}, {task}: tip error <= {goal:.1e} m, no failure",
                          f"{_fmt(err.mean())} m, {k} of {n} failed",
                          k == 0 and bool(err.mean() <= goal)))
            goals.append((f"{c}, {task}: delta tau per 8 ms <= the real LQR's",
                          " / ".join(_fmt(v) for v in mean_dtau),
                          bool(np.all(mean_dtau <= np.array(REAL_DTAU_NM)))))
    lines += ["", "## Goals (issue 33)", "", "| goal | measured | verdict |", "|---|---|---|"]
    lines += [f"| {g} | {m} | {'met' if ok else 'not met'} |" for g, m, ok in goals]
    lines += ["", "Figures (`pacro.twin.statistics.FIGURES`): " +
              "; ".join(FIGURES.values()) + "."]  # fmt: skip
    return "\n".join(lines) + "\n"


def write_twin_page(root: str | Path, plants: int, out: str | Path | None = None,
                    command: str = "", calibration_seeds: int = 3) -> Path:  # fmt: skip
    """Write :func:`twin_page` to ``out`` (default ``root/README.md``)."""
    ResultStore(root)  # a results folder, or an error naming it
    path = Path(out) if out is not None else Path(root) / "README.md"
    write_atomic(path, twin_page(root, plants, command, calibration_seeds))
    return path
