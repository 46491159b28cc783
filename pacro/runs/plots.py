"""PNG plots of a run (matplotlib, no display needed)."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._io import write_atomic
from .record import RunLike, SimulationRecord


def _save(fig, path: Path) -> Path:
    """Write ``fig`` as PNG (atomically) and close it."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    write_atomic(path, buffer.getvalue())
    return path


def plot_run(result: RunLike, out_dir: Path) -> list[Path]:
    """Tip vs target per axis, pendulum angle, torques with limits, and a 3-D trace for paths."""
    plan = result.preplan
    return plot_record(result.record, Path(out_dir), result.torque_limits, result.task.kind,
                       plan_tip=None if plan is None else plan.tip.p,
                       plan_angle_deg=None if plan is None else plan.angle_deg)  # fmt: skip


def plot_record(rec: SimulationRecord, out_dir: Path, torque_limits: Sequence[float], kind: str,
                plan_tip: np.ndarray | None = None, plan_angle_deg: np.ndarray | None = None,
                tip_label: str = "tip") -> list[Path]:  # fmt: skip
    """The plots of :func:`plot_run` from a record (a simulated run's or a real log's).

    Args:
        rec: The record.
        out_dir: Folder of the PNG files.
        torque_limits: Per joint [N m] (dashed lines).
        kind: ``"path"`` adds the 3-D trace.
        plan_tip: A planned tip trajectory on the record's rows (dotted), if any [m].
        plan_angle_deg: Its tilt [deg].
        tip_label: Legend of the tip's line.

    Returns:
        The files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for i, (ax, name) in enumerate(zip(axes, "xyz", strict=True)):
        ax.plot(rec.t, rec.tip_target[:, i], "k--", label="target")
        if plan_tip is not None:
            n = rec.t.size
            ax.plot(rec.t, plan_tip[:n, i], ":", color="tab:green", label="preplanned")
        ax.plot(rec.t, rec.tip[:, i], color="tab:blue", label=tip_label)
        ax.set_ylabel(f"{name} [m]")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Pendulum tip position")
    fig.tight_layout()
    written.append(_save(fig, out_dir / "tip.png"))

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(rec.t, rec.angle_deg, label="closed loop")
    if plan_angle_deg is not None:
        ax.plot(rec.t, plan_angle_deg[: rec.t.size], ":", label="preplanned")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("angle to world z [deg]")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    written.append(_save(fig, out_dir / "angle.png"))

    limits = torque_limits
    fig, axes = plt.subplots(rec.tau.shape[1], 1, figsize=(8, 7), sharex=True)
    for i, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(rec.t, rec.tau[:, i])
        for sign in (-1, 1):
            ax.axhline(sign * limits[i], color="r", ls="--", lw=0.8)
        ax.set_ylabel(f"tau{i + 1} [N m]")
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle("Arm torques")
    fig.tight_layout()
    written.append(_save(fig, out_dir / "torques.png"))

    if kind == "path":
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(projection="3d")
        speed = (
            np.linalg.norm(np.gradient(rec.tip, rec.t, axis=0), axis=1)
            if rec.t.size > 1
            else np.zeros(rec.t.size)
        )
        ax.plot(*rec.tip_target.T, "k--", lw=0.8, label="target")
        sc = ax.scatter(*rec.tip.T, c=speed, cmap="viridis", s=2)
        fig.colorbar(sc, ax=ax, shrink=0.6, label="tip speed [m/s]")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        written.append(_save(fig, out_dir / "trace3d.png"))
    return written
