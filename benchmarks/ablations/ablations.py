"""Measure the design choices of pacro's control layer on the headline task.

Run: taskset -c 0 python benchmarks/ablations/ablations.py
(a) actuation: hinge inputs penalised (native, the default) vs a 4-input selection (Python) vs full
    actuation with zero hinge bounds (the report's), all with the fast strategy;
(b) preplanning grid: 3000 nodes of 2 ms (the report's) vs 750 nodes of 8 ms;
(c) joint-limit barrier on the MPC hot path: relaxed log barrier (Python) vs native quadratic;
(d) PMPC on the circle with and without the terminal pull to the preplanned state.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benchmarks/_record.py
from _record import record  # noqa: E402

from pacro.control import (
    CircleTask,
    CostWeights,
    MpcSettings,
    PreplanSettings,
    ProblemSettings,
    RunConfig,
    SetpointTask,
    run,
)

TASK = SetpointTask("x", 0.1, -1)


def _row(label: str, result) -> dict:
    m = result.metrics
    return {
        "variant": label,
        "position_error_m": m.position_error_m,
        "angle_error_deg": m.angle_error_deg,
        "solver_time_s": m.solver_time_s,
        "solve_time_median_s": m.solve_time_median_s,
        "iterations_mean": m.iterations_mean,
        "preplan_time_s": result.preplan_time_s,
        "fell": result.fell,
    }


def main() -> None:
    rows = []
    pmpc_weights = CostWeights.smooth_tracking()  # the fast strategy's, as in a default run
    for controller, weights in (("pmpc", pmpc_weights), ("mpc", CostWeights.setpoint())):
        for actuation in ("penalized", "selection", "full"):
            mpc = MpcSettings(problem=ProblemSettings(actuation=actuation, weights=weights))
            result = run(TASK, RunConfig(controller=controller, mpc=mpc))
            rows.append(_row(f"(a) {controller}, actuation={actuation}", result))
            print(rows[-1], flush=True)
    for node_dt in (0.002, 0.008):
        pre = PreplanSettings(node_dt=node_dt)
        result = run(TASK, RunConfig(preplan=pre))
        row = _row(f"(b) pmpc, preplan node dt={node_dt}", result)
        n = result.record.t.size
        err = result.preplan.tip.p[:n] - result.record.tip_target
        row["preplan_position_error_m"] = float(abs(err[-300:]).max())
        rows.append(row)
        print(rows[-1], flush=True)
    for barrier in ("log", "quadratic"):
        mpc = MpcSettings(
            problem=ProblemSettings(joint_barrier=barrier, weights=CostWeights.setpoint())
        )
        result = run(TASK, RunConfig(controller="mpc", mpc=mpc))
        rows.append(_row(f"(c) mpc, joint barrier={barrier}", result))
        print(rows[-1], flush=True)
    for plan_weight in (100.0, 0.0):
        weights = replace(pmpc_weights, terminal_plan=plan_weight)
        result = run(CircleTask(), RunConfig(weights=weights))
        rows.append(_row(f"(d) pmpc circle, terminal_plan={plan_weight:g}", result))
        print(rows[-1], flush=True)
    keys = [
        "variant",
        "position_error_m",
        "angle_error_deg",
        "solver_time_s",
        "solve_time_median_s",
        "iterations_mean",
        "preplan_time_s",
        "fell",
    ]
    lines = ["| " + " | ".join(keys) + " |", "|---" * len(keys) + "|"]
    for r in rows:
        lines.append(
            "| "
            + " | ".join(f"{r[k]:.3e}" if isinstance(r[k], float) else str(r[k]) for k in keys)
            + " |"
        )
    md = (
        "Headline task (rotated, (x, 0.1, -1), f = 4, H = 20, fast strategy; (d): the circle), "
        "one variable changed at a time. Errors over the last 0.6 s (setpoint) or the whole "
        "run (circle).\n\n" + "\n".join(lines)
    )
    record("ablations", rows, md, "taskset -c 0 python benchmarks/ablations/ablations.py")


if __name__ == "__main__":
    main()
