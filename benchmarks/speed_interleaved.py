"""Fast against baseline, timed side by side: A, B, A, B ... on one core, median of repeats.

Run: python benchmarks/speed_interleaved.py [--repeats 3] [--core N] [--cases a,b,...]
         [--duration S]

Each repeat runs every case's fast run, then its baseline run, in this process pinned to one
core (default: the last), so both strategies of a case meet the same host within seconds; the
table gives, per case and strategy, the median over the repeats of the total online solver
time, the median solve, the deadline misses per 10^4 solves and the host probe, and the ratio
baseline / fast of the medians together with the range of the per-repeat ratios. The runs are
deterministic: their errors are identical across repeats (checked), only the times vary.

This is the protocol for every timing ratio pacro states; ``pacro benchmark speed`` (two runs
at a time by default) is kept for the full H x f table and gives ratios that depend on what
shares the machine. Writes ``benchmarks/results/speed_interleaved.{json,md}``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys

from _record import record

from pacro.experiments import execute
from pacro.experiments.rates import per_10k
from pacro.experiments.speed import TASKS, SpeedCase

CASES = ("pmpc-setpoint:20:4", "mpc-setpoint:20:4", "pmpc-setpoint:10:2", "pmpc-circle:20:4")
"""task:H:f of the default table (the headline runs and a shorter, faster-rate one)."""


def _case(text: str) -> tuple[str, int, int]:
    task, h, f = text.split(":")
    if task not in TASKS:
        raise SystemExit(f"unknown task {task!r}; choose from {', '.join(TASKS)}")
    return task, int(h), int(f)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--core", type=int, default=max(os.sched_getaffinity(0)))
    parser.add_argument("--cases", default=",".join(CASES), help="task:H:f,... (TASKS keys)")
    parser.add_argument("--duration", type=float, default=6.0, help="Simulated time [s].")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        raise SystemExit("--repeats must be >= 1")
    cases = [_case(c) for c in args.cases.split(",")]
    os.sched_setaffinity(0, {args.core})
    runs: dict[tuple, list[dict]] = {}
    for _ in range(args.repeats):
        for task, h, f in cases:
            for strategy in ("fast", "baseline"):  # A then B, every repeat
                rec = execute(SpeedCase(task, strategy, h, f, args.duration).spec())
                if rec["status"] == "failed":
                    raise SystemExit(f"{task} {strategy} H {h} f {f} failed: {rec['error']}")
                runs.setdefault((task, h, f, strategy), []).append(rec)
    rows, lines = [], [
        f"Interleaved on core {args.core}, {args.repeats} repeats (fast, baseline, fast, ...); "
        "medians over the repeats. Ratio: baseline / fast of the median solver times "
        "[range of the per-repeat ratios].", "",
        "| task | H | f | strategy | solver time [s] | median solve [ms] | misses per 10^4 "
        "solves | host probe [ms] | ratio | position error [m] | outcome |",
        "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for task, h, f in cases:
        fast, base = runs[(task, h, f, "fast")], runs[(task, h, f, "baseline")]
        for group in (fast, base):  # deterministic runs: one error per case and strategy
            if len({r["position_error_m"] for r in group}) != 1:
                raise SystemExit(f"{task} H {h} f {f}: errors differ across repeats")
        ratios = [b["solver_time_s"] / a["solver_time_s"] for a, b in zip(fast, base,
                                                                          strict=True)]
        ratio = (statistics.median(r["solver_time_s"] for r in base)
                 / statistics.median(r["solver_time_s"] for r in fast))  # fmt: skip
        for strategy, group in (("fast", fast), ("baseline", base)):
            row = {
                "task": task, "horizon": h, "factor": f, "strategy": strategy,
                "solver_time_s": statistics.median(r["solver_time_s"] for r in group),
                "solve_time_median_s": statistics.median(r["solve_time_median_s"]
                                                         for r in group),
                "misses_per_1e4": statistics.median(per_10k(r["deadline_misses"], r["solves"])
                                                    for r in group),
                "host_probe_ms": statistics.median(r["host_probe_ms"] for r in group),
                "position_error_m": group[0]["position_error_m"],
                "outcome": group[0]["outcome"],
                "solver_times_s": [r["solver_time_s"] for r in group],
                "ratio": ratio if strategy == "fast" else None,
                "ratio_range": [min(ratios), max(ratios)] if strategy == "fast" else None,
            }  # fmt: skip
            rows.append(row)
            rtext = (f"{ratio:.1f}x [{min(ratios):.1f}, {max(ratios):.1f}]"
                     if strategy == "fast" else "")  # fmt: skip
            lines.append(f"| {task} | {h} | {f} | {strategy} | {row['solver_time_s']:.3f} | "
                         f"{1e3 * row['solve_time_median_s']:.2f} | "
                         f"{row['misses_per_1e4']:.0f} | {row['host_probe_ms']:.3f} | {rtext} "
                         f"| {row['position_error_m']:.3e} | {row['outcome']} |")  # fmt: skip
    command = "python benchmarks/speed_interleaved.py " + " ".join(argv or sys.argv[1:])
    record("speed_interleaved", rows, "\n".join(lines), command.strip())
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
