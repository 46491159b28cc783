"""Golden runs: the arrays of a fixed set of runs, hashed, to prove a refactor changes nothing.

The set: fast and baseline x PMPC and MPC, plus the LQR, x setpoint and circle x exact state
and ``--rig lab``, 2 s each, run through the CLI (``pacro run-* --out DIR --no-plots``) so the
options' mapping is covered too. Every array of each run's ``run.npz`` is hashed (SHA-256 of
its bytes, dtype and shape). Writes ``benchmarks/results/golden.json`` and ``golden.md``;
``--check`` compares with the committed file instead and exits 1 on any difference.

    python benchmarks/golden.py [--check]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
from _record import RESULTS
from _record import record as write_results
from click.testing import CliRunner

from pacro.cli import main as cli

DURATION = "2"
CONTROLLERS = (("pmpc", "fast"), ("pmpc", "baseline"), ("mpc", "fast"), ("mpc", "baseline"),
               ("lqr", "fast"))  # fmt: skip
TASKS = (("setpoint", ["run-setpoint"]), ("circle", ["run-circle"]))
SENSING = (("exact", []), ("rig", ["--rig", "lab"]))


def golden_runs() -> list[tuple[str, list[str]]]:
    """(name, CLI arguments) of every golden run."""
    out = []
    for controller, strategy in CONTROLLERS:
        for task, command in TASKS:
            for sensing, options in SENSING:
                name = f"{controller}-{strategy}-{task}-{sensing}"
                out.append((name, [*command, "--controller", controller, "--strategy",
                                   strategy, "--duration", DURATION, *options]))  # fmt: skip
    return out


def array_hashes(npz: Path) -> dict[str, str]:
    """SHA-256 of each array (bytes, dtype, shape) in a ``.npz``."""
    out = {}
    with np.load(npz) as data:
        for key in sorted(data.files):
            a = np.ascontiguousarray(data[key])
            h = hashlib.sha256(f"{a.dtype}{a.shape}".encode())
            h.update(a.tobytes())
            out[key] = h.hexdigest()[:16]
    return out


def run_one(args: list[str]) -> dict:
    """Run one golden run in a temporary folder; its outcome and array hashes."""
    with tempfile.TemporaryDirectory() as tmp:
        result = CliRunner().invoke(cli, [*args, "--out", tmp, "--no-plots"])
        summary = Path(tmp, "summary.json")
        if not summary.exists():
            return {"error": result.output.strip().splitlines()[-1:]}
        s = json.loads(summary.read_text())
        return {"outcome": s["outcome"], "position_error_m": s["position_error_m"],
                "arrays": array_hashes(Path(tmp, "run.npz"))}  # fmt: skip


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with the committed golden.json instead of writing it")
    parser.add_argument("--only", default=None, help="run only names containing this")
    args = parser.parse_args()
    runs = [(n, a) for n, a in golden_runs() if args.only is None or args.only in n]
    rows = []
    for name, cli_args in runs:
        row = {"run": name, "command": "pacro " + " ".join(cli_args), **run_one(cli_args)}
        print(name, row.get("outcome", row.get("error")), flush=True)
        rows.append(row)
    if args.check:
        committed = {r["run"]: r for r in json.loads((RESULTS / "golden.json").read_text())
                     ["rows"]}  # fmt: skip
        bad = [r["run"] for r in rows
               if committed.get(r["run"], {}).get("arrays") != r.get("arrays")]
        for name in bad:
            print(f"DIFFERS: {name}")
        print(f"{len(rows) - len(bad)} of {len(rows)} golden runs bit-identical")
        return 1 if bad else 0
    lines = ["| run | outcome | position error [m] | arrays |", "|---|---|---|---|"]
    lines += [f"| {r['run']} | {r.get('outcome', r.get('error'))} | "
              f"{r.get('position_error_m', float('nan')):.4g} | {len(r.get('arrays', {}))} |"
              for r in rows]  # fmt: skip
    write_results("golden", rows, "\n".join(lines), "python benchmarks/golden.py")
    return 0


if __name__ == "__main__":
    sys.exit(main())
