"""Measure the online solve times the rig's drawn computation delay replays.

Run: python benchmarks/solve_times.py [--seeds 2] [--out pacro/control/solve_times.json]

PMPC and MPC on the rig sweep's four tasks (hold, headline, circle, spiral) under
``--rig lab`` with ``--compute-delay measured`` (each solve acting after its own wall time, as
on the robot), one run at a time on this host. The plant is the lab's previous twin
(``--plant-uncertainty none --plant-friction identified``), where both controllers balance, so
every solve of the whole run is counted; a solve's time hardly depends on the plant. Writes
101 quantiles (0, 1, ..., 100 %) of the solve times per controller and task kind (setpoint:
hold and headline; path: circle and spiral), with the host, its probe and the commit:
``pacro.control.delays`` draws from them (``--compute-delay drawn``).
"""

from __future__ import annotations

import argparse
import json
import os
from dataclasses import replace
from pathlib import Path

import numpy as np

from pacro._io import write_atomic
from pacro._provenance import provenance
from pacro.control import run
from pacro.experiments.grid import RunSpec
from pacro.experiments.probe import host_probe_ms
from pacro.experiments.rig import rig_tasks
from pacro.rig import get_preset

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "pacro" / "control" / "solve_times.json"
CONTROLLERS = ("pmpc", "mpc")


def config_of(controller: str, task: dict, seed: int):
    spec = RunSpec(controller=controller, **task, noise_seed=seed)
    config = get_preset("lab").apply(spec.run_config())
    plant = replace(config.plant, uncertainty="none", friction="identified")
    mpc = replace(config.mpc, measured_delay=True, delay_source="wall", compute_delay=0)
    return spec.build_task(), replace(config, plant=plant, mpc=mpc)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core, as a sweep run
    probe = host_probe_ms()
    times: dict[str, list[float]] = {}
    runs = []
    for controller in CONTROLLERS:
        for name, task in rig_tasks().items():
            kind = "setpoint" if task["task"] == "setpoint" else "path"
            for seed in range(args.seeds):
                t, config = config_of(controller, task, seed)
                result = run(t, config)
                times.setdefault(f"{controller}/{kind}", []).extend(result.solve_times_s)
                runs.append({"controller": controller, "task": name, "seed": seed,
                             "solves": len(result.solve_times_s), "fell": result.fell,
                             "median_s": float(np.median(result.solve_times_s))})
                print(f"{controller} {name} seed {seed}: {len(result.solve_times_s)} solves, "
                      f"median {1e3 * runs[-1]['median_s']:.2f} ms, fell {result.fell}")
    quantiles = {k: [float(q) for q in np.quantile(v, np.linspace(0, 1, 101))]
                 for k, v in times.items()}
    doc = {"format": "pacro-solve-times", "version": 1,
           "command": "python benchmarks/solve_times.py " + f"--seeds {args.seeds}",
           "what": "online solve wall times [s] under --rig lab, H 20, f 4, fast strategy, "
                   "one core, compute delay measured; 101 quantiles per controller/task kind",
           "host_probe_ms": probe, "provenance": provenance(), "runs": runs,
           "solves": {k: len(v) for k, v in times.items()},
           "median_s": {k: float(np.median(v)) for k, v in times.items()},
           "quantiles_s": quantiles}  # fmt: skip
    write_atomic(args.out, json.dumps(doc, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
