"""Balance against real time on one run: the fast strategy with iteration caps 1..20.

Run: python benchmarks/ablations/cap_scan.py
[CONFIGURATION CONTROLLER H F DIRECTION DISTANCE ORIENTATION]
Default: the one run of experiment 1's MPC grid where the fast strategy falls and the baseline
balances (standard, plain MPC, H 10, f = 4, setpoint (y, 0.15, -1)). Each cap runs the whole
task (deadline budget replaced by the cap; everything else the default fast strategy) in its
own process pinned to the last core, one at a time, and records whether the pendulum fell,
the deadline misses (solves slower than f x 2 ms) and the slowest solve. Also runs the default
(the deadline budget's cap) and the same run with the baseline strategy.
"""

from __future__ import annotations

import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benchmarks/_record.py
from _record import record  # noqa: E402

from pacro.control import MpcSettings, RunConfig, SetpointTask, run
from pacro.control.strategy import MAX_FAST_ITERATIONS
from pacro.exceptions import PacroError

DEFAULT = ("standard", "mpc", 10, 4, "y", 0.15, -1)


def _run(job: tuple) -> dict:
    cores = sorted(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cores[-1]})
    (configuration, controller, horizon, factor, direction, distance, orientation), variant = job
    if variant == "baseline":
        mpc = MpcSettings(horizon=horizon, factor=factor, strategy="baseline")
    elif variant == "budget":
        mpc = MpcSettings(horizon=horizon, factor=factor)
    else:
        mpc = MpcSettings(horizon=horizon, factor=factor, max_iterations=int(variant))
    result = run(SetpointTask(direction, distance, orientation),
                 RunConfig(configuration=configuration, controller=controller, mpc=mpc))
    m = result.metrics
    return {"variant": variant, "cap": result.settings.mpc.iterations, "fell": bool(result.fell),
            "fall_time_s": float(result.record.t[-1]) if result.fell else None,
            "position_error_m": float(m.position_error_m),
            "iterations_mean": float(m.iterations_mean), "deadline_misses": int(m.deadline_misses),
            "solves": int(m.solves), "solve_time_max_s": float(m.solve_time_max_s)}  # fmt: skip


def main() -> None:
    args = sys.argv[1:]
    usage = "usage: cap_scan.py [CONFIGURATION CONTROLLER H F DIRECTION DISTANCE ORIENTATION]"
    try:
        if args and len(args) != 7:
            raise ValueError("seven arguments or none")
        case = DEFAULT if not args else (args[0], args[1], int(args[2]), int(args[3]),
                                         args[4], float(args[5]), int(args[6]))  # fmt: skip
        # Bad names and values fail here, before any run starts.
        configuration, controller, horizon, factor, direction, distance, orientation = case
        SetpointTask(direction, distance, orientation)
        RunConfig(configuration=configuration, controller=controller,
                  mpc=MpcSettings(horizon=horizon, factor=factor))  # fmt: skip
    except (ValueError, PacroError) as e:
        print(f"error: {e}\n{usage}", file=sys.stderr)
        raise SystemExit(2) from None
    variants = ["budget", "baseline", *(str(n) for n in range(1, MAX_FAST_ITERATIONS + 1))]
    with ProcessPoolExecutor(max_workers=1, max_tasks_per_child=1) as pool:
        rows = list(pool.map(_run, [(case, v) for v in variants]))
    lines = ["| variant | iteration cap | fell (at) | position error [m] | mean iterations | "
             "deadline misses | slowest solve [ms] |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        fell = f"yes ({r['fall_time_s']:.3f} s)" if r["fell"] else "no"
        lines.append(f"| {r['variant']} | {r['cap']} | {fell} | {r['position_error_m']:.3e} | "
                     f"{r['iterations_mean']:.2f} | {r['deadline_misses']} / {r['solves']} | "
                     f"{r['solve_time_max_s'] * 1e3:.2f} |")  # fmt: skip
    md = (f"{controller.upper()}, {configuration}, H {horizon}, f = {factor} (deadline "
          f"{factor * 2} ms), setpoint ({direction}, {distance:g}, {orientation:+d}); "
          "`budget` is the default fast strategy, numbered rows cap its iterations instead, "
          "`baseline` is the report's way. One run at a time on the last core. Falls and "
          "errors are deterministic; solve times and misses depend on the machine's load "
          "(the `budget` row and the row of its cap run the same settings).\n\n"
          + "\n".join(lines))  # fmt: skip
    command = "python benchmarks/ablations/cap_scan.py" + ("" if not args else " " + " ".join(args))
    record("cap_scan", rows, md, command)
    print(md)


if __name__ == "__main__":
    main()
