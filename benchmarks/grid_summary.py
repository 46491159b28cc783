"""One line per committed sweep: runs, outcomes, deadline misses, solver and wall time, version.

Run: python benchmarks/grid_summary.py [ROOT]   (default: benchmarks/results/experiments)

Per folder: runs; exact state or replicas (K and the joint noise); falls, crashes, missed and
failed runs (``pacro.runs.outcome``); deadline misses per 10^4 solves; total online solver
time and total wall time of the runs [s]; the sweep invocations' wall time [s]; the median host
probe [ms]; the code fingerprint(s) of the records. Writes ``benchmarks/results/grid_summary``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd
from _record import RESULTS, record

from pacro.experiments import ResultStore
from pacro.experiments.outcomes import outcomes
from pacro.experiments.rates import per_10k

ROOT = RESULTS / "experiments"


def summary(folder: Path) -> dict:
    """The line of one sweep folder."""
    frame = ResultStore(folder).load()
    o = outcomes(frame)
    noise = sorted(set(frame["joint_noise"]))
    seeds = frame["noise_seed"].nunique()
    log = folder / "sweeps.jsonl"
    invocations = [json.loads(line) for line in log.read_text().splitlines()] if log.is_file() \
        else []  # fmt: skip
    fingerprints = sorted(frame.get("provenance.fingerprint", pd.Series(["unknown"]))
                          .fillna("unknown").unique())  # fmt: skip
    return {
        "folder": folder.name, "runs": len(frame),
        "sensing": "exact" if noise == [0.0] else f"K = {seeds} replicas, {max(noise):g} rad",
        "balanced": int((o == "balanced").sum()), "fell": int((o == "fell").sum()),
        "crashed": int((o == "crashed").sum()), "missed": int((o == "missed").sum()),
        "failed": int((o == "failed").sum()),
        "misses_per_1e4": per_10k(frame["deadline_misses"].sum(), frame["solves"].sum()),
        "solver_time_s": float(frame["solver_time_s"].sum()),
        "run_wall_time_s": float(frame["wall_time_s"].sum()),
        "sweep_wall_time_s": float(sum(i["wall_time_s"] for i in invocations)),
        "host_probe_ms": float(pd.to_numeric(frame["host_probe_ms"], errors="coerce").median()),
        "fingerprints": fingerprints,
    }  # fmt: skip


def main(argv: list[str]) -> int:
    root = Path(argv[0]) if argv else ROOT
    folders = [f for f in sorted(root.iterdir()) if (f / "records").is_dir()]
    if not folders:
        raise SystemExit(f"{root}: no sweep folders")
    rows = [summary(f) for f in folders]
    lines = ["| folder | runs | sensing | balanced | fell | crashed | missed | failed | misses "
             "per 10^4 solves | solver time [s] | run wall time [s] | sweep wall time [s] | "
             "host probe [ms] | code fingerprint |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        lines.append(f"| {r['folder']} | {r['runs']} | {r['sensing']} | {r['balanced']} | "
                     f"{r['fell']} | {r['crashed']} | {r['missed']} | {r['failed']} | "
                     f"{r['misses_per_1e4']:.3g} | {r['solver_time_s']:.0f} | "
                     f"{r['run_wall_time_s']:.0f} | {r['sweep_wall_time_s']:.0f} | "
                     f"{r['host_probe_ms']:.3f} | {', '.join(r['fingerprints'])} |")  # fmt: skip
    text = "\n".join(lines)
    command = "python benchmarks/grid_summary.py" + (f" {argv[0]}" if argv else "")
    record("grid_summary", rows, text, command)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
