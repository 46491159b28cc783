"""Replay a sample of the committed sweep records from the records alone; do they reproduce?

Each record is read with ``pacro.control.settings_from`` (records made before the strategies
resolved once store the request, which is resolved again) and run; the replay reproduces the
record when its position error, angle error and fall are identical. Writes
``benchmarks/results/replay_records.md`` (with ``--root``: ``replay_records_NAME.md``).

    python benchmarks/replay_records.py [--per-folder 4] [--seed 0] [--root benchmarks/results/rig]
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path

from _record import record as write_results

from pacro._provenance import provenance
from pacro.control import run, settings_from

ROOT = Path(__file__).parent / "results" / "experiments"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-folder", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--root", type=Path, default=None,
                        help="a sweep folder, or a folder of them [default: results/experiments]")
    args = parser.parse_args()
    if args.per_folder < 1:
        parser.error("--per-folder must be >= 1")
    rng = random.Random(args.seed)
    rows = []
    root = args.root or ROOT
    folders = [root] if (root / "records").is_dir() else \
        sorted(p for p in root.iterdir() if (p / "records").is_dir())  # fmt: skip
    for folder in folders:
        records = sorted((folder / "records").glob("*.json"))
        for path in rng.sample(records, min(args.per_folder, len(records))):
            record = json.loads(path.read_text())
            row = {"record": f"{folder.name}/{path.name}", "status": record["status"]}
            if record["status"] == "failed":
                row["replay"] = "skipped (failed run)"
                rows.append(row)
                continue
            try:
                result = run(*settings_from(record))
            except Exception as e:  # a record this version cannot run is a finding
                row["replay"] = f"cannot replay: {e}"
                rows.append(row)
                continue
            same = (result.metrics.position_error_m == record["position_error_m"]
                    and result.metrics.angle_error_deg == record["angle_error_deg"]
                    and bool(result.fell) == bool(record["fell"]))  # fmt: skip
            row.update(recorded_m=record["position_error_m"],
                       replayed_m=result.metrics.position_error_m,
                       recorded_on=record.get("provenance.cpu", "unknown"),
                       replay="identical" if same else "differs")
            rows.append(row)
            print(row, flush=True)
    command = "python benchmarks/replay_records.py " + " ".join(sys.argv[1:])
    lines = ["| record | status | recorded on | recorded error [m] | replayed error [m] | replay |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['record']} | {r['status']} | {r.get('recorded_on', '')} | "
                     f"{r.get('recorded_m', '')} | {r.get('replayed_m', '')} | {r['replay']} |")
    same = sum(r["replay"] == "identical" for r in rows)
    host = provenance()
    table = (f"{same} of {len(rows)} sampled records replay identically, replayed on "
             f"{host['cpu']} at commit {str(host.get('git_commit'))[:8]}"
             f"{' (uncommitted changes)' if host.get('git_dirty') else ''}.\n\n"
             + "\n".join(lines))
    name = "replay_records" if args.root is None else f"replay_records_{root.resolve().name}"
    write_results(name, rows, table, command.strip())
    return 0


if __name__ == "__main__":
    sys.exit(main())
