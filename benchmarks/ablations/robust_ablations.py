"""Ablations of the fast strategy (robustness issue): what each ingredient buys, measured.

Four parts, each writes its rows to ``benchmarks/results/ablations/ablations.json`` (merged by
name) and rebuilds ``benchmarks/results/ablations/README.md``:

- ``hard``: experiment 1's runs where pacro's former strategy (one real-time iteration per
  solve, no torque margin: ``benchmarks/results/ablations/exp1_*_rti1``) fell and the
  baseline balanced, rerun under each variant of the iteration budget.
- ``standard``: the 54 PMPC setpoint runs of experiment 1 in the standard configuration at
  f = 4, where the fast strategy falls more often than the baseline, under variants that each
  undo one difference to the baseline.
- ``short``: experiment 1's PMPC setpoints at H 5, f 1 (10 ms look-ahead) with the smooth
  presets forced (the default keeps the report's weights there).
- ``paths``: the default circle and spiral (rotated, PMPC, H 20, f 4) under each variant of the
  torque margin, the move-suppression (torque-rate) cost, feedback, factor and weights.

It uses options that have since left the library (the deadline guard, the move-suppression
cost, the rollout warm start, the scaled feedback correction): it runs at commit
``e69327ed`` (``git checkout e69327ed -- pacro`` in a scratch clone) and refuses here.

Usage: ``python benchmarks/ablations/robust_ablations.py hard|standard|short|paths
[--variant NAME ...] [--controller mpc,pmpc]`` (two runs in parallel, each pinned to one
core, as the speed benchmark).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent / "results"
OUT = ROOT / "ablations"
GRID_KEYS = ("configuration", "horizon", "factor", "direction", "distance", "orientation")

# name -> (MpcSettings overrides, ProblemSettings overrides, CostWeights overrides of the MPC,
# CostWeights overrides of the offline plan). Weights start from the fast strategy's presets
# (CostWeights.smooth_setpoint / smooth_tracking); REPORT_* turn them back into the report's
# (setpoint / tracking), the base of every row measured before the smooth presets.
REPORT_MPC = {"acceleration": 0.0, "upright": 1e3, "terminal_upright": 1e4}
REPORT_SETPOINT_PLAN = {"acceleration": 0.0}
R = "report weights: "


def _report(mpc: dict, prob: dict, weights: dict | None = None, plan: dict | None = None):
    """A variant on top of the report's weights (the fast strategy before the smooth presets)."""
    return mpc, prob, {**REPORT_MPC, **(weights or {})}, {**REPORT_MPC, **(plan or {})}


