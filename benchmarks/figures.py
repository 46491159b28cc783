"""The report's figures, made by pacro: the headline setpoint, the paths' tip traces, torques.

Run: python benchmarks/figures.py [--out DIR]   (default: benchmarks/results/figures)

- ``setpoint_x_error.png`` / ``setpoint_angles.png`` (report Fig. 2 and 4): the headline
  setpoint (rotated, (x, 0.1, -1), H 20, f 4, default preset, fast strategy): the tip's
  x error and the pendulum's angle projected on the x-z and y-z planes over time, for plain
  MPC, the offline FDDP plan and PMPC.
- ``paths_tip_traces.png`` (report Fig. 5): PMPC's tip on the default circle and spiral in 3-D,
  coloured by its speed, with the target.
- ``torques.png``: the arm torques of the headline MPC and PMPC runs.
- ``figures.json``: the figures' numbers (errors, peak angles and speeds) and the command.

Each run is exactly ``pacro run-setpoint`` / ``run-circle`` / ``run-spiral`` with the options
named in the titles; the same command gives the same images.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from pacro._io import write_atomic  # noqa: E402
from pacro._provenance import provenance  # noqa: E402
from pacro.control import CircleTask, RunConfig, SetpointTask, SpiralTask, run  # noqa: E402

OUT = Path(__file__).resolve().parent / "results" / "figures"
HEADLINE = SetpointTask("x", 0.1, -1)


def _projected_deg(axis: np.ndarray) -> np.ndarray:
    """Pendulum axis (N x 3) -> its angle from z projected on the x-z and y-z planes [deg]."""
    return np.degrees(np.stack([np.arctan2(axis[:, 0], axis[:, 2]),
                                np.arctan2(axis[:, 1], axis[:, 2])], axis=1))  # fmt: skip


def _run_axis(result) -> np.ndarray:
    d = result.record.tip - result.record.pivot
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _plan_axis(plan) -> np.ndarray:
    return Rotation.from_rotvec(plan.rotation).apply([0.0, 0.0, 1.0])


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return buffer.getvalue()


def setpoint_figures(mpc, pmpc) -> tuple[dict[str, bytes], dict]:
    """Fig. 2/4: x error and projected angles of MPC, the plan and PMPC; torques."""
    t = pmpc.record.t
    plan = pmpc.preplan
    n = t.size
    target_x = pmpc.record.tip_target[:, 0]
    series = {
        "MPC": (mpc.record.t, mpc.record.tip[:, 0] - mpc.record.tip_target[:, 0],
                _projected_deg(_run_axis(mpc))),
        "FDDP plan": (t, plan.tip.p[:n, 0] - target_x, _projected_deg(_plan_axis(plan))[:n]),
        "PMPC": (t, pmpc.record.tip[:, 0] - target_x, _projected_deg(_run_axis(pmpc))),
    }  # fmt: skip
    styles = {"MPC": "-", "FDDP plan": "--", "PMPC": "-"}
    fig, ax = plt.subplots(figsize=(7, 3.2), layout="constrained")
    for name, (tt, ex, _) in series.items():
        ax.plot(tt, 100 * ex, styles[name], label=name, lw=1.2)
    ax.set(xlabel="time [s]", ylabel="tip x - target x [cm]",
           title="Headline setpoint (rotated, (x, 0.1, -1), H 20, f 4): x error")  # fmt: skip
    ax.axhline(0, color="0.6", lw=0.6)
    ax.legend()
    images = {"setpoint_x_error.png": _png(fig)}
    fig, axes = plt.subplots(2, 1, figsize=(7, 4.6), sharex=True, layout="constrained")
    for i, plane in enumerate(("x-z", "y-z")):
        for name, (tt, _, ang) in series.items():
            axes[i].plot(tt, ang[:, i], styles[name], label=name, lw=1.2)
        axes[i].set_ylabel(f"angle in {plane} [deg]")
    axes[0].set_title("Headline setpoint: pendulum angle projected on the x-z and y-z planes")
    axes[1].set_xlabel("time [s]")
    axes[0].legend()
    images["setpoint_angles.png"] = _png(fig)
    fig, axes = plt.subplots(2, 1, figsize=(7, 4.6), sharex=True, layout="constrained")
    for ax, (name, r) in zip(axes, (("MPC", mpc), ("PMPC", pmpc)), strict=True):
        for j in range(r.record.tau.shape[1]):
            ax.plot(r.record.t, r.record.tau[:, j], lw=0.9, label=f"J{j + 1}")
        ax.set(ylabel="torque [N m]", title=f"{name}, headline setpoint")
    axes[0].legend(ncol=4, fontsize=8)
    axes[1].set_xlabel("time [s]")
    images["torques.png"] = _png(fig)
    numbers = {name: {"max_abs_x_error_m": float(np.max(np.abs(ex))),
                      "final_x_error_m": float(ex[-1]),
                      "max_abs_projected_angle_deg": float(np.max(np.abs(ang)))}
               for name, (_, ex, ang) in series.items()}  # fmt: skip
    return images, numbers


def path_figure(runs: dict) -> tuple[bytes, dict]:
    """Fig. 5: PMPC's tip in 3-D coloured by speed, target dashed."""
    fig = plt.figure(figsize=(10, 4.6), layout="constrained")
    numbers = {}
    scatter = None
    for i, (name, r) in enumerate(runs.items(), 1):
        ax = fig.add_subplot(1, len(runs), i, projection="3d")
        tip, dt = r.record.tip, r.settings.mpc.sim_dt
        speed = np.linalg.norm(np.gradient(tip, dt, axis=0), axis=1)
        scatter = ax.scatter(*tip.T, c=speed, cmap="viridis", s=2, vmin=0, vmax=0.8)
        ax.plot(*r.record.tip_target.T, "k--", lw=0.6, label="target")
        ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]",
               title=f"PMPC, {name}: {r.outcome}, error {r.metrics.position_error_m:.2e} m")
        ax.title.set_fontsize(9)
        numbers[name] = {"outcome": r.outcome, "position_error_m": r.metrics.position_error_m,
                         "angle_error_deg": r.metrics.angle_error_deg,
                         "plan_angle_deg": r.metrics.plan_angle_deg,
                         "max_speed_m_s": float(speed.max())}  # fmt: skip
    fig.colorbar(scatter, ax=fig.axes, shrink=0.7, label="tip speed [m/s]")
    return _png(fig), numbers


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help="Folder of the images.")
    args = parser.parse_args(argv)
    mpc = run(HEADLINE, RunConfig(controller="mpc"))
    pmpc = run(HEADLINE, RunConfig(controller="pmpc"))
    images, numbers = setpoint_figures(mpc, pmpc)
    paths = {"circle (r 0.1 m, 4 rev, x-z)": run(CircleTask(), RunConfig(controller="pmpc")),
             "spiral (defaults)": run(SpiralTask(), RunConfig(controller="pmpc"))}
    images["paths_tip_traces.png"], path_numbers = path_figure(paths)
    command = "python benchmarks/figures.py" + (
        "" if args.out == OUT else f" --out {args.out}")  # fmt: skip
    for name, data in images.items():
        write_atomic(args.out / name, data)
    write_atomic(args.out / "figures.json", json.dumps(
        {"command": command, "provenance": provenance(), "setpoint": numbers,
         "paths": path_numbers}, indent=2, default=float))  # fmt: skip
    print("\n".join(str(args.out / n) for n in [*images, "figures.json"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
