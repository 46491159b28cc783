"""Validate every built-in model and four third-party pairs with 10000 samples.

Third-party pairs: example-robot-data's URDF against the MJCF that MuJoCo's importer makes of it
(6 significant digits): by default, with --strict, and with a 1 % mass error in one body.

Run: python benchmarks/validation.py
"""

from __future__ import annotations

import re
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import example_robot_data
from _record import record

from pacro.validate import (
    ValidationSettings,
    builtin_setups,
    mjcf_from_urdf,
    validate_builtin,
    validate_files,
)

THIRD_PARTY = (
    "ur_description/urdf/ur5_robot.urdf",
    "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "z1_description/urdf/z1.urdf",
    "panda_description/urdf/panda.urdf",
)

QUANTITIES = (
    "mass matrix",
    "bias forces",
    "gravity",
    "inverse dynamics",
    "forward dynamics",
    "frame position",
    "frame orientation",
    "rollout joints",
)


def main() -> None:
    rows = []
    lines = [
        "| model | " + " | ".join(QUANTITIES) + " | samples [s] | total [s] | passed |",
        "|---" * (len(QUANTITIES) + 4) + "|",
    ]
    for params in builtin_setups():
        t0 = time.perf_counter()
        report = validate_builtin(params, ValidationSettings(samples=10000))
        total = time.perf_counter() - t0
        errs = {q: report.result(q).max_error for q in QUANTITIES}
        rows.append(
            {
                "model": params.model_name,
                **errs,
                "sampled_s": report.timings["sampled_s"],
                "total_s": total,
                "passed": report.passed,
            }
        )
        lines.append(
            f"| {params.model_name} | "
            + " | ".join(f"{e:.2e}" for e in errs.values())
            + f" | {report.timings['sampled_s']:.2f} | {total:.2f} | {report.passed} |"
        )
        print(lines[-1], flush=True)
    lines += ["", "| third-party pair (URDF vs MuJoCo's import) | mode | passed | "
              "first difference | samples [s] | total [s] |", "|---|---|---|---|---|---|"]
    root = Path(example_robot_data.getModelPath(THIRD_PARTY[0])).resolve()
    settings = ValidationSettings(samples=10000)
    with tempfile.TemporaryDirectory() as tmp:
        for urdf in THIRD_PARTY:
            path = root / urdf
            text = mjcf_from_urdf(path)
            body = re.search(r'<body name="([^"]+)"[^>]*>\s*<inertial[^>]*mass="([^"]+)"'
                             r'[^>]*/>\s*<joint', text)
            heavy = text.replace(f'mass="{body[2]}"', f'mass="{float(body[2]) * 1.01:g}"', 1)
            for mode, mjcf_text, run_settings in (
                ("default", text, settings),
                ("strict", text, replace(settings, strict=True)),
                (f"+1 % mass ({body[1]})", heavy, settings),
            ):
                mjcf = Path(tmp) / "robot.xml"
                mjcf.write_text(mjcf_text)
                t0 = time.perf_counter()
                report = validate_files(str(path), str(mjcf), settings=run_settings)
                total = time.perf_counter() - t0
                rows.append({"model": urdf, "mode": mode, "passed": report.passed,
                             "diagnosis": report.diagnosis,
                             "discrepancies": len(report.discrepancies),
                             "sampled_s": report.timings["sampled_s"], "total_s": total})
                lines.append(f"| {Path(urdf).stem} | {mode} | {report.passed} | "
                             f"{report.diagnosis or '-'} | {report.timings['sampled_s']:.2f} | "
                             f"{total:.2f} |")
                print(lines[-1], flush=True)
    md = ("Max absolute error over 10000 samples (seed 0); rollout: 1 s open loop.\n\n"
          + "\n".join(lines))
    record("validation", rows, md, "python benchmarks/validation.py")


if __name__ == "__main__":
    main()
