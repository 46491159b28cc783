"""Each rig condition alone, and the rig preset on another configuration and pendulum.

Run: python benchmarks/rig_conditions.py
Issue 24's goals beyond the rig sweep: every condition of ``--rig lab`` survived on its own
(PMPC, hold and headline, seed 0), the friction-alone tilt (the identified friction in the
plant, exact sensing, the EKF and its compensation; and without an estimator, as before), and
the preset on the lab's configuration with its 0.374 m pole (hold, headline, circle for MPC,
PMPC and LQR). Writes ``benchmarks/results/rig_conditions.{json,md}``.
"""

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
    run,
)
from pacro.experiments import host_probe_ms
from pacro.models import ModelOptions

MARKERS = {"markers": 4, "pendulum_rate_hz": 120.0}
PRESET = {"sensing": SensingSettings(**MARKERS, pendulum_latency_s=0.008, marker_noise=1e-3,
                                     joint_noise=5e-4, estimator_friction="identified"),
          "plant": PlantSettings(friction="identified"),
          "disturbances": Disturbances(delay_steps=1), "mpc": MpcSettings(compute_delay=1)}
CONDITIONS = {  # name -> RunConfig fields; the EKF runs whenever the pendulum comes from markers
    "markers only (4 at 120 Hz, exact)": {"sensing": SensingSettings(**MARKERS)},
    "1 mm marker noise": {"sensing": SensingSettings(**MARKERS, marker_noise=1e-3)},
    "8 ms latency": {"sensing": SensingSettings(**MARKERS, pendulum_latency_s=0.008)},
    "20 ms latency": {"sensing": SensingSettings(**MARKERS, pendulum_latency_s=0.02)},
    "5e-4 rad joint noise, EKF": {"sensing": SensingSettings(joint_noise=5e-4, estimator="ekf")},
    "friction, no estimator": {"plant": PlantSettings(friction="identified")},
    "friction, EKF": {"plant": PlantSettings(friction="identified"),
                      "sensing": SensingSettings(estimator="ekf")},
    "torques 1 step late": {"disturbances": Disturbances(delay_steps=1)},
    "computation delay 1 step": {"mpc": MpcSettings(compute_delay=1)},
    "computation delay 10 steps": {"mpc": MpcSettings(compute_delay=10)},
    "the preset (--rig lab)": PRESET,
}  # fmt: skip
TASKS = {"hold": SetpointTask("x", 0.0, -1), "headline": SetpointTask("x", 0.1, -1),
         "circle": CircleTask()}  # fmt: skip

cases = [(c, t, "pmpc", {**fields}) for c, fields in CONDITIONS.items()
         for t in ("hold", "headline")]  # fmt: skip
cases += [("the preset, lab configuration, 0.374 m pole", t, ctl,
           {**PRESET, "configuration": "lab", "model": ModelOptions(pendulum_length=0.374)})
          for t in TASKS for ctl in ("pmpc", "mpc", "lqr")]  # fmt: skip
# The human-like configuration holds the second hinge at 88.8 deg, where hinge angles are
# near singular: the pole direction's error is the estimator's figure there.
cases += [("the preset, human-like", t, "pmpc", {**PRESET, "configuration": "human-like"})
          for t in ("hold", "headline")]  # fmt: skip
rows = []
lines = ["| condition | task | controller | outcome | window error [m] | whole-run error [m] | "
         "window tilt [deg] | whole-run tilt [deg] | max mean abs dtau [N m/step] | "
         "estimator hinge angle RMS [deg] | estimator pole direction RMS [deg] |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
probe = host_probe_ms()
for condition, task, ctl, fields in cases:
    start = time.time()
    r = run(TASKS[task], RunConfig(controller=ctl, **fields))
    m = r.metrics
    rows.append({"condition": condition, "task": task, "controller": ctl, "outcome": r.outcome,
                 "position_error_m": m.position_error_m,
                 "run_position_error_m": m.run_position_error_m,
                 "angle_error_deg": m.angle_error_deg, "run_angle_error_deg": m.run_angle_error_deg,
                 "torque_rate_max_nm": max(m.torque_rate_nm),
                 "estimator_angle_rms_deg": m.estimator_angle_rms_deg,
                 "estimator_direction_rms_deg": m.estimator_direction_rms_deg})  # fmt: skip
    lines.append(f"| {condition} | {task} | {ctl} | {r.outcome} | {m.position_error_m:.2e} | "
                 f"{m.run_position_error_m:.2e} | {m.angle_error_deg:.3f} | "
                 f"{m.run_angle_error_deg:.3f} | {max(m.torque_rate_nm):.2f} | "
                 f"{m.estimator_angle_rms_deg:.3f} | "
                 f"{m.estimator_direction_rms_deg:.3f} |")  # fmt: skip
    print(lines[-1], f"({time.time() - start:.0f} s)", flush=True)
text = (f"Seed 0, one run per row; host probe {probe:.3f} ms. Window: the report's (setpoints: "
        "last 0.6 s; paths: the whole run). The estimator column is NaN where none ran.\n\n"
        + "\n".join(lines))  # fmt: skip
record("rig_conditions", rows, text, "python benchmarks/rig_conditions.py")
