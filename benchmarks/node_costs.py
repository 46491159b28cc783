"""What each Python-derived Crocoddyl model costs on the MPC hot path; where a solve's time goes.

Run: taskset -c 1 python benchmarks/node_costs.py
Times calc and calcDiff of one node (rotated WAM, all MPC costs) and one BoxFDDP iteration of the
H = 20 problem, for the 4-input selection actuation (Python) vs full actuation (native) and for
the joint-limit barrier as the relaxed log barrier (Python) vs Crocoddyl's quadratic barrier.

Then the headline run (PMPC, H 20, f = 4, fast) in closed loop: per solve, the median of the
whole online solve, of Crocoddyl's ``solve`` call and of the Python reference updates; and, on
solves captured from that run and repeated, ``solve`` capped at one iteration against the
strategy's cap: a warm-started solve that converges in one iteration still computes the
derivatives and the backward pass a second time at the new iterate (FDDP tests convergence
there, and the feedback gains come from that pass), which is most of its time.
"""

from __future__ import annotations

import math
import time

import crocoddyl
import numpy as np
from _record import record

from pacro.control import (
    CostWeights,
    ProblemFactory,
    ProblemSettings,
    RunConfig,
    SetpointTask,
    prepare,
    simulate,
)
from pacro.models import get_configuration, load_pinocchio, preset_params


def _per_call(fn, n: int) -> float:
    for _ in range(min(n, 50)):
        fn()
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - start) / n


def main() -> None:
    params = preset_params("default", "rotated")
    model = load_pinocchio(params)
    x0 = np.concatenate([get_configuration("rotated").q, np.zeros(6)])
    rows = []
    for actuation in ("penalized", "selection", "full"):
        for barrier in ("quadratic", "log"):
            settings = ProblemSettings(
                actuation=actuation, joint_barrier=barrier, weights=CostWeights.tracking()
            )
            factory = ProblemFactory(model, x0, np.array(params.torque_limits), settings)
            problem, handles = factory.build(20, 0.008, with_angle_barrier=True)
            tip = factory.tip_position(x0) + np.array([-0.02, 0.0, 0.0])
            for residual in handles.tip:
                residual.reference = tip
            node = problem.runningModels[0]
            data = node.createData()
            u = factory.u_ref
            calc = _per_call(lambda n=node, d=data, u=u: n.calc(d, x0, u), 5000)
            diff = _per_call(lambda n=node, d=data, u=u: n.calcDiff(d, x0, u), 5000)
            solver = crocoddyl.SolverBoxFDDP(problem)
            solver.solve([x0] * 21, [u] * 20, 50)
            xs, us = solver.xs, solver.us
            iteration = _per_call(lambda s=solver, xs=xs, us=us: s.solve(xs, us, 1, False), 300)
            rows.append(
                {
                    "actuation": actuation,
                    "joint_barrier": barrier,
                    "node_calc_s": calc,
                    "node_calcdiff_s": diff,
                    "solve_1_iteration_s": iteration,
                }
            )
            print(rows[-1], flush=True)
    lines = [
        "| actuation | joint barrier | node calc [us] | node calcDiff [us] | "
        "one warm-started iteration, H=20 [ms] |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['actuation']} | {r['joint_barrier']} | {1e6 * r['node_calc_s']:.1f} "
            f"| {1e6 * r['node_calcdiff_s']:.1f} | {1e3 * r['solve_1_iteration_s']:.3f} |"
        )
    from pacro.experiments import host_probe_ms

    probe = host_probe_ms()
    loop = closed_loop_breakdown()
    rows.append(loop)
    lines += [
        "",
        f"Host probe (`pacro.experiments.host_probe_ms`, the sweeps' records carry it): "
        f"{probe:.3f} ms; compare figures only with pages of the same probe.",
        "",
        "Headline run (PMPC, H 20, f = 4, fast strategy), closed loop, per online solve "
        f"({loop['solves']} solves, {loop['iterations_mean']:.3f} iterations on average):",
        "",
        "| what | median [ms] |",
        "|---|---|",
        f"| whole online solve (references, warm start, solve, reading the solution) | "
        f"{1e3 * loop['solve_total_s']:.3f} |",
        f"| Crocoddyl's `solve` call | {1e3 * loop['crocoddyl_solve_s']:.3f} |",
        f"| Python reference updates (tip, angle bounds, accelerations, terminal) | "
        f"{1e3 * loop['references_s']:.3f} |",
        f"| the rest (warm start, solution read once, gains, nominal states) | "
        f"{1e3 * loop['rest_s']:.3f} |",
        f"| captured solves repeated: `solve` with the strategy's cap ({loop['cap']}) | "
        f"{1e3 * loop['capped_solve_s']:.3f} |",
        f"| the same solves with a cap of one iteration (same torque, other gains) | "
        f"{1e3 * loop['one_iteration_solve_s']:.3f} |",
    ]
    record("node_costs", rows, "\n".join(lines), "taskset -c 1 python benchmarks/node_costs.py")


def closed_loop_breakdown() -> dict:
    """Time the parts of the headline run's online solves."""
    p = prepare(SetpointTask(), RunConfig())
    c, s = p.controller, p.config
    solve_times, ref_times, captured = [], [], []
    solver, set_refs, solve_once = c.solver, c._set_references, c._solve

    class Timed:  # wraps the solver so that only its solve call is timed
        def __getattr__(self, name):
            return getattr(solver, name)

        def solve(self, *args):
            start = time.perf_counter()
            done = solver.solve(*args)
            solve_times.append(time.perf_counter() - start)
            return done

    def refs(step):
        start = time.perf_counter()
        set_refs(step)
        ref_times.append(time.perf_counter() - start)

    def capture(x, step, iterations, warm):
        if warm and len(captured) < 20 and step % 120 == 0:
            captured.append((x.copy(), step, list(c._xs), list(c._us), c._reg))
        return solve_once(x, step, iterations, warm)

    c.solver, c._set_references, c._solve = Timed(), refs, capture
    simulate(p.mj_model, c, p.q0, p.target.p, 3000, s.fall_angle_deg, s.plant, s.sensing,
             s.disturbances)  # fmt: skip
    c.solver, c._set_references = solver, set_refs
    total = np.asarray(c.stats.times)
    online_solve, online_refs = np.asarray(solve_times[1:]), np.asarray(ref_times[1:])
    cap = s.mpc.solver.max_iterations
    repeated = {cap: [], 1: []}
    for x, step, xs, us, reg in captured:
        for iterations in (cap, 1):
            for _ in range(20):
                set_refs(step)
                c.problem.x0 = x
                warm_xs, warm_us = [x] + xs[2:] + [xs[-1]], us[1:] + [us[-1]]
                start = time.perf_counter()
                solver.solve(warm_xs, warm_us, iterations, False, reg if reg else math.nan)
                repeated[iterations].append(time.perf_counter() - start)
    return {"case": "headline closed loop", "solves": int(total.size),
            "iterations_mean": float(np.mean(c.stats.iterations)), "cap": cap,
            "solve_total_s": float(np.median(total)),
            "crocoddyl_solve_s": float(np.median(online_solve)),
            "references_s": float(np.median(online_refs)),
            "rest_s": float(np.median(total - online_solve - online_refs)),
            "capped_solve_s": float(np.median(repeated[cap])),
            "one_iteration_solve_s": float(np.median(repeated[1]))}


if __name__ == "__main__":
    main()
