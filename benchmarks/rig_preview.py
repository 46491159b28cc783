"""WIP (issue 24): the rig's conditions on the four tasks, one seed, for MPC, PMPC and LQR.

Run: python benchmarks/rig_preview.py [CONTROLLER ...]
Markers (4, 120 Hz, 1 mm, 8 ms late), 5e-4 rad joint noise, identified friction in the plant,
torques one step late, one step of computation delay, the EKF. Prints one line per run.
"""

import sys
import time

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

for name, task in TASKS.items():
    for ctl in sys.argv[1:] or ("pmpc", "mpc", "lqr"):
        start = time.time()
        r = run(task, RunConfig(controller=ctl, mpc=MpcSettings(compute_delay=1), **RIG))
        m = r.metrics
        print(f"{name:8s} {ctl:4s} {r.outcome:9s} window {m.position_error_m:.2e} m, whole "
              f"{m.run_position_error_m:.2e} m, tilt {m.angle_error_deg:.3f} deg, max mean "
              f"|dtau| {max(m.torque_rate_nm):.2f} N m  ({time.time() - start:.0f} s)",
              flush=True)
