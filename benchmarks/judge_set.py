"""Pre-register the judge set: which runs judge a controller or estimator change, and why.

Writes ``pacro/experiments/judge_set.json`` once; the set then is data, committed, and a change
is judged against it (``pacro judge``). Its slices, all seeded (seed 32):

- ``exp1``: experiment 1, one seeded setpoint of the report's 18 per cell of configuration x
  H x f x controller (MPC, PMPC): 72 runs, every cell of the report's grid once.
- ``falls``: every run that fell, crashed or failed in a committed grid of
  ``benchmarks/results/experiments`` or ``benchmarks/results/rig`` (not ``previous_model``,
  not the ablations), whatever strategy made it: the runs a change is likeliest to break.
- ``holdout``: one seeded draw of the held-out grid per controller x configuration x H x f
  (32 runs): setpoints no rule was tuned on.
- ``rig``: under ``--rig lab``, the hold, the headline, the circle and the spiral, and the
  lab's figure eight (one play of its reference, the lab's configuration and pendulum), by
  MPC, PMPC and LQR, 3 seeds each (45 runs).
- ``mismatch``: under ``--rig lab``, what the plant is and the controller does not know,
  one thing at a time, on the hold, the headline and the circle by MPC, PMPC and LQR (seed
  0): the rotor inertia absent from the controller's model (``--friction none``), a pendulum
  20 % heavier in the plant only, 5 mm of marker noise (the filter tuned to 1 mm), and the
  lab's published friction in the plant instead of the draw's (36 runs).

    python benchmarks/judge_set.py
"""

from __future__ import annotations

import json
import random
from dataclasses import asdict, fields
from pathlib import Path

from pacro._io import write_atomic
from pacro.experiments import RunSpec, setpoint_grid
from pacro.experiments.grid import holdout_grid
from pacro.experiments.judge import SET_FILE
from pacro.experiments.rig import rig_fields, rig_tasks
from pacro.models import LAB_PENDULUM, REPORT_CONFIGURATIONS

SEED = 32
ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
GRIDS = [p for p in sorted((RESULTS / "experiments").iterdir()) if (p / "records").is_dir()]
GRIDS.append(RESULTS / "rig")


def _spec_dict(spec: RunSpec) -> dict:
    """The spec's fields that differ from a plain RunSpec's (the set stays readable)."""
    plain = asdict(RunSpec(direction="x", distance=0.1, orientation=-1))
    return {k: v for k, v in asdict(spec).items()
            if k == "task" or v != plain[k] or k in ("direction", "distance", "orientation")
            and spec.task == "setpoint"}  # fmt: skip


def exp1(rng: random.Random) -> list[RunSpec]:
    by_cell: dict[tuple, list[RunSpec]] = {}
    for spec in setpoint_grid(controllers=("mpc", "pmpc")):
        by_cell.setdefault((spec.controller, spec.configuration, spec.horizon, spec.factor),
                           []).append(spec)  # fmt: skip
    return [rng.choice(by_cell[cell]) for cell in sorted(by_cell)]


def falls() -> list[tuple[RunSpec, str]]:
    names = {f.name for f in fields(RunSpec)}
    out: dict[str, tuple[RunSpec, str]] = {}
    for folder in GRIDS:
        for path in sorted((folder / "records").glob("*.json")):
            r = json.loads(path.read_text())
            if not (r.get("status") in ("fell", "failed") or r.get("outcome") in ("fell",
                                                                                 "crashed")):
                continue
            keys = {k: r[k] for k in names if k in r and k != "settings"}
            keys["strategy"] = "fast"  # the judged strategy is set when the judge runs
            spec = RunSpec(**keys)
            why = f"{r.get('outcome') or r['status']} in {folder.name} ({r['strategy']})"
            out.setdefault(spec.key, (spec, why))
    return list(out.values())


def holdout(rng: random.Random) -> list[RunSpec]:
    by_cell: dict[tuple, list[RunSpec]] = {}
    for spec in holdout_grid():
        by_cell.setdefault((spec.controller, spec.configuration, spec.horizon, spec.factor),
                           []).append(spec)  # fmt: skip
    return [rng.choice(by_cell[cell]) for cell in sorted(by_cell)]


def rig() -> list[RunSpec]:
    base = rig_fields("lab")
    tasks = rig_tasks()
    pendulum = tuple((k, float(v)) for k, v in sorted(LAB_PENDULUM.items()))
    specs = []
    for seed in range(3):
        for c in ("mpc", "pmpc", "lqr"):
            for task in tasks.values():
                specs.append(RunSpec(controller=c, noise_seed=seed, **task, **base))
            specs.append(RunSpec(controller=c, noise_seed=seed, task="reference",
                                 reference="example:eight", loops=1, configuration="lab",
                                 **{**base, "settings": tuple(base.get("settings", ()))
                                    + pendulum}))  # fmt: skip
    return specs


MISMATCHES: dict[str, dict] = {
    "armature not modelled": {"settings": (("friction", "none"),)},
    "pendulum 20 % heavier": {"plant_pendulum_mass": 0.6},
    "marker noise 5 mm": {"marker_noise": 0.005},
    "published friction in the plant": {"plant_friction": "identified"},
}


def mismatch() -> list[tuple[RunSpec, str]]:
    base = rig_fields("lab")
    tasks = {k: v for k, v in rig_tasks().items() if k in ("hold", "headline", "circle")}
    out = []
    for name, change in MISMATCHES.items():
        fields_ = {**base, **{k: v for k, v in change.items() if k != "settings"}}
        settings = dict(base.get("settings", ()))
        settings.update(dict(change.get("settings", ())))
        fields_["settings"] = tuple(settings.items())
        for c in ("mpc", "pmpc", "lqr"):
            for task in tasks.values():
                out.append((RunSpec(controller=c, noise_seed=0, **task, **fields_), name))
    return out


def main() -> int:
    rng = random.Random(SEED)
    slices = {
        "exp1": {"why": "experiment 1: one seeded setpoint per configuration x H x f x "
                        "controller cell of the report's grid", "runs": exp1(rng)},
        "falls": {"why": "every run that fell, crashed or failed in a committed grid "
                         "(experiments, rig), as the judged strategy", "runs": falls()},
        "holdout": {"why": "one seeded held-out setpoint per controller x configuration x H "
                           "x f (no rule was tuned on them)", "runs": holdout(rng)},
        "rig": {"why": "--rig lab: hold, headline, circle, spiral and the lab's eight, MPC, "
                       "PMPC and LQR, 3 seeds", "runs": rig()},
        "mismatch": {"why": "--rig lab with one plant-only mismatch the controller does not "
                            "know: rotor inertia unmodelled, pendulum +20 %, 5 mm marker "
                            "noise, the published friction", "runs": mismatch()},
    }
    doc = {"version": 1, "seed": SEED, "configurations": list(REPORT_CONFIGURATIONS),
           "made_by": "python benchmarks/judge_set.py", "slices": {}}  # fmt: skip
    for name, s in slices.items():
        runs = []
        for item in s["runs"]:
            spec, why = item if isinstance(item, tuple) else (item, None)
            entry = _spec_dict(spec)
            if why:
                entry["why"] = why
            runs.append(entry)
        doc["slices"][name] = {"why": s["why"], "runs": runs}
        print(f"{name}: {len(runs)} runs")
    write_atomic(SET_FILE, json.dumps(doc, indent=1, default=list) + "\n")
    print(f"wrote {SET_FILE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
