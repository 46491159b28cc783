"""Named initial configurations: the report's (Table I) and the lab rig's."""

from __future__ import annotations

from dataclasses import dataclass

from .._numbers import is_finite
from ..exceptions import ParameterError, UnknownNameError
from .wam import MOUNTS


@dataclass(frozen=True)
class Configuration:
    """A named initial configuration.

    Attributes:
        name: Configuration name.
        mount: Base mount it belongs to.
        q: Joint positions (4 arm joints, then pendulum_x, pendulum_y) [rad].
    """

    name: str
    mount: str
    q: tuple[float, float, float, float, float, float]  # [rad]

    def __post_init__(self) -> None:
        if self.mount not in MOUNTS:
            raise UnknownNameError("mount", self.mount, MOUNTS)
        if len(self.q) != 6 or not all(is_finite(v) for v in self.q):
            raise ParameterError(f"configuration {self.name}.q", self.q, "six finite angles")


CONFIGURATIONS: dict[str, Configuration] = {
    c.name: c
    for c in (
        Configuration("standard", "standard", (0.0, -0.3, 0.0, 0.3, 0.0, 0.0)),
        Configuration("standard-angled", "standard", (0.0, -1.7, 0.0, 1.7, 0.0, 0.0)),
        Configuration("rotated", "rotated", (0.0, -0.78, 0.0, 2.37, 0.0, 0.0)),
        Configuration("human-like", "rotated", (0.0, -1.6, 1.55, 1.6, 0.0, 1.55)),
        # The real rig's hold posture (logs in shared/data/lab-real-wam): in pacro's frames the
        # pendulum is upright at zero hinge angles there on the standard mount only.
        Configuration("lab", "standard", (0.0, -1.3, 0.0, 1.3, 0.0, 0.0)),
    )
}

REPORT_CONFIGURATIONS: tuple[str, ...] = ("standard", "standard-angled", "rotated", "human-like")
"""The report's Table I: the configurations its grids (and pacro's sweeps by default) use."""


def get_configuration(name: str) -> Configuration:
    """The configuration called ``name``.

    Raises:
        UnknownNameError: Listing the valid names.
    """
    try:
        return CONFIGURATIONS[name]
    except KeyError:
        raise UnknownNameError("configuration", name, CONFIGURATIONS) from None


def configurations_for(mount: str) -> tuple[Configuration, ...]:
    """The configurations that use ``mount``, in Table I order."""
    if mount not in MOUNTS:
        raise UnknownNameError("mount", mount, MOUNTS)
    return tuple(c for c in CONFIGURATIONS.values() if c.mount == mount)
