"""Optimal-control problems of the WAM + pendulum in Crocoddyl, with updatable references."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, replace

import crocoddyl
import numpy as np
import pinocchio as pin

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from ..models import N_ARM
from .actuation import ACTUATIONS, make_actuation
from .barriers import ActivationModelLogBarrier, LogBarrier

TIP_FRAME = "pendulum_tip"
PIVOT_FRAME = "pendulum_base"
JOINT_BARRIERS = ("log", "quadratic", "none")
CONTROL_REFERENCES = ("gravity", "zero")


SMOOTH_ACCELERATION = 1e-4  # [s^4/rad^2]
SMOOTH_UPRIGHT = 100.0  # [1/rad^2]
SMOOTH_TERMINAL_UPRIGHT = 100.0  # [1/rad^2]


@dataclass(frozen=True)
class CostWeights:
    """Weights of the cost terms (running terms are integrated over each node's dt).

    Attributes:
        tip: Tip position tracking [1/m^2].
        upright: Pendulum tilt from world z (rotation-vector x, y components) [1/rad^2].
        yaw: Rotation of the pendulum about its own axis (same residual, z component) [1/rad^2].
        arm_posture: Arm joint positions about the initial configuration [1/rad^2].
        arm_velocity: Arm joint velocities [s^2/rad^2].
        pendulum_velocity: Pendulum hinge velocities [s^2/rad^2].
        control: Arm torques about the initial gravity torques [1/(N m)^2].
        joint_limits: Weight of the joint-limit barrier [-].
        angle_barrier: Weight of PMPC's clipped angle barrier [1/rad^2].
        terminal_tip: Terminal tip weight [1/m^2].
        terminal_upright: Terminal tilt weight [1/rad^2].
        terminal_velocity: Terminal weight on all joint velocities [s^2/rad^2].
        terminal_plan: PMPC: terminal weight on the distance to the preplanned state at the end
            of the horizon (information beyond the horizon; 0: off) [-].
        acceleration: Joint accelerations (arm and hinges) of every running node about a
            reference: the preplanned accelerations in PMPC's online problem, zero elsewhere
            (0: off) [s^4/rad^2]. A correction costs in proportion to the square of its
            frequency, so the ringing that cheap torques allow is damped while slow motion
            stays nearly free.
        pendulum_posture: Hinge angles about the initial ones (running nodes) [1/rad^2].
        terminal_posture: All joint positions about the initial ones, at the terminal
            node [1/rad^2].
    """

    tip: float = 5e3
    upright: float = 1e3
    yaw: float = 1.0
    arm_posture: float = 1.0
    arm_velocity: float = 1.0
    pendulum_velocity: float = 1.0
    control: float = 1e-3
    joint_limits: float = 1.0
    angle_barrier: float = 0.0
    terminal_tip: float = 5e3
    terminal_upright: float = 1e4
    terminal_velocity: float = 10.0
    terminal_plan: float = 0.0
    acceleration: float = 0.0
    pendulum_posture: float = 0.0
    terminal_posture: float = 0.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (is_finite(value) and value >= 0):
                raise ParameterError(f"weights.{name}", value, "a finite number >= 0")

    @classmethod
    def setpoint(cls) -> CostWeights:
        """Plain MPC on a step target: balance first, approach the setpoint gently."""
        return cls()

    @classmethod
    def tracking(cls) -> CostWeights:
        """Smooth references (PMPC's preplanned path, circles, spirals): track tightly.

        A high tip weight and light velocity penalties avoid the lag that velocity costs cause
        on a moving target; the clipped barrier keeps the tilt within the preplanned profile and
        the terminal pull towards the preplanned state brings in what lies beyond the horizon.
        """
        return cls(
            tip=5e4,
            terminal_tip=5e4,
            arm_velocity=0.1,
            pendulum_velocity=0.1,
            terminal_velocity=1.0,
            angle_barrier=1e4,
            terminal_plan=100.0,
        )

    @classmethod
    def smooth_setpoint(cls) -> CostWeights:
        """The fast strategy's offline plan to a setpoint: :meth:`setpoint` plus acceleration.

        Plain MPC on a setpoint keeps :meth:`setpoint`: an acceleration cost about zero slows
        its approach.
        """
        return replace(cls.setpoint(), acceleration=SMOOTH_ACCELERATION)

    @classmethod
    def smooth_tracking(cls) -> CostWeights:
        """The fast strategy's tracking preset: :meth:`tracking`, smooth and tilt-tolerant.

        Adds the acceleration cost and lowers the tilt weights (running 1e3 -> 100, terminal
        1e4 -> 100): a path is followed by tilting the pendulum; a heavy tilt cost, at the
        end of the horizon above all, makes the optimum buy uprightness with fast arm
        motion, torques that switch between the limits in bursts (the clipped angle
        barrier still bounds PMPC's tilt by the plan's). Measured on the default circle
        and spiral in ``benchmarks/results/ablations/README.md`` and on experiment 1's PMPC
        grid in ``benchmarks/results/experiments/exp1_pmpc_fast_default/comparison.md``.
        """
        return replace(
            cls.tracking(),
            acceleration=SMOOTH_ACCELERATION,
            upright=SMOOTH_UPRIGHT,
            terminal_upright=SMOOTH_TERMINAL_UPRIGHT,
        )


@dataclass(frozen=True)
class ProblemSettings:
    """How the problem is formulated.

    Attributes:
        actuation: ``"selection"`` (4 inputs), ``"full"`` (6 inputs, hinge bounds 0) or
            ``"penalized"`` (6 inputs, hinge inputs penalised by ``hinge_penalty``).
        hinge_penalty: Weight on the hinge inputs of ``"penalized"`` [1/(N m)^2].
        joint_barrier: Joint-limit barrier: ``"log"`` (relaxed log barrier), ``"quadratic"``
            (Crocoddyl's clipped quadratic) or ``"none"``.
        barrier_beta: Sharpness of the log barrier [-].
        barrier_delta: Relaxation slack of the log barrier [rad].
        limit_margin: The quadratic barrier starts this far inside the limits [rad].
        torque_margin: Share of each torque limit that plans keep free: they are solved
            with bounds of (1 - margin) x limit, so the MPC has room to correct what the
            plan did not foresee; the actuators still get the full limit [-].
        weights: Cost weights.
        control_reference: What the control cost pulls the torques towards: ``gravity``
            (the initial posture's gravity torques) or ``zero`` (the lab's LQR plan).
        threads: Threads Crocoddyl evaluates the nodes with (OpenMP; at most the cores of the
            process, and 1 with a Python-derived model). Results do not depend on it. Left to
            OpenMP, an all-native problem takes every core, which collapses when the process
            is later pinned to fewer, so it is always set.
    """

    actuation: str = "penalized"
    hinge_penalty: float = 1e8
    joint_barrier: str = "quadratic"
    barrier_beta: float = 10.0
    barrier_delta: float = 0.05  # [rad]
    limit_margin: float = 0.05  # [rad]
    torque_margin: float = 0.0  # [-]
    weights: CostWeights = field(default_factory=CostWeights)
    threads: int = 1
    control_reference: str = "gravity"

    def __post_init__(self) -> None:
        if self.control_reference not in CONTROL_REFERENCES:
            raise UnknownNameError("control reference", self.control_reference,
                                   CONTROL_REFERENCES)  # fmt: skip
        if not (isinstance(self.threads, int) and self.threads >= 1):
            raise ParameterError("threads", self.threads, "an integer >= 1")
        if self.actuation not in ACTUATIONS:
            raise UnknownNameError("actuation", self.actuation, ACTUATIONS)
        if self.joint_barrier not in JOINT_BARRIERS:
            raise UnknownNameError("joint barrier", self.joint_barrier, JOINT_BARRIERS)
        if not (is_finite(self.torque_margin) and 0 <= self.torque_margin < 1):
            raise ParameterError("torque_margin", self.torque_margin, "in [0, 1)")
        for name in ("barrier_beta", "barrier_delta", "limit_margin", "hinge_penalty"):
            value = getattr(self, name)
            if not (is_finite(value) and value > 0):
                raise ParameterError(name, value, "a finite number > 0")


def upright_rotation(rotation: np.ndarray) -> np.ndarray:
    """The rotation closest to ``rotation`` whose z axis is the world z axis."""
    z = rotation[:, 2]
    axis = np.cross(z, np.array([0.0, 0.0, 1.0]))
    s, c = np.linalg.norm(axis), float(z[2])
    if s < 1e-12:
        return rotation.copy()
    return pin.exp3(axis / s * math.atan2(s, c)) @ rotation


@dataclass
class NodeHandles:
    """References that change along a task, kept to update nodes without rebuilding them.

    Attributes:
        tip: Tip-translation residual of each node (running nodes, then the terminal one).
        angle: Clipped angle-barrier activation of each running node (PMPC only), else empty.
        plan: Terminal state residual towards the preplanned state (PMPC with a
            ``terminal_plan`` weight), else ``None``.
        acceleration: Joint-acceleration residual of each running node (with an
            ``acceleration`` weight), else empty; references default to zero.
    """

    tip: list = field(default_factory=list)
    angle: list = field(default_factory=list)
    plan: object = None
    acceleration: list = field(default_factory=list)


class ProblemFactory:
    """Builds Crocoddyl shooting problems of one robot and task family.

    Args:
        model: Pinocchio model (joint order: 4 arm joints, then the 2 hinges).
        x0: Initial state (used for the posture, the upright reference and gravity torques).
        torque_limits: Arm torque limits of the actuators [N m] (plans use
            ``(1 - settings.torque_margin)`` of them).
        settings: Formulation.
    """

    def __init__(self, model: pin.Model, x0: np.ndarray, torque_limits: np.ndarray,
                 settings: ProblemSettings) -> None:  # fmt: skip
        self.model = model
        self.settings = settings
        self.state = crocoddyl.StateMultibody(model)
        self.actuation = make_actuation(settings.actuation, self.state, N_ARM)
        self.nu = self.actuation.nu
        self.x0 = np.asarray(x0, dtype=float).copy()
        self.tip_id = model.getFrameId(TIP_FRAME)
        data = model.createData()
        q0 = self.x0[: model.nq]
        pin.framesForwardKinematics(model, data, q0)
        self.r_upright = upright_rotation(data.oMf[self.tip_id].rotation)
        gravity = pin.computeGeneralizedGravity(model, data, q0)
        self.u_ref = gravity[: self.nu].copy()
        self.u_ref[N_ARM:] = 0.0  # hinge inputs (full/penalized actuation) are never applied
        # What the control cost pulls the torques towards: the initial gravity torques, or
        # zero (the lab's LQR plan).
        self.control_reference = self.u_ref if settings.control_reference == "gravity" else \
            np.zeros(self.nu)  # fmt: skip
        self.torque_limits = np.asarray(torque_limits, dtype=float).copy()
        limits = (1.0 - settings.torque_margin) * self.torque_limits
        hinge_bound = 1.0 if settings.actuation == "penalized" else 0.0  # [N m], never reached
        self.u_lb = np.concatenate([-limits, np.full(self.nu - N_ARM, -hinge_bound)])
        self.u_ub = -self.u_lb
        # Python-derived models (selection actuation, log barrier) switch Crocoddyl's
        # multithreading off; more threads than cores slow OpenMP down tenfold and more.
        native = settings.actuation != "selection" and settings.joint_barrier != "log"
        self.threads = min(settings.threads, len(os.sched_getaffinity(0))) if native else 1

    # -- cost terms -------------------------------------------------------------------------
    def _rotation_residual(self):
        return crocoddyl.ResidualModelFrameRotation(self.state, self.tip_id, self.r_upright,
                                                    self.nu)  # fmt: skip

    def _joint_limit_cost(self):
        s, model = self.settings, self.model
        residual = crocoddyl.ResidualModelState(self.state, np.zeros(self.state.nx), self.nu)
        nx = self.state.nx
        lo = np.full(nx, -np.inf)
        hi = np.full(nx, np.inf)
        lo[:N_ARM] = model.lowerPositionLimit[:N_ARM]
        hi[:N_ARM] = model.upperPositionLimit[:N_ARM]
        if s.joint_barrier == "log":
            barrier = LogBarrier(tuple(lo), tuple(hi), s.barrier_beta, delta=s.barrier_delta)
            activation = ActivationModelLogBarrier(barrier)
        else:
            lo[:N_ARM] += s.limit_margin
            hi[:N_ARM] -= s.limit_margin
            big = 1e10  # Crocoddyl's bounds must be finite to be clipped
            activation = crocoddyl.ActivationModelQuadraticBarrier(
                crocoddyl.ActivationBounds(np.maximum(lo, -big), np.minimum(hi, big))
            )
        return crocoddyl.CostModelResidual(self.state, activation, residual)

    def _costs(self, terminal: bool, with_angle_barrier: bool, velocity_penalty: float):
        w = self.settings.weights
        state, nu, nv = self.state, self.nu, self.model.nv
        costs = crocoddyl.CostModelSum(state, nu)
        tip = crocoddyl.ResidualModelFrameTranslation(state, self.tip_id, np.zeros(3), nu)
        costs.addCost(
            "tip", crocoddyl.CostModelResidual(state, tip), w.terminal_tip if terminal else w.tip
        )
        w_upright = w.terminal_upright if terminal else w.upright
        if w.upright > 0:
            upright = crocoddyl.CostModelResidual(
                state,
                crocoddyl.ActivationModelWeightedQuad(
                    np.array([1.0, 1.0, w.yaw / max(w.upright, 1e-12)])
                ),
                self._rotation_residual(),
            )
            costs.addCost("upright", upright, w_upright)
        elif w.yaw > 0 and not terminal:  # no tilt cost (PMPC's report formulation): yaw only
            yaw = crocoddyl.CostModelResidual(
                state, crocoddyl.ActivationModelWeightedQuad(np.array([0.0, 0.0, 1.0])),
                self._rotation_residual(),
            )  # fmt: skip
            costs.addCost("yaw", yaw, w.yaw)
        xw = np.zeros(2 * nv)
        if not terminal:
            xw[:N_ARM] = w.arm_posture
            xw[N_ARM:nv] = w.pendulum_posture
            xw[nv : nv + N_ARM] = w.arm_velocity + velocity_penalty
            xw[nv + N_ARM :] = w.pendulum_velocity
        else:
            xw[:nv] = w.terminal_posture
            xw[nv:] = w.terminal_velocity
        plan = None
        if terminal and with_angle_barrier and w.terminal_plan > 0:
            plan = crocoddyl.ResidualModelState(state, self.x0, nu)
            costs.addCost("plan", crocoddyl.CostModelResidual(state, plan), w.terminal_plan)
        posture = crocoddyl.ResidualModelState(state, self.x0, nu)
        costs.addCost(
            "state",
            crocoddyl.CostModelResidual(state, crocoddyl.ActivationModelWeightedQuad(xw), posture),
            1.0,
        )
        angle = None
        if not terminal:
            control = crocoddyl.ResidualModelControl(state, self.control_reference)
            uw = np.ones(nu)
            if self.settings.actuation == "penalized":
                uw[N_ARM:] = self.settings.hinge_penalty / max(w.control, 1e-12)
            costs.addCost(
                "control",
                crocoddyl.CostModelResidual(
                    state, crocoddyl.ActivationModelWeightedQuad(uw), control
                ),
                w.control,
            )
            if self.settings.joint_barrier != "none" and w.joint_limits > 0:
                costs.addCost("joint_limits", self._joint_limit_cost(), w.joint_limits)
            if with_angle_barrier:
                angle = crocoddyl.ActivationModelWeightedQuadraticBarrier(
                    crocoddyl.ActivationBounds(-np.ones(3), np.ones(3)), np.array([1.0, 1.0, 0.0])
                )
                costs.addCost(
                    "angle_barrier",
                    crocoddyl.CostModelResidual(state, angle, self._rotation_residual()),
                    w.angle_barrier,
                )
        return costs, tip, angle if angle is not None else plan  # fmt: skip

    def _add_acceleration_cost(self, costs):
        """Add the joint-acceleration cost to a running node's sum; returns its residual."""
        residual = crocoddyl.ResidualModelJointAcceleration(
            self.state, np.zeros(self.model.nv), self.nu
        )
        costs.addCost("acceleration", crocoddyl.CostModelResidual(self.state, residual),
                      self.settings.weights.acceleration)  # fmt: skip
        return residual

    def _node(self, dt: float, terminal: bool, with_angle_barrier: bool, velocity_penalty: float):
        costs, tip, angle = self._costs(terminal, with_angle_barrier, velocity_penalty)
        acceleration = None
        if not terminal and self.settings.weights.acceleration > 0:
            acceleration = self._add_acceleration_cost(costs)
        dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(self.state, self.actuation, costs)
        node = crocoddyl.IntegratedActionModelEuler(dam, 0.0 if terminal else dt)
        # The integrated model copies the bounds at construction and the DAM takes them from the
        # wrong joints when nu < nv: set them here, on the model the solver sees.
        node.u_lb, node.u_ub = self.u_lb, self.u_ub
        return node, tip, angle, acceleration

    def build(self, n_nodes: int, dt: float | list[float], *, with_angle_barrier: bool = False,
              velocity_penalty: float = 0.0,
              ) -> tuple[crocoddyl.ShootingProblem, NodeHandles]:  # fmt: skip
        """A shooting problem of ``n_nodes`` running nodes and a terminal node.

        Args:
            n_nodes: Number of running nodes.
            dt: Node duration [s], or one duration per node.
            with_angle_barrier: Add PMPC's clipped angle barrier to the running nodes.
            velocity_penalty: Extra weight on the arm joint velocities.

        Returns:
            (problem, handles) with the tip references set to zero.
        """
        if n_nodes < 1:
            raise ParameterError("nodes", n_nodes, "an integer >= 1")
        dts = [float(dt)] * n_nodes if np.isscalar(dt) else [float(d) for d in dt]
        if len(dts) != n_nodes or not all(is_finite(d) and d > 0 for d in dts):
            raise ParameterError("dt", dt, f"a duration > 0 or {n_nodes} of them")
        handles = NodeHandles()
        running = []
        for node_dt in dts:
            node, tip, angle, acceleration = self._node(node_dt, False, with_angle_barrier,
                                                        velocity_penalty)  # fmt: skip
            running.append(node)
            handles.tip.append(tip)
            if angle is not None:
                handles.angle.append(angle)
            if acceleration is not None:
                handles.acceleration.append(acceleration)
        terminal, tip, handles.plan, _ = self._node(dts[-1], True, with_angle_barrier, 0.0)
        handles.tip.append(tip)
        problem = crocoddyl.ShootingProblem(self.x0.copy(), running, terminal)
        # Once any Python-derived model exists in the process, Crocoddyl runs single-threaded
        # (and warns on stderr if nthreads is set): only set it where it differs.
        if problem.nthreads != self.threads:
            problem.nthreads = self.threads
        return problem, handles

    def tip_position(self, x: np.ndarray) -> np.ndarray:
        """Tip position of a state (allocates a Data: not for the control loop)."""
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, x[: self.model.nq])
        return data.oMf[self.tip_id].translation.copy()
