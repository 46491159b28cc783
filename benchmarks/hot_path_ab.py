"""The headline run's online solve time, this checkout against an earlier commit, interleaved.

Run: python benchmarks/hot_path_ab.py --before COMMIT [--repeats 5]
Checks COMMIT out into a temporary git worktree and alternates runs of the headline task (PMPC,
H 20, f = 4, fast strategy, 6 s) between it and this checkout, each in a fresh process (A, B,
A, B ...): a shared host drifts by up to 2x within minutes, so only side-by-side medians
compare. Variants of this checkout: with the cores the machine gives (up to two Crocoddyl
threads) and pinned to one core (one thread: the Python changes alone). The torques must be
bit-identical across all. Writes ``benchmarks/results/hot_path_ab.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from _record import record

ROOT = Path(__file__).resolve().parent.parent
PROBE = """
import hashlib, json, sys
import numpy as np
from pacro.control import RunConfig, SetpointTask, run
r = run(SetpointTask(), RunConfig())
m = r.metrics
print(json.dumps({"median_ms": m.solve_time_median_s * 1e3, "iterations": m.iterations_mean,
                  "error_m": m.position_error_m, "threads": r.settings.mpc.problem.threads,
                  "tau": hashlib.sha1(np.ascontiguousarray(r.record.tau).tobytes()).hexdigest()}))
"""


def _run(source: Path, pin: int | None) -> dict:
    env = {**os.environ, "PYTHONPATH": str(source)}
    cmd = [sys.executable, "-c", PROBE]
    if pin is not None:
        cmd = ["taskset", "-c", str(pin), *cmd]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, cwd="/")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="git commit to compare against")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    last = max(os.sched_getaffinity(0))
    with tempfile.TemporaryDirectory() as tmp:
        worktree = Path(tmp) / "before"
        try:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(worktree),
                            args.before], check=True, capture_output=True, text=True)
        except subprocess.CalledProcessError as e:
            print(f"error: cannot check out {args.before!r}: {e.stderr.strip()}", file=sys.stderr)
            return 2
        try:
            variants = {f"{args.before} (1 thread)": (worktree, None),
                        "this checkout": (ROOT, None),
                        "this checkout, pinned to one core": (ROOT, last)}
            rows = {name: [] for name in variants}
            for rep in range(args.repeats):
                for name, (source, pin) in variants.items():
                    rows[name].append(_run(source, pin))
                    print(rep, name, rows[name][-1], flush=True)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                            str(worktree)], check=False, capture_output=True)
    taus = {r["tau"] for runs in rows.values() for r in runs}
    base = [r["median_ms"] for r in rows[f"{args.before} (1 thread)"]]
    lines = ["| variant | threads | median solve per run [ms] | median of runs [ms] | "
             "ratio to before (paired median) |", "|---|---|---|---|---|"]
    summary = []
    for name, runs in rows.items():
        med = [r["median_ms"] for r in runs]
        ratio = statistics.median(b / a for a, b in zip(base, med, strict=True))
        lines.append(f"| {name} | {runs[0]['threads']} | {', '.join(f'{m:.3f}' for m in med)} "
                     f"| {statistics.median(med):.3f} | {ratio:.3f} |")
        summary.append({"variant": name, "runs": runs, "ratio": ratio})
    text = ("Headline run (PMPC, H 20, f = 4, fast, 6 s), "
            f"{runs[0]['iterations']:.4f} iterations per solve, tip error "
            f"{runs[0]['error_m']:.4e} m; torques bit-identical across every run: "
            f"{'yes' if len(taus) == 1 else 'NO'}.\n\n" + "\n".join(lines))
    record("hot_path_ab", summary, text,
           f"python benchmarks/hot_path_ab.py --before {args.before} --repeats {args.repeats}")
    print(text)
    return 0 if len(taus) == 1 else 1


if __name__ == "__main__":
    sys.exit(main())
