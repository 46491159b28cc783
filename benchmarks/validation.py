"""Validate every built-in model with 10000 samples; record errors and timings.

Run: python benchmarks/validation.py
"""

from __future__ import annotations

import time

from _record import record

from pacro.validate import ValidationSettings, builtin_setups, validate_builtin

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
    md = "Max absolute error over 10000 samples (seed 0); rollout: 1 s open loop.\n\n" + "\n".join(
        lines
    )
    record("validation", rows, md, "python benchmarks/validation.py")


if __name__ == "__main__":
    main()