HARD_VARIANTS = {
    R + "rti1": _report({"max_iterations": 1}, {"torque_margin": 0.0}),
    R + "rti1+margin": _report({"max_iterations": 1}, {}),
    R + "it10": _report({}, {}),
    R + "it10 + guard 0.6": _report({"deadline_guard": True}, {}),
    R + "it3": _report({"max_iterations": 3}, {}),
    R + "it10, 3-step line search": _report({"line_search": (1.0, 0.5, 0.25)}, {}),
    "default": ({}, {}, {}, {}),
    "default + guard 0.6": ({"deadline_guard": True}, {}, {}, {}),
}
STANDARD_VARIANTS = {
    R + "default": _report({}, {}),
    R + "no margin": _report({}, {"torque_margin": 0.0}),
    R + "no feedback": _report({"feedback": False}, {}),
    R + "converged (30 it, th_stop 5e-5)": _report({"max_iterations": 30,
                                                    "stop_threshold": 5e-5}, {}),
    R + "converged, no feedback": _report({"max_iterations": 30, "stop_threshold": 5e-5,
                                           "feedback": False}, {}),
    R + "hinge penalty 1e10": _report({}, {"hinge_penalty": 1e10}),
    R + "tip weight /10": _report({}, {}, {"tip": 5e3, "terminal_tip": 5e3}),
    "default": ({}, {}, {}, {}),
    "smooth, report's tilt weights": ({}, {}, {"upright": 1e3, "terminal_upright": 1e4}, {}),
    "smooth, no acceleration cost": ({}, {}, {"acceleration": 0.0}, {"acceleration": 0.0}),
    "smooth, acceleration 1e-3": ({}, {}, {"acceleration": 1e-3}, {"acceleration": 1e-3}),
}
PATH_VARIANTS = {
    R + "default": _report({}, {}),
    R + "rti1, no margin (former fast)": _report({"max_iterations": 1}, {"torque_margin": 0.0}),
    R + "no margin": _report({}, {"torque_margin": 0.0}),
    R + "margin 0.2": _report({}, {"torque_margin": 0.2}),
    R + "torque rate 1e-3": _report({}, {"torque_rate": 1e-3}),
    R + "torque rate 1": _report({}, {"torque_rate": 1.0}),
    R + "torque rate 100": _report({}, {"torque_rate": 100.0}),
    R + "no feedback": _report({"feedback": False}, {}),
    R + "f 2": _report({"factor": 2}, {}),
    R + "control weight x10": _report({}, {}, {"control": 1e-2}),
    R + "tip weight /10": _report({}, {}, {"tip": 5e3, "terminal_tip": 5e3}),
    R + "velocity weights x10": _report({}, {}, {"arm_velocity": 1.0, "pendulum_velocity": 1.0,
                                                 "terminal_velocity": 10.0}),
    R + "no angle barrier": _report({}, {}, {"angle_barrier": 0.0}),
    "default": ({}, {}, {}, {}),
    "smooth, no acceleration cost": ({}, {}, {"acceleration": 0.0}, {"acceleration": 0.0}),
    "smooth, report's tilt weights": ({}, {}, {"upright": 1e3, "terminal_upright": 1e4},
                                      {"upright": 1e3, "terminal_upright": 1e4}),
    "smooth, terminal tilt 1e4": ({}, {}, {"terminal_upright": 1e4}, {"terminal_upright": 1e4}),
    "smooth, acceleration 1e-2": ({}, {}, {"acceleration": 1e-2}, {"acceleration": 1e-2}),
    "smooth, acceleration 1e-3": ({}, {}, {"acceleration": 1e-3}, {"acceleration": 1e-3}),
    "smooth, no feedback": ({"feedback": False}, {}, {}, {}),
    "smooth, f 2": ({"factor": 2}, {}, {}, {}),
}  # fmt: skip
# The smooth presets given explicitly (at commit 7559148 the default kept the report's weights
# below a 40 ms look-ahead; the same settings are the default now).
FORCED = {"acceleration": 1e-4}
SHORT_VARIANTS = {"smooth presets forced": ({}, {}, FORCED, FORCED)}


def _run(job: dict) -> dict:
    """One run with the variant's settings (in a worker pinned to one core)."""
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {job["core"]})
    from pacro.control import CostWeights, run
    from pacro.experiments import RunSpec
    from pacro.tasks import SetpointTask

    spec = RunSpec(**job["spec"])
    mpc_over, prob_over, weight_over, plan_over = job["variant"]
    config = spec.run_config()
    mpc = replace(config.mpc, **mpc_over)
    task = spec.build_task()
    setpoint = isinstance(task, SetpointTask)
    if prob_over or weight_over:
        weights = (CostWeights.smooth_setpoint() if setpoint and spec.controller == "mpc"
                   else CostWeights.smooth_tracking())  # fmt: skip
        mpc = replace(mpc, problem=replace(mpc.problem_settings, **prob_over))
        config = replace(config, weights=replace(weights, **weight_over))
    if plan_over:
        plan = CostWeights.smooth_setpoint() if setpoint else CostWeights.smooth_tracking()
        if setpoint:  # the setpoint plan keeps its tilt weights: only the acceleration differs
            plan_over = {k: v for k, v in plan_over.items() if k == "acceleration"}
        config = replace(config, preplan_weights=replace(plan, **plan_over))
    result = run(task, replace(config, mpc=mpc))
    m = result.metrics
    return {**job["spec"], "variant": job["name"], "fell": result.fell,
            "position_error_m": m.position_error_m, "solver_time_s": m.solver_time_s,
            "iterations_mean": m.iterations_mean, "deadline_misses": m.deadline_misses,
            "solve_time_max_s": m.solve_time_max_s, "torque_rate_nm": list(m.torque_rate_nm),
            "torque_saturation": list(m.torque_saturation)}  # fmt: skip


def hard_specs(controller: str) -> list[dict]:
    """Runs of experiment 1 where the former strategy fell and the baseline balanced."""
    import pandas as pd

    former = pd.read_csv(OUT / f"exp1_{controller}_rti1" / "results.csv")
    base = pd.read_csv(ROOT / "experiments" / f"exp1_{controller}_baseline_default" /
                       "results.csv")  # fmt: skip
    m = former.merge(base, on=list(GRID_KEYS), suffixes=("_f", "_b"))
    m = m[(m.status_f != "ok") & (m.status_b == "ok")]
    return [{"task": "setpoint", "controller": controller, "configuration": r.configuration,
             "horizon": int(r.horizon), "factor": int(r.factor), "direction": r.direction,
             "distance": float(r.distance), "orientation": int(r.orientation)}
            for r in m.itertuples()]  # fmt: skip


