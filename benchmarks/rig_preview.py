"""WIP (issue 24): the rig's conditions on the four tasks, one seed, for MPC, PMPC and LQR.

Run: python benchmarks/rig_preview.py [CONTROLLER ...]
Markers (4, 120 Hz, 1 mm, 8 ms late), 5e-4 rad joint noise, identified friction in the plant,
torques one step late, one step of computation delay, the EKF. Prints one line per run and
writes ``benchmarks/results/rig_preview.{json,md}``.
"""

import sys
import time

from _record import record

from pacro.control import (
    CircleTask,
    Disturbances,
    MpcSettings,
    PlantSettings,
    RunConfig,
    SensingSettings,
    SetpointTask,
    SpiralTask,
    run,
)

RIG = {
    "sensing": SensingSettings(markers=4, pendulum_rate_hz=120.0, pendulum_latency_s=0.008,
                               marker_noise=1e-3, joint_noise=5e-4),
    "plant": PlantSettings(friction="identified"),
    "disturbances": Disturbances(delay_steps=1),
}
TASKS = {"hold": SetpointTask("x", 0.0, -1), "headline": SetpointTask("x", 0.1, -1),
         "circle": CircleTask(), "spiral": SpiralTask()}

rows, lines = [], ["| task | controller | outcome | window error [m] | whole-run error [m] | "
                    "tilt [deg] | max mean abs dtau [N m/step] | estimator angle RMS [deg] |",
                    "|---|---|---|---|---|---|---|---|"]  # fmt: skip
for name, task in TASKS.items():
    for ctl in sys.argv[1:] or ("pmpc", "mpc", "lqr"):
        start = time.time()
        r = run(task, RunConfig(controller=ctl, mpc=MpcSettings(compute_delay=1), **RIG))
        m = r.metrics
        rows.append({"task": name, "controller": ctl, "outcome": r.outcome,
                     "position_error_m": m.position_error_m,
                     "run_position_error_m": m.run_position_error_m,
                     "angle_error_deg": m.angle_error_deg,
                     "torque_rate_max_nm": max(m.torque_rate_nm),
                     "estimator_angle_rms_deg": m.estimator_angle_rms_deg})  # fmt: skip
        lines.append(f"| {name} | {ctl} | {r.outcome} | {m.position_error_m:.2e} | "
                     f"{m.run_position_error_m:.2e} | {m.angle_error_deg:.3f} | "
                     f"{max(m.torque_rate_nm):.2f} | {m.estimator_angle_rms_deg:.3f} |")
        print(lines[-1], f"({time.time() - start:.0f} s)", flush=True)
record("rig_preview", rows, "One seed, work in progress (issue 24).\n\n" + "\n".join(lines),
       "python benchmarks/rig_preview.py " + " ".join(sys.argv[1:]))
