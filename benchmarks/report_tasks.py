"""Reproduce the report's experiments (Tables III and IV) side by side with its numbers.

Run: python benchmarks/report_tasks.py
Each task runs on pacro's default model and on the report-preset model (the report's own files,
mistakes included), with pacro's default (fast) strategy, rotated configuration, f = 4, H = 20.
"""

from __future__ import annotations

from _record import record

from pacro.control import CircleTask, MpcSettings, RunConfig, SetpointTask, SpiralTask, run

REPORT = {  # Table III / IV: position error [m], angle error [deg], solver time [s]
    "PMPC setpoint (x, 0.1, -1)": (7.065e-3, 4.298e-2, 6.011),
    "MPC setpoint (x, 0.1, -1)": (9.237e-2, 2.284e-1, 7.924),
    "PMPC circle": (6.32e-3, None, 6.89),
    "PMPC spiral": (6.77e-3, None, 6.87),
}
TASKS = {
    "PMPC setpoint (x, 0.1, -1)": (SetpointTask("x", 0.1, -1), "pmpc"),
    "MPC setpoint (x, 0.1, -1)": (SetpointTask("x", 0.1, -1), "mpc"),
    "PMPC circle": (CircleTask(), "pmpc"),
    "PMPC spiral": (SpiralTask(), "pmpc"),
}


def _fmt(x) -> str:
    return "-" if x is None else f"{x:.3e}"


def main() -> None:
    rows = []
    lines = [
        "| task | model | position error [m] (report) | angle error [deg] (report) | "
        "solver time [s] (report) | real-time factor | preplan [s] | fell |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, (task, controller) in TASKS.items():
        for preset in ("default", "report"):
            config = RunConfig(
                preset=preset, controller=controller, mpc=MpcSettings(horizon=20, factor=4)
            )
            result = run(task, config)
            m = result.metrics
            rep = REPORT[name]
            rows.append(
                {
                    "task": name,
                    "preset": preset,
                    **result.summary(),
                    "report_position_error_m": rep[0],
                    "report_angle_error_deg": rep[1],
                    "report_solver_time_s": rep[2],
                }
            )
            lines.append(
                f"| {name} | {preset} | {m.position_error_m:.3e} ({_fmt(rep[0])}) | "
                f"{m.angle_error_deg:.3e} ({_fmt(rep[1])}) | {m.solver_time_s:.3f} "
                f"({rep[2]:.3f}) | {m.real_time_factor:.2f} | {result.preplan_time_s:.2f} | "
                f"{result.fell} |"
            )
            print(lines[-1], flush=True)
    md = (
        "pacro vs the report (Tables III, IV): rotated configuration, f = 4, H = 20, pacro's "
        "fast strategy. Setpoint errors over the last 0.6 s, path errors over the whole 6 s.\n\n"
        + "\n".join(lines)
    )
    record("report_tasks", rows, md, "python benchmarks/report_tasks.py")


if __name__ == "__main__":
    main()