def standard_specs() -> list[dict]:
    """Experiment 1's PMPC setpoints in the standard configuration at f = 4 (3 H x 18)."""
    from pacro.experiments import REPORT_HORIZONS, REPORT_SETPOINTS

    return [{"task": "setpoint", "controller": "pmpc", "configuration": "standard",
             "horizon": h, "factor": 4, "direction": d, "distance": dist, "orientation": o}
            for h in REPORT_HORIZONS for d, dist, o in REPORT_SETPOINTS]  # fmt: skip


def short_specs() -> list[dict]:
    """Experiment 1's PMPC setpoints at the shortest look-ahead, 10 ms (H 5, f 1)."""
    from pacro.experiments import REPORT_SETPOINTS
    from pacro.models import CONFIGURATIONS

    return [{"task": "setpoint", "controller": "pmpc", "configuration": c, "horizon": h,
             "factor": f, "direction": d, "distance": dist, "orientation": o}
            for c in CONFIGURATIONS for h, f in ((5, 1),)
            for d, dist, o in REPORT_SETPOINTS]  # fmt: skip


def path_specs() -> list[dict]:
    """The default circle and spiral of ``pacro run-circle`` / ``pacro run-spiral``."""
    return [{"task": "circle", "plane": "xz", "radius": 0.1, "revolutions": 4},
            {"task": "spiral", "plane": "xy", "radius": 0.1, "revolutions": 2,
             "height": 0.12}]  # fmt: skip


