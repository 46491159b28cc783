"""What each Python-derived Crocoddyl model costs on the MPC hot path.

Run: taskset -c 0 python benchmarks/node_costs.py
Times calc and calcDiff of one node (rotated WAM, all MPC costs) and one BoxFDDP iteration of the
H = 20 problem, for the 4-input selection actuation (Python) vs full actuation (native) and for
the joint-limit barrier as the relaxed log barrier (Python) vs Crocoddyl's quadratic barrier.
"""

from __future__ import annotations

import time

import crocoddyl
import numpy as np
from _record import record

from pacro.control import CostWeights, ProblemFactory, ProblemSettings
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
    record("node_costs", rows, "\n".join(lines), "taskset -c 0 python benchmarks/node_costs.py")


if __name__ == "__main__":
    main()
