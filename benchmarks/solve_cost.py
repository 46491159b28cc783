"""Fit the solve-time model behind the fast strategy's deadline budget (pacro.control.SolveCost).

Run: python benchmarks/solve_cost.py
Runs experiment-1 setpoints whose solves take 1 to MAX_FAST_ITERATIONS (20) iterations
(deadline budget off), each in its own process pinned to the last core (the other cores keep
the OS and this script), and records every online solve's time and iteration count. Per
(horizon, iterations) group with 5 or more solves it takes the 99th percentile, then fits the
smallest linear model
``fixed + H * first_per_node + (n - 1) * (iteration + H * iteration_per_node)`` that lies on or
above every group (a linear programme), and prints it as the SolveCost to use.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from _record import record
from scipy.optimize import linprog

from pacro.control import MpcSettings, RunConfig, SetpointTask, SolveCost, resolve
from pacro.control.run import prepare
from pacro.control.simulation import simulate
from pacro.control.strategy import MAX_FAST_ITERATIONS

# (configuration, controller, horizon, factor, setpoint): runs with many multi-iteration solves.
CASES = [
    ("human-like", "pmpc", 5, 1, ("x", 0.15, 1)),
    ("standard", "mpc", 5, 4, ("x", 0.1, 1)),
    ("human-like", "mpc", 10, 1, ("y", 0.15, 1)),
    ("human-like", "pmpc", 10, 2, ("y", 0.15, 1)),
    ("human-like", "mpc", 20, 2, ("x", 0.05, 1)),
    ("standard", "pmpc", 20, 4, ("x", 0.15, 1)),
]
MIN_SAMPLES = 5


def _solves(case: tuple) -> tuple[np.ndarray, np.ndarray]:
    cores = sorted(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cores[-1]})
    configuration, controller, horizon, factor, setpoint = case
    mpc = MpcSettings(horizon=horizon, factor=factor, deadline_budget=False)
    p = prepare(SetpointTask(*setpoint), RunConfig(configuration=configuration,
                                                   controller=controller, mpc=mpc))  # fmt: skip
    steps = p.target.t.size - 1
    simulate(p.mj_model, p.controller, p.q0, p.target.p, steps, p.config.fall_angle_deg,
             p.config.plant, p.config.sensing, p.config.disturbances)  # fmt: skip
    return np.asarray(p.controller.stats.times), np.asarray(p.controller.stats.iterations)


def main() -> None:
    groups = []  # (horizon, iterations, solves, p99 [s], max [s])
    with ProcessPoolExecutor(max_workers=1, max_tasks_per_child=1) as pool:
        for case, (times, iters) in zip(CASES, pool.map(_solves, CASES), strict=True):
            for n in np.unique(iters):
                t = times[iters == n]
                if t.size >= MIN_SAMPLES:
                    groups.append((case[2], int(n), int(t.size), float(np.percentile(t, 99)),
                                   float(t.max())))  # fmt: skip
    h = np.array([g[0] for g in groups], dtype=float)
    n = np.array([g[1] for g in groups], dtype=float)
    y = np.array([g[3] for g in groups])
    a = np.column_stack([np.ones_like(h), h, n - 1, (n - 1) * h])
    # Smallest total prediction with every prediction >= its group's p99 and coefficients >= 0.
    fit = linprog(a.sum(axis=0), A_ub=-a, b_ub=-y, bounds=[(0, None)] * 4, method="highs")
    cost = SolveCost(*(float(round(c, 7)) for c in fit.x))
    rows = [{"horizon": g[0], "iterations": g[1], "solves": g[2], "p99_s": g[3], "max_s": g[4],
             "model_s": cost.time(g[0], g[1])} for g in groups]  # fmt: skip
    lines = ["| H | iterations | solves | p99 [ms] | max [ms] | model [ms] |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['horizon']} | {r['iterations']} | {r['solves']} | "
                     f"{r['p99_s'] * 1e3:.3f} | {r['max_s'] * 1e3:.3f} | "
                     f"{r['model_s'] * 1e3:.3f} |")
    default = SolveCost()
    budgets = ["| H | f = 1 | f = 2 | f = 4 |", "|---|---|---|---|"]
    for horizon in (5, 10, 20):
        caps = [resolve(MpcSettings(horizon=horizon, factor=f, solve_cost=cost), "mpc",
                        "setpoint").mpc.iterations for f in (1, 2, 4)]  # fmt: skip
        budgets.append(f"| {horizon} | " + " | ".join(str(c) for c in caps) + " |")
    md = (f"Fitted: `{cost}`\n\nIn pacro (`SolveCost()`): `{default}`\n\n"
          "Per (horizon, iterations) group of online solves (deadline budget off, pinned to "
          "the last core), the 99th percentile, the maximum and the fitted model:\n\n"
          + "\n".join(lines) + "\n\nIteration budgets with the fitted model (deadline share "
          f"{MpcSettings().deadline_share:g}, cap {MAX_FAST_ITERATIONS}):"
          "\n\n" + "\n".join(budgets))  # fmt: skip
    record("solve_cost", [{"fit": list(fit.x)}, *rows], md, "python benchmarks/solve_cost.py")
    print(md)


if __name__ == "__main__":
    main()