def _table(rows: list[dict], part: str) -> list[str]:
    import pandas as pd

    d = pd.DataFrame(rows)
    lines = []
    if part == "standard":
        lines += ["| variant | falls H 5 / 10 / 20 (of 18 each) | solver time [s] |",
                  "|---|---|---|"]  # fmt: skip
        for v, g in d.groupby("variant", sort=False):
            per_h = g.groupby("horizon")["fell"].sum()
            lines.append(f"| {v} | {' / '.join(str(int(per_h.get(h, 0))) for h in (5, 10, 20))}"
                         f" | {g.solver_time_s.sum():.1f} |")
        return lines
    if part == "short":
        lines += ["| variant | H | f | falls (of 72) | median error [m] | median max-joint "
                  "mean abs delta tau [N m/step] |", "|---|---|---|---|---|---|"]  # fmt: skip
        for (v, h, f), g in d.groupby(["variant", "horizon", "factor"], sort=False):
            ok = g[~g.fell]
            rate = ok.torque_rate_nm.map(max).median() if len(ok) else float("nan")
            lines.append(f"| {v} | {h} | {f} | {int(g.fell.sum())} | "
                         f"{ok.position_error_m.median():.2e} | {rate:.2f} |")
        return lines
    if part == "hard":
        lines += ["| controller | variant | runs | falls | deadline misses (runs) | mean "
                  "iterations | solver time [s] |", "|---|---|---|---|---|---|---|"]  # fmt: skip
        for (c, v), g in d.groupby(["controller", "variant"], sort=False):
            lines.append(f"| {c} | {v} | {len(g)} | {int(g.fell.sum())} | "
                         f"{int(g.deadline_misses.sum())} ({int((g.deadline_misses > 0).sum())})"
                         f" | {g.iterations_mean.mean():.2f} | {g.solver_time_s.sum():.1f} |")
        return lines
    lines += ["| task | variant | fell | error [m] | mean abs delta tau J1..J4 [N m/step] | "
              "saturated J1..J4 [% steps] | deadline misses |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        rate = " / ".join(f"{v:.2f}" for v in r["torque_rate_nm"])
        sat = " / ".join(f"{100 * v:.1f}" for v in r["torque_saturation"])
        lines.append(f"| {r['task']} | {r['variant']} | {'yes' if r['fell'] else 'no'} | "
                     f"{r['position_error_m']:.2e} | {rate} | {sat} | {r['deadline_misses']} |")
    return lines


def write_page(data: dict) -> None:
    """``README.md`` from every part recorded so far."""
    lines = ["<!-- produced by `python benchmarks/ablations/robust_ablations.py PART`, PART in "
             "hard, standard, short, paths -->",
             "# Ablations of the fast strategy", "",
             "Rows marked *report weights:* use the report's cost weights "
             "(`CostWeights.setpoint` / `tracking`), the fast strategy's default before its "
             "smooth presets (`CostWeights.smooth_setpoint` / `smooth_tracking`: a joint-"
             "acceleration cost of 1e-4 about the plan's accelerations, tilt weights 100 / "
             "100 instead of 1e3 / 1e4 on paths and PMPC's online problem); the other rows "
             "start from the smooth presets.", ""]  # fmt: skip
    if "hard" in data:
        lines += ["## Iteration budget on the hard runs of experiment 1", "",
                  "Runs of experiment 1 (default preset) where the former fast strategy (one "
                  "iteration per solve, no torque margin; full grids in `exp1_*_rti1/`) fell "
                  "and the baseline balanced; two runs in parallel, each pinned to one core.",
                  "", *_table(data["hard"], "hard"), ""]  # fmt: skip
    if "standard" in data:
        lines += ["## PMPC in the standard configuration at f = 4", "",
                  "Experiment 1's 54 PMPC setpoint runs (standard, f = 4), where the fast "
                  "strategy with the report's weights fell more often than the baseline (10 / "
                  "10 / 7 falls at H 5 / 10 / 20, `experiments/exp1_pmpc_baseline_default`); "
                  "each variant changes one thing.", "", *_table(data["standard"], "standard"),
                  ""]  # fmt: skip
    if "short" in data:
        lines += ["## The shortest look-ahead (PMPC, H 5 f 1: 10 ms)", "",
                  "Experiment 1's 72 PMPC setpoint runs at H 5, f 1 with the smooth presets "
                  "given explicitly. Until commit `7559148` the default kept the report's weights "
                  "below a 40 ms look-ahead (at an acceleration weight of 1e-3 the presets fell "
                  "in 50 of these 72 runs, in a grid run that was not kept); in that commit's "
                  "`experiments/exp1_pmpc_fast_default` this "
                  "cell has 0 falls, median error 1.79e-3 m, median max-joint rate 1.20 N m/step, "
                  "so the threshold was dropped.", "",
                  *_table(data["short"], "short"), ""]  # fmt: skip
    if "paths" in data:
        lines += ["## Torque smoothness on the default circle and spiral", "",
                  "Rotated configuration, PMPC, H 20, f 4, default preset.", "",
                  *_table(data["paths"], "paths"), ""]  # fmt: skip
    (OUT / "README.md").write_text("\n".join(lines))


def main(argv: list[str] | None = None) -> int:
    import pacro.control

    if not hasattr(pacro.control.MpcSettings(), "deadline_guard"):
        print("error: this ablation uses options removed from pacro after commit e69327ed; "
              "run it at that commit", file=sys.stderr)
        return 2
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("part", choices=("hard", "standard", "short", "paths"))
    parser.add_argument("--variant", action="append", help="variant names (default: all)")
    parser.add_argument("--controller", default="mpc,pmpc")
    args = parser.parse_args(argv)
    variants = {"hard": HARD_VARIANTS, "standard": STANDARD_VARIANTS,
                "short": SHORT_VARIANTS, "paths": PATH_VARIANTS}[args.part]  # fmt: skip
    names = args.variant or list(variants)
    unknown = sorted(set(names) - set(variants))
    if unknown:
        print(f"unknown variant(s) {unknown}; choose from {list(variants)}", file=sys.stderr)
        return 2
    controllers = args.controller.split(",")
    if not set(controllers) <= {"mpc", "pmpc"}:
        print(f"unknown controller in {args.controller!r}; choose from mpc, pmpc",
              file=sys.stderr)
        return 2
    if args.part == "hard":
        specs = [s for c in controllers for s in hard_specs(c)]
    elif args.part == "standard":
        specs = standard_specs()
    elif args.part == "short":
        specs = short_specs()
    else:
        specs = path_specs()
    jobs = [{"spec": s, "name": n, "variant": variants[n]} for n in names for s in specs]
    for i, job in enumerate(jobs):
        job["core"] = i % 2
    with ProcessPoolExecutor(2, max_tasks_per_child=1) as pool:
        rows = list(pool.map(_run, jobs))
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "ablations.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    kept = [r for r in data.get(args.part, []) if r["variant"] not in names]
    data[args.part] = kept + rows
    path.write_text(json.dumps(data, indent=1))
    write_page(data)
    print("\n".join(_table(rows, args.part)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
