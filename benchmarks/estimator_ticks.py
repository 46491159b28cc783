"""The estimator's share of a wall-clock tick: a plain tick against one that carries a frame.

Run: python benchmarks/estimator_ticks.py [--ticks 3000]

The LQR hold under ``--rig lab``, its estimator (the EKF) built as ``pacro serve`` builds it,
alone in this process: per 2 ms tick a prediction and the joints' reading, and every fourth
tick a motion-capture frame taken 4 ms earlier (the rig's 2 ms latency plus the wait for the
next reading), made from the markers of the pole at rest by :class:`~pacro.rig.FrameMaker`
and applied at its own instant (the EKF replays the steps since). Prints p50 / p99 of each
kind of tick [ms]: why the realtime page's tick p99 sits far above its median.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pinocchio as pin

from pacro.control import prepare, resolve_run
from pacro.experiments.grid import RunSpec
from pacro.experiments.rig import rig_fields, rig_tasks
from pacro.rig import FrameMaker
from pacro.rig.sensing import EstimatedSensing

DT = 0.002  # [s]
FRAME_EVERY = 4  # ticks (120 Hz against 500 Hz)
FRAME_AGE = 0.004  # [s]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=3000)
    a = ap.parse_args()
    spec = RunSpec(controller="lqr", **rig_tasks()["hold"], **rig_fields("lab"), noise_seed=0,
                   duration=6.0)  # fmt: skip
    task = spec.build_task()
    p = prepare(task, resolve_run(task, spec.run_config()))
    model = p.pin_model
    sensing = EstimatedSensing(p.config.sensing, model, model.nq, DT)
    f, fractions = sensing.filter, p.config.sensing.mocap().fractions
    frames = FrameMaker(model)
    x0 = np.concatenate([p.q0, np.zeros(model.nv)])
    data = model.createData()
    pin.framesForwardKinematics(model, data, p.q0)
    pivot = data.oMi[model.getJointId("pendulum_x")].translation
    tip = data.oMf[model.getFrameId("pendulum_tip")].translation
    markers = pivot + np.outer(fractions, tip - pivot)  # the pole at rest, upright
    f.reset(x0, 0.0, np.zeros(4))
    plain, framed = [], []
    for k in range(1, a.ticks + 1):
        stamp = k * DT
        start = time.perf_counter()
        f.predict()
        f.update_joints(x0[:4])
        if k % FRAME_EVERY == 0:
            f.update_capture(frames.make(stamp - FRAME_AGE, markers, fractions, x0[:4], stamp))
            framed.append(time.perf_counter() - start)
        else:
            plain.append(time.perf_counter() - start)
    print(f"estimator {p.config.sensing.resolved_estimator}, {a.ticks} ticks of {1e3 * DT:g} ms")
    for name, times in (("plain tick", plain), ("tick with a frame", framed)):
        ms = 1e3 * np.asarray(times)
        print(f"{name:18s} p50 {np.median(ms):.3f} ms, p99 {np.percentile(ms, 99):.3f} ms")


if __name__ == "__main__":
    main()
