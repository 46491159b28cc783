"""What the hold's tip error under the rig comes from: the drawn plant, one part removed at a time.

Run: python benchmarks/hold_error_sources.py [--seeds 6] [--controller pmpc]

The hold (`pacro run-setpoint --rig lab --distance 0 --seed S`) on the plants of seeds
0..N-1, then the same arm and seed with one part of the draw set back to the model's: the
markers' placement errors, the base tilt, the joints' torque offsets, the pendulum's centre of
mass. A part whose removal brings the error down is what the error comes from (issue 33,
items 4-6: the hold's 5e-3 m goal). Each twice: with the rig's EKF, which learns the frames'
direction bias (``--estimator-frame-bias 0.01``), and with one that does not (0). Writes
``results/hold_error_sources.md``.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from pacro._io import write_atomic
from pacro._provenance import provenance
from pacro.control import RunConfig, SetpointTask, resolve_run, run
from pacro.rig import get_preset

OUT = Path(__file__).resolve().parent / "results" / "hold_error_sources.md"
TASK = SetpointTask("x", 0.0, -1)
PARTS = {
    "the drawn plant": {},
    "markers where the model puts them": {"marker_offsets": "zero"},
    "no base tilt": {"base_tilt": (0.0, 0.0)},
    "no torque offsets": {"offset": (0.0,) * 4},
    "pendulum COM where the model puts it": {"pendulum_com_shift": 0.0},
}
"""Each variant: fields of the drawn :class:`~pacro.rig.uncertainty.PlantSample` reset."""


def _variant(settings, changes: dict):
    sample = settings.plant.sample
    fields = {k: (tuple((0.0, 0.0, 0.0) for _ in sample.marker_offsets) if v == "zero" else v)
              for k, v in changes.items()}  # fmt: skip
    return replace(settings, plant=replace(settings.plant, sample=replace(sample, **fields)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=6)
    parser.add_argument("--controller", default="pmpc")
    args = parser.parse_args()
    lines = ["# Where the hold's tip error comes from", "",
             f"Made by `python benchmarks/hold_error_sources.py --seeds {args.seeds} "
             f"--controller {args.controller}` at {str(provenance()['git_commit'])[:8]}: the "
             "hold under `--rig lab` per seed (plant and sensors), then the same arm with one "
             "part of the draw set back to the model's. Whole-run tip error [mm]."]  # fmt: skip
    for bias in (0.01, 0.0):
        errors: dict[str, list[float]] = {name: [] for name in PARTS}
        rows = []
        for seed in range(args.seeds):
            config = get_preset("lab").apply(RunConfig(controller=args.controller))
            config = replace(config, sensing=replace(config.sensing, seed=seed,
                                                     estimator_frame_bias=bias))  # fmt: skip
            settings = resolve_run(TASK, config, 0.002)
            cells = []
            for name, changes in PARTS.items():
                r = run(TASK, _variant(settings, changes))
                e = float("nan") if r.fell else r.metrics.run_position_error_m
                errors[name].append(e)
                cells.append("fell" if r.fell else f"{1e3 * e:.3g}")
            rows.append(f"| {seed} | " + " | ".join(cells) + " |")
        median = [f"{1e3 * float(np.nanmedian(v)):.3g}" for v in errors.values()]
        title = "the rig's EKF (it learns the frames' bias, 0.01 rad)" if bias else \
            "an EKF without the frames' bias (`--estimator-frame-bias 0`)"  # fmt: skip
        lines += ["", f"## With {title}", "", "| seed | " + " | ".join(PARTS) + " |",
                  "|---|" + "---|" * len(PARTS), *rows,
                  "| median | " + " | ".join(median) + " |"]  # fmt: skip
    lines.append("")
    write_atomic(OUT, "\n".join(lines))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
