"""Wall time of experiment 1 (648 MPC runs, fast strategy) on 1 and 2 local workers and on a
2-worker Dask LocalCluster (issue 8; goal: 2 workers >= 1.8x faster than 1, <= 10 min).

Run: python benchmarks/sweep_scaling.py [--subset N]   (N: every (648/N)-th run of the grid)
Each configuration sweeps into a fresh temporary folder; nothing else may load the machine.
"""

from __future__ import annotations

import argparse
import tempfile
import time

from _record import record

from pacro.experiments import (
    DaskExecutor,
    LocalExecutor,
    ResultStore,
    plan_sweep,
    run_sweep,
    setpoint_grid,
)


def _timed(specs, executor) -> tuple[float, dict]:
    with tempfile.TemporaryDirectory() as tmp:
        store = ResultStore(tmp)
        plan = plan_sweep(specs, store)
        start = time.perf_counter()
        counts = {"ok": 0, "fell": 0, "failed": 0}
        for rec in run_sweep(plan, store, executor):
            counts[rec["status"]] += 1
        return time.perf_counter() - start, counts


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--subset", type=int, default=None)
    args = parser.parse_args()
    grid = setpoint_grid()
    specs = grid[:: max(1, len(grid) // args.subset)][: args.subset] if args.subset else grid
    rows = []
    for name, make in (("local, 1 worker", lambda: LocalExecutor(1)),
                       ("local, 2 workers", lambda: LocalExecutor(2))):  # fmt: skip
        wall, counts = _timed(specs, make())
        rows.append({"executor": name, "runs": len(specs), "wall_time_s": wall, **counts})
        print(rows[-1], flush=True)
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:  # fmt: skip
        executor = DaskExecutor(cluster.scheduler_address)
        try:
            wall, counts = _timed(specs, executor)
        finally:
            executor.close()
    rows.append({"executor": "Dask LocalCluster, 2 workers", "runs": len(specs),
                 "wall_time_s": wall, **counts})  # fmt: skip
    print(rows[-1], flush=True)
    one = rows[0]["wall_time_s"]
    lines = ["| executor | runs | wall time [s] | speed-up vs 1 worker | ok | fell | failed |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['executor']} | {r['runs']} | {r['wall_time_s']:.1f} | "
                     f"{one / r['wall_time_s']:.2f}x | {r['ok']} | {r['fell']} | {r['failed']} |")
    subset = f" --subset {args.subset}" if args.subset else ""
    md = ("Experiment 1 grid (MPC, fast strategy, default preset), wall time per executor.\n\n"
          + "\n".join(lines))
    record("sweep_scaling", rows, md, f"python benchmarks/sweep_scaling.py{subset}")


if __name__ == "__main__":
    main()
