"""What every estimator shares: the contract (:class:`Estimator`), its inputs and counters."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError
from ..models import N_ARM


def check_friction(damping: tuple[float, ...], coulomb: tuple[float, ...],
                   coulomb_velocity: float) -> None:  # fmt: skip
    """Validate an estimator's friction model (per arm joint; ``ParameterError`` if not)."""
    for name, value in (("damping", damping), ("coulomb", coulomb)):
        if len(value) != N_ARM or not all(is_finite(c) and c >= 0 for c in value):
            raise ParameterError(name, value, f"{N_ARM} finite numbers >= 0")
    if not (is_finite(coulomb_velocity) and coulomb_velocity > 0):
        raise ParameterError("coulomb_velocity", coulomb_velocity, "a finite number > 0 [rad/s]")


@dataclass
class EstimatorStats:
    """Counters of an estimator since its reset.

    Attributes:
        joint_updates: Joint readings applied.
        frame_updates: Motion-capture frames applied.
        rejected: Readings or frames rejected by the gate.
        too_old: Frames older than the history (dropped).
        replayed_steps: Steps re-propagated for late frames.
    """

    joint_updates: int = 0
    frame_updates: int = 0
    rejected: int = 0
    too_old: int = 0
    replayed_steps: int = 0


@dataclass(frozen=True)
class Frame:
    """One motion-capture frame of the pole.

    Attributes:
        taken: When it was taken [s].
        direction: The pole's measured unit direction in the world, pivot to tip.
        hinges: The two hinge angles it gives at the arm's joint reading then [rad].
        arrives: When it reaches the estimator [s] (taken + latency; ``nan``: unknown).
    """

    taken: float
    direction: np.ndarray
    hinges: np.ndarray
    arrives: float = float("nan")


class Estimator(ABC):
    """The whole contract of a state estimator: what the rig's loop calls, and when.

    An estimator is built once for a model and a loop period ``dt`` and then driven, at every
    loop step ``k`` (time ``t0 + k dt``), in this order:

    1. :meth:`predict` (from step 1 on): advance one step of ``dt`` under the torques last
       given to :meth:`apply`; an estimator that integrates between readings at their own
       times (:attr:`uneven`, the lab's observer) is instead advanced to each frame's
       arrival (:attr:`Frame.arrives`) before that frame, and to the step's time before the
       joints;
    2. :meth:`update_joints` with the arm's encoder reading taken at this step;
    3. :meth:`update_capture` with every motion-capture frame delivered by now, oldest first;
       a frame carries the instant it was taken (:attr:`Frame.taken`), which may lie in the
       past (latency): how it is used is the estimator's (the EKF applies it at its own
       instant and re-propagates; the lab's observer applies it on arrival);
    4. :attr:`state` is read by the controller, :attr:`unmodelled_torque` by the
       disturbance compensation, :attr:`armature` by a controller that adapts its model;
    5. :meth:`apply` with the torques commanded to act from now.

    :meth:`reset` starts again at a known state. Implementations keep their arrays between
    steps (no allocation in the loop) and count what they did in :attr:`stats`.

    Attributes:
        n: Joints of the model (arm, then the two hinges).
        z: The estimate ``(q, v, d, ...)``: positions [rad], velocities [rad/s], a torque
            disturbance per arm joint [N m], then what an estimator adds of its own.
        t: Time of the estimate [s].
        stats: Counters since the last reset.
    """

    n: int
    z: np.ndarray
    t: float
    stats: EstimatorStats
    uneven: bool = False
    """It integrates to each reading's own time: :meth:`predict` takes that time."""

    @abstractmethod
    def reset(self, x0: np.ndarray, t0: float = 0.0, u0: np.ndarray | None = None) -> None:
        """Start at state ``x0 = (q, v)`` at time ``t0`` [s], torque ``u0`` acting."""

    @abstractmethod
    def apply(self, u: np.ndarray) -> None:
        """The arm torques commanded to act from now until the next step [N m]."""

    @abstractmethod
    def predict(self, t: float | None = None) -> None:
        """Advance the estimate one step of ``dt``, or to time ``t`` [s] (:attr:`uneven`)."""

    @abstractmethod
    def update_joints(self, q_arm: np.ndarray) -> bool:
        """Apply the arm's encoder reading taken now [rad]; False if it was rejected."""

    @abstractmethod
    def update_frame(self, hinges: np.ndarray, t_taken: float) -> bool:
        """Apply a frame's two hinge angles [rad] taken at ``t_taken`` [s]."""

    def update_capture(self, frame: Frame) -> bool:
        """Apply a motion-capture frame (by default: its hinge angles at its time stamp)."""
        return self.update_frame(frame.hinges, frame.taken)

    @property
    def covariance(self) -> np.ndarray | None:
        """Covariance of :attr:`z` (``None``: the estimator keeps none)."""
        return None

    @property
    def unmodelled_torque(self) -> np.ndarray:
        """What acts on the arm beside the command, as far as the estimator knows [N m].

        The loop subtracts it from the commands (``SensingSettings.compensate_disturbance``).
        By default the estimated disturbance.
        """
        return self.disturbance

    @property
    def armature(self) -> np.ndarray:
        """The estimated rotor inertia of the arm joints beyond the model's [kg m^2].

        A view; empty when the estimator learns none. A controller that solves online takes
        it into its own model (``adapt_inertia``).
        """
        return self.z[:0]

    @property
    def state(self) -> np.ndarray:
        """The estimated ``(q, v)`` now (a view)."""
        return self.z[: 2 * self.n]

    @property
    def disturbance(self) -> np.ndarray:
        """The estimated torque disturbance on each arm joint [N m] (a view)."""
        return self.z[2 * self.n : 2 * self.n + N_ARM]


@dataclass(frozen=True)
class EstimatorInputs:
    """What the rig knows when it builds an estimator (the registry's builders take this).

    Nothing here comes from the plant: the model is the controller's, the noise levels the
    estimator's own tuning, the friction what the user told the estimator to model.

    Attributes:
        model: The controller's Pinocchio model (arm and pendulum).
        dt: Loop period [s].
        joint_noise: Standard deviation of a joint reading the estimator assumes [rad].
        frame_noise: Standard deviation of a frame's hinge angle it assumes [rad].
        damping: Viscous friction to model per arm joint [N m s/rad].
        coulomb: Coulomb friction to model per arm joint [N m].
        disturbance_rate: Random-walk intensity of the torque disturbance the estimator
            assumes (``None``: its own default) [N m / s^0.5].
        frame_bias: Standard deviation of a bias of the frames' pole direction the estimator
            learns (0: none) [rad].
        armature: Standard deviation of the rotor inertia beyond the model's the estimator
            learns per arm joint (0: none) [kg m^2].
    """

    model: object
    dt: float  # [s]
    joint_noise: float  # [rad]
    frame_noise: float  # [rad]
    damping: tuple[float, ...] = (0.0,) * N_ARM  # [N m s/rad]
    coulomb: tuple[float, ...] = (0.0,) * N_ARM  # [N m]
    disturbance_rate: float | None = None  # [N m / s^0.5]
    frame_bias: float = 0.0  # [rad]
    armature: float = 0.0  # [kg m^2]
