"""Render speed (frames per second) and Gymnasium environment steps per second (issue 12).

Run: python benchmarks/viz_speed.py   (each figure on one pinned core; goal: >= 5,000 env steps/s)
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
from _record import record

from pacro._gl import backend
from pacro.control import RunConfig, SetpointTask, run, save_run
from pacro.envs import WamPendulumEnv
from pacro.viz import VideoSettings, load_run, render_run


def env_steps_per_second(seconds: float = 5.0) -> float:
    env = WamPendulumEnv()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (1000, 4)) * env.limits * 0.05
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, terminated, truncated, _ = env.step(actions[steps % 1000])
        steps += 1
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def render_fps(duration: float = 2.0) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        save_run(run(SetpointTask(), RunConfig(duration=duration)), tmp, plots=False)
        frames = int(round(load_run(tmp).duration * 50))
        start = time.perf_counter()
        render_run(tmp, settings=VideoSettings(fps=50))
        return frames / (time.perf_counter() - start), frames


def main() -> None:
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    sps = env_steps_per_second()
    fps, frames = render_fps()
    rows = [{"env_steps_per_s": sps, "render_frames_per_s": fps, "frames": frames,
             "size": "640x480", "mujoco_gl": backend()}]  # fmt: skip
    md = ("| env steps/s (one core, no rendering) | render frames/s (640x480, one core) | "
          "MUJOCO_GL |\n|---|---|---|\n"
          f"| {sps:,.0f} | {fps:.1f} ({frames} frames, encoding included) | {backend()} |")
    print(md)
    record("viz_speed", rows, md, "python benchmarks/viz_speed.py")


if __name__ == "__main__":
    main()
