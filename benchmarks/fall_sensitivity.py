"""Which falls of experiment 1 survive an imperceptible change: joint readings off by ~1e-6 rad.

Run: python benchmarks/fall_sensitivity.py [NOISE_RAD [SEEDS]]   (default 1e-6 rad, 3 seeds)

Plain MPC, the cells of experiment 1 where the baseline falls (standard and human-like,
H 10 and 20, f = 4; 18 setpoints each), both strategies: every run once with the exact state
(the committed grid's runs) and once per seed with Gaussian noise of NOISE_RAD (std) on every
joint position the controller reads, a thousandth of a WAM encoder step. If a fall appears or
goes with such noise, which of two strategies "falls where the other balances" in that run is
decided by rounding, not by the controller. Records whether each run fell; solve times do not
matter here (the deadline budget is a fixed cap, not the clock), so two runs go at a time.
"""

from __future__ import annotations

import sys
from concurrent.futures import ProcessPoolExecutor

import pandas as pd
from _record import record

from pacro.control import MpcSettings, RunConfig, SensingSettings, SetpointTask, run
from pacro.experiments import REPORT_SETPOINTS

CELLS = [(c, h) for c in ("standard", "human-like") for h in (10, 20)]
FACTOR = 4


def _run(job: tuple) -> dict:
    strategy, configuration, horizon, (direction, distance, orientation), noise, seed = job
    sensing = SensingSettings(joint_noise=noise, seed=seed) if seed else SensingSettings()
    mpc = MpcSettings(horizon=horizon, factor=FACTOR, strategy=strategy)
    config = RunConfig(configuration=configuration, controller="mpc", sensing=sensing, mpc=mpc)
    result = run(SetpointTask(direction, distance, orientation), config)
    return {"strategy": strategy, "configuration": configuration, "horizon": horizon,
            "task": f"({direction}, {distance:g}, {orientation:+d})", "seed": seed,
            "fell": bool(result.fell)}  # fmt: skip


def _marks(group: pd.DataFrame) -> str:
    """Fell (F) or balanced (.) per seed, exact state first."""
    return "".join("F" if f else "." for f in group.sort_values("seed")["fell"])


def page(rows: list[dict], noise: float, seeds: int) -> str:
    """The Markdown page of the runs' outcomes."""
    df = pd.DataFrame(rows)
    keys = ["configuration", "horizon", "task"]
    marks = df.groupby(["strategy", *keys]).apply(_marks, include_groups=False).unstack(0)
    exact = marks.map(lambda m: m[0] == "F")
    some = marks.map(lambda m: "F" in m)
    flips = marks.map(lambda m: "F" in m and "." in m)
    lines = ["| strategy | runs | fall, exact state | fall with some seed | fall with every "
             "seed | outcome changes with the noise | falls in the seeded runs |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for s in ("fast", "baseline"):
        every = marks[s].map(lambda m: "." not in m)
        seeded = int(marks[s].map(lambda m: m[1:].count("F")).sum())
        lines.append(f"| {s} | {len(marks)} | {int(exact[s].sum())} | {int(some[s].sum())} | "
                     f"{int(every.sum())} | {int(flips[s].sum())} | {seeded} of "
                     f"{len(marks) * seeds} |")  # fmt: skip
    only_fast = exact["fast"] & ~exact["baseline"]
    robust_only_fast = marks["fast"].map(lambda m: "." not in m) & ~some["baseline"]
    lines += ["", "Runs where either strategy falls with some seed (F fell, . balanced; exact "
              f"state first, then seeds 1..{seeds}):", "",
              "| configuration | H | setpoint | fast | baseline |", "|---|---|---|---|---|"]
    for (c, h, t), row in marks[some["fast"] | some["baseline"]].iterrows():
        lines.append(f"| {c} | {h} | {t} | `{row['fast']}` | `{row['baseline']}` |")
    cells = ", ".join(f"{c} H {h}" for c, h in CELLS)
    return (f"Plain MPC, f = {FACTOR}, the report's 18 setpoints in the cells {cells}; "
            f"each run with the exact state and with Gaussian noise of {noise:g} rad (std) on "
            f"every joint position read, seeds 1..{seeds}.\n\n" + "\n".join(lines) + "\n\n"
            f"With the exact state fast falls where the baseline balances in "
            f"{int(only_fast.sum())} run(s); with every seed while the baseline balances with "
            f"every seed in {int(robust_only_fast.sum())}.")  # fmt: skip


def main() -> None:
    usage = "usage: fall_sensitivity.py [NOISE_RAD [SEEDS]]"
    try:
        args = sys.argv[1:]
        if len(args) > 2:
            raise ValueError("at most two arguments")
        noise = float(args[0]) if args else 1e-6
        seeds = int(args[1]) if len(args) > 1 else 3
        if not (noise > 0 and seeds >= 1):
            raise ValueError("NOISE_RAD must be > 0 and SEEDS >= 1")
        SensingSettings(joint_noise=noise, seed=seeds)
    except ValueError as e:
        print(f"error: {e}\n{usage}", file=sys.stderr)
        raise SystemExit(2) from None
    jobs = [(s, c, h, t, noise, seed) for s in ("fast", "baseline") for c, h in CELLS
            for t in REPORT_SETPOINTS for seed in range(seeds + 1)]  # fmt: skip
    with ProcessPoolExecutor(max_workers=2, max_tasks_per_child=1) as pool:
        rows = list(pool.map(_run, jobs))
    md = page(rows, noise, seeds)
    command = "python benchmarks/fall_sensitivity.py" + ("" if not args else " " + " ".join(args))
    record("fall_sensitivity", rows, md, command)
    print(md)


if __name__ == "__main__":
    main()
