"""How another tool's joint angles and world frame relate to pacro's (logs and references).

pacro's chain follows the report's files (``shared/reference/wam.md``), in which the shoulder
yaw J1 turns about the base's -z axis. Barrett's DH table and the lab's own URDF/MJCF
(``Flo-Wo/IP2-Pendulum-Acrobatics``, whose evaluation model the real WAM's logs are written in)
turn it about +z, and place the arm in a world rotated by 90 deg about z. Found from the logs:
with J1's sign flipped and the world rotated by -90 deg about z, pacro's forward kinematics equal
the lab model's to machine precision (positions and orientations of the wrist plate, tested),
and the pivot's acceleration along the logged motion follows g x the logged lean of the pole
on the same axes (``pacro validate-log``; without the two changes it does not).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError


@dataclass(frozen=True)
class Conventions:
    """A foreign convention for the arm's joints and the world frame.

    Attributes:
        name: The convention's name (a log format).
        joint_signs: pacro's J1..J4 angle = sign x theirs (also velocities, torques) [-].
        world_yaw: pacro's world = Rz(world_yaw) x theirs (directions, positions) [rad].
        shoulder: Position of the shoulder (J1's origin) in their world frame [m]; with
            pacro's own shoulder it maps positions, not just directions.
        description: One line for pages and summaries.
    """

    name: str
    joint_signs: tuple[float, float, float, float]  # [-]
    world_yaw: float  # [rad]
    shoulder: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m]
    description: str = ""

    def __post_init__(self) -> None:
        if len(self.joint_signs) != 4 or any(s not in (-1.0, 1.0) for s in self.joint_signs):
            raise ParameterError("joint_signs", self.joint_signs, "four values, each +1 or -1")
        if not is_finite(self.world_yaw):
            raise ParameterError("world_yaw", self.world_yaw, "a finite angle [rad]")
        if len(self.shoulder) != 3 or not all(is_finite(v) for v in self.shoulder):
            raise ParameterError("shoulder", self.shoulder, "three finite coordinates [m]")

    @property
    def rotation(self) -> np.ndarray:
        """Rz(world_yaw): their world's vectors into pacro's (3 x 3)."""
        c, s = math.cos(self.world_yaw), math.sin(self.world_yaw)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def joints(self, values: np.ndarray) -> np.ndarray:
        """Their J1..J4 angles, rates or torques (..., 4) in pacro's convention."""
        return np.asarray(values, dtype=float) * np.asarray(self.joint_signs)

    def vectors(self, values: np.ndarray) -> np.ndarray:
        """Their world vectors (..., 3) (directions, offsets) in pacro's world."""
        return np.asarray(values, dtype=float) @ self.rotation.T

    def positions_to_theirs(self, points: np.ndarray, pacro_shoulder: np.ndarray) -> np.ndarray:
        """Pacro world points (..., 3) in their world frame, the shoulders made to coincide."""
        rel = np.asarray(points, dtype=float) - np.asarray(pacro_shoulder, dtype=float)
        return rel @ self.rotation + np.asarray(self.shoulder)


CONVENTIONS: dict[str, Conventions] = {
    "pacro": Conventions("pacro", (1.0, 1.0, 1.0, 1.0), 0.0,
                         description="pacro's own joints and world frame"),
    "lab-wam": Conventions(
        "lab-wam", (-1.0, 1.0, 1.0, 1.0), -0.5 * math.pi, (0.22, 0.14, 2.146),
        description="the lab's WAM (J1 about +z; its world = pacro's rotated +90 deg about z; "
                    "shoulder at (0.22, 0.14, 2.146) m)",
    ),
}  # fmt: skip
"""Known conventions by name."""


def get_conventions(name: str) -> Conventions:
    """The conventions called ``name``.

    Raises:
        UnknownNameError: Listing the valid names.
    """
    try:
        return CONVENTIONS[name]
    except KeyError:
        raise UnknownNameError("conventions", name, CONVENTIONS) from None


LAB_PENDULUM: dict[str, float] = {
    "pendulum_length": 0.4675,  # [m] hinge to tip: 0.0935 m mount + the 0.374 m pole
    "pendulum_mass": 0.1032,  # [kg] the aluminium pole (0.0793) + its mount (0.0239)
    "pendulum_radius": 0.005,  # [m]
}
"""The rig's pendulum as the lab's evaluation model has it (``ModelOptions`` fields).

In the lab's model the hinges sit 0.0325 m above the wrist plate and the 0.374 m pole starts
0.0935 m above them, so the tip is 0.4675 m from the hinges; pacro's pendulum length is
hinge to tip. pacro keeps its 0.055 m from plate to hinges (2.25 cm higher than the lab's).
"""
