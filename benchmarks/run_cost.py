"""Where a sweep run's wall time goes beyond the solver (issue 32, item 3).

For a few judge-set runs (exact state and ``--rig lab``, MPC and PMPC), one at a time on one
core: the process a sweep forks per run (the executor's overhead, measured as the wall time of
a LocalExecutor run minus the run's own), model generation and loading, resolving, the
problem factory, the offline plan, building the controller, the closed loop split into the
online solves (the controller's own timer) and the rest of the loop (MuJoCo, sensing, the
estimator, recording), and the metrics and record. Writes ``benchmarks/results/run_cost.md``.

    python benchmarks/run_cost.py [--repeats 2]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from _record import record as write_results

from pacro.control import prepare
from pacro.control.run import build_models, resolve_run
from pacro.control.simulation import simulate
from pacro.experiments import LocalExecutor, RunSpec, execute
from pacro.experiments.rig import rig_fields
from pacro.runs.metrics import estimator_metrics, torque_metrics, tracking_errors

SPECS = {
    "PMPC headline, exact": RunSpec(controller="pmpc", direction="x", distance=0.1,
                                    orientation=-1),
    "MPC headline, exact": RunSpec(controller="mpc", direction="x", distance=0.1,
                                   orientation=-1),
    "PMPC headline, rig": RunSpec(controller="pmpc", direction="x", distance=0.1,
                                  orientation=-1, **rig_fields()),
    "MPC circle, rig": RunSpec(controller="mpc", task="circle", plane="xz", radius=0.1,
                               revolutions=4, **rig_fields()),
}  # fmt: skip


def parts(spec: RunSpec) -> dict[str, float]:
    """Seconds spent in each part of one run, in this process."""
    task, config = spec.build_task(), spec.run_config()
    t0 = time.perf_counter()
    build_models(config)
    t1 = time.perf_counter()
    resolve_run(task, config)
    t2 = time.perf_counter()
    p = prepare(task, config)  # models again, resolve, factory, plan, controller (the run's)
    t3 = time.perf_counter()
    steps = p.target.t.size - 1
    rec = simulate(p.mj_model, p.controller, p.q0, p.target.p, steps, p.config.fall_angle_deg,
                   p.config.plant, p.config.sensing, p.config.disturbances, p.pin_model)
    t4 = time.perf_counter()
    solves = sum(p.controller.stats.times)
    plan = p.plan.solve_time if p.plan is not None else 0.0
    estimator = sum(rec.estimator_times)
    # the figures run() computes after the loop
    tracking_errors(rec.tip, rec.tip_target, rec.angle_deg, task.kind)
    tracking_errors(rec.tip, rec.tip_target, rec.angle_deg, "path")
    torque_metrics(rec.tau, np.asarray(p.params.torque_limits))
    estimator_metrics(rec.q, rec.v, rec.estimate, rec.estimator_times, p.pin_model)
    t5 = time.perf_counter()
    return {"models": t1 - t0, "resolve": t2 - t1,
            "factory and controller": (t3 - t2) - plan - (t1 - t0) - (t2 - t1),
            "offline plan": plan, "online solves": solves, "estimator": estimator,
            "rest of the loop": (t4 - t3) - solves - estimator, "metrics": t5 - t4,
            "whole run": t5 - t2}  # fmt: skip


def executor_overhead(spec: RunSpec) -> float:
    """Wall time of one run through the sweep's executor minus the run's own wall time [s]."""
    start = time.perf_counter()
    [(_, rec)] = list(LocalExecutor(1).map(execute, [spec]))
    return time.perf_counter() - start - float(rec["wall_time_s"])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    rows = []
    for name, spec in SPECS.items():
        samples = [parts(spec) for _ in range(args.repeats)]
        row = {"run": name, **{k: statistics.median(s[k] for s in samples) for k in samples[0]},
               "executor": statistics.median(executor_overhead(spec)
                                             for _ in range(args.repeats))}  # fmt: skip
        rows.append(row)
        print(row, flush=True)
    keys = [k for k in rows[0] if k != "run"]
    lines = ["| run | " + " | ".join(f"{k} [s]" for k in keys) + " |",
             "|---|" + "---|" * len(keys)]
    lines += ["| " + r["run"] + " | " + " | ".join(f"{r[k]:.3f}" for k in keys) + " |"
              for r in rows]  # fmt: skip
    note = (f"Medians of {args.repeats} repeats, one run at a time. `factory and controller`: "
            "the problem "
            "factory, the tip target and building the controller; `rest of the loop`: MuJoCo, "
            "the sensors, recording and the controller's work between solves; `executor`: the "
            "sweep's process per run (forkserver), beyond the run itself.")  # fmt: skip
    write_results("run_cost", rows, note + "\n\n" + "\n".join(lines),
                  "python benchmarks/run_cost.py " + " ".join(sys.argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
