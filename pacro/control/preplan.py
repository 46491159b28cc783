"""Offline preplanning: FDDP over the whole task, yielding a tip trajectory and angle profile."""

from __future__ import annotations

import time
from dataclasses import dataclass

import crocoddyl
import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError
from ..tasks.trajectories import Trajectory
from .problem import ProblemFactory


@dataclass(frozen=True)
class PreplanSettings:
    """How the offline plan is computed.

    Attributes:
        node_dt: Node duration of the plan [s] (the report: 0.002 s, 3000 nodes).
        velocity_penalty: Extra weight on arm joint velocities that smooths the plan [s^2/rad^2]
            (the report: 0.5 for setpoints, 0 for trajectories).
        crop_step: Simulation step after which the planned tip trajectory is held at its value
            there (the report: 1500); ``None`` keeps it whole.
        max_iterations: FDDP iteration limit.
        rollout_start: Tell FDDP the quasi-static guess is feasible (the lab's LQR plan), so it
            starts from its rollout; else the held initial state with gaps.
    """

    node_dt: float = 0.002  # [s]
    velocity_penalty: float = 0.5  # [s^2/rad^2]
    crop_step: int | None = 1500
    max_iterations: int = 200
    rollout_start: bool = False

    def __post_init__(self) -> None:
        if not (is_finite(self.node_dt) and self.node_dt > 0):
            raise ParameterError("node_dt", self.node_dt, "a finite number > 0 [s]")
        if not (is_finite(self.velocity_penalty) and self.velocity_penalty >= 0):
            raise ParameterError("velocity_penalty", self.velocity_penalty, "a number >= 0")
        if self.crop_step is not None and self.crop_step < 1:
            raise ParameterError("crop_step", self.crop_step, "an integer >= 1, or None")
        if self.max_iterations < 1:
            raise ParameterError("max_iterations", self.max_iterations, "an integer >= 1")


@dataclass(frozen=True)
class Preplan:
    """The offline plan, resampled on the simulation grid.

    Attributes:
        tip: Planned tip trajectory (cropped and held as configured).
        rotation: Planned pendulum rotation vector (vs upright) per simulation step [rad].
        angle_deg: Planned tilt of the pendulum per simulation step [deg].
        states: Planned states per simulation step (linear interpolation of ``xs``).
        xs: Planned states at the plan's nodes.
        us: Planned controls at the plan's nodes.
        K: FDDP's feedback gains at the plan's nodes (nodes x nu x ndx).
        solve_time: Wall time of the FDDP solve [s].
        iterations: FDDP iterations.
        converged: Whether FDDP met its stopping criterion.
    """

    tip: Trajectory
    rotation: np.ndarray
    angle_deg: np.ndarray
    states: np.ndarray
    xs: np.ndarray
    us: np.ndarray
    solve_time: float
    iterations: int
    converged: bool
    K: np.ndarray | None = None


def preplan(factory: ProblemFactory, task: Trajectory, settings: PreplanSettings) -> Preplan:
    """Solve FDDP over the whole task from the factory's x0, warm-started quasi-statically.

    Args:
        factory: Problem factory (its ``x0`` is the start state).
        task: The tip targets (on the simulation grid).
        settings: Plan settings.

    Returns:
        The plan, resampled on the task's time grid.
    """
    n_nodes = max(1, int(round(task.duration / settings.node_dt)))
    problem, handles = factory.build(n_nodes, settings.node_dt,
                                     velocity_penalty=settings.velocity_penalty)  # fmt: skip
    node_t = np.arange(n_nodes + 1) * settings.node_dt
    for residual, p in zip(handles.tip, task.at(node_t), strict=True):
        residual.reference = p
    x0 = factory.x0
    xs0 = [x0] * (n_nodes + 1)
    us0 = problem.quasiStatic(xs0[:-1])
    solver = crocoddyl.SolverBoxFDDP(problem)
    start = time.perf_counter()
    converged = solver.solve(xs0, us0, settings.max_iterations, settings.rollout_start)
    elapsed = time.perf_counter() - start
    xs, us = np.array(solver.xs), np.array(solver.us)
    model, data = factory.model, factory.model.createData()
    tips = np.empty((n_nodes + 1, 3))
    rot = np.empty((n_nodes + 1, 3))
    for k, x in enumerate(xs):
        pin.framesForwardKinematics(model, data, x[: model.nq])
        placement = data.oMf[factory.tip_id]
        tips[k] = placement.translation
        rot[k] = pin.log3(factory.r_upright.T @ placement.rotation)
    on_grid = np.column_stack([np.interp(task.t, node_t, tips[:, i]) for i in range(3)])
    rot_grid = np.column_stack([np.interp(task.t, node_t, rot[:, i]) for i in range(3)])
    tip = Trajectory(f"preplanned {task.name}", task.t, on_grid, task.kind)
    if settings.crop_step is not None and settings.crop_step < task.t.size:
        tip = tip.cropped(settings.crop_step)
    # Tilt: angle of the pendulum axis R_up exp3(r) e_z with world z; R_up e_z = e_z, so its
    # z component is exp3(r)[2, 2].
    tilt = np.degrees(np.arccos(np.clip([pin.exp3(r)[2, 2] for r in rot_grid], -1.0, 1.0)))
    states = np.column_stack([np.interp(task.t, node_t, xs[:, i]) for i in range(xs.shape[1])])
    return Preplan(tip, rot_grid, tilt, states, xs, us, elapsed, int(solver.iter),
                   bool(converged), np.array(solver.K))  # fmt: skip
