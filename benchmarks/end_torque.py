"""The torques at the end of a path: no joint above half its limit in the last 0.5 s.

Run: python benchmarks/end_torque.py

The default circle and spiral (`pacro run-circle`, `pacro run-spiral`) by PMPC and MPC, with
the exact state and under `--rig lab`: per joint, the largest |tau| / limit in the last 0.5 s
of the run and before it. Writes ``results/end_torque.md`` (issue 33, item 7).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pacro._io import write_atomic
from pacro._provenance import provenance
from pacro.control import CircleTask, RunConfig, SpiralTask, run
from pacro.rig import get_preset

OUT = Path(__file__).resolve().parent / "results" / "end_torque.md"
TASKS = {"circle": CircleTask(0.1, 4, "xz"), "spiral": SpiralTask(0.1, 0.12, 2, "xy")}


def main() -> None:
    rows = []
    worst = 0.0
    for name, task in TASKS.items():
        for controller in ("pmpc", "mpc"):
            for rig in (False, True):
                config = RunConfig(controller=controller)
                if rig:
                    config = get_preset("lab").apply(config)
                r = run(task, config)
                share = np.abs(r.record.tau) / np.array(r.torque_limits)
                last = r.record.t >= r.record.t[-1] - 0.5
                end, before = share[last].max(axis=0), share[~last].max(axis=0)
                worst = max(worst, float(end.max()))
                rows.append(f"| {name} | {controller} | {'rig lab' if rig else 'exact'} | "
                            f"{'yes' if r.fell else 'no'} | "
                            + " / ".join(f"{100 * v:.0f} %" for v in end) + " | "
                            + " / ".join(f"{100 * v:.0f} %" for v in before) + " |")
    verdict = "met" if worst <= 0.5 else "not met"
    lines = ["# Torques at the end of a path", "",
             f"Made by `python benchmarks/end_torque.py` at "
             f"{str(provenance()['git_commit'])[:8]}. Largest |tau| / limit per joint J1..J4.",
             "", "| task | controller | sensing | fell | last 0.5 s | before |",
             "|---|---|---|---|---|---|", *rows, "",
             f"Goal: no joint above 50 % of its limit in the last 0.5 s of any path: worst "
             f"{100 * worst:.0f} %, {verdict}.", ""]  # fmt: skip
    write_atomic(OUT, "\n".join(lines))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
