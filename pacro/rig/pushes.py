"""Pushes on the robot and the actuation delay: the disturbances of a run."""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from .._vocabulary import option
from ..exceptions import ParameterError, UnknownNameError
from .settings import _finite

PUSH_BODIES: tuple[str, ...] = ("tip", "forearm")
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class Push:
    """An impulse on the robot: a constant force over ``duration`` seconds.

    Attributes:
        time: Start [s].
        impulse: Force x duration [N s].
        axis: World direction ``x``, ``y``, ``z`` (``-x`` ...).
        body: ``"tip"`` (at the pendulum tip) or ``"forearm"`` (at its centre of mass).
        duration: How long the force acts [s].
    """

    time: float  # [s]
    impulse: float  # [N s]
    axis: str = "x"
    body: str = "tip"
    duration: float = 0.01  # [s]

    def __post_init__(self) -> None:
        _finite("push time", self.time, 0.0)
        _finite("push impulse", self.impulse)
        _finite("push duration", self.duration, 0.0, strict=True)
        if self.axis.lstrip("+-") not in _AXES:
            raise UnknownNameError("push axis", self.axis, ("x", "y", "z", "-x", "-y", "-z"))
        if self.body not in PUSH_BODIES:
            raise UnknownNameError("push body", self.body, PUSH_BODIES)

    @classmethod
    def parse(cls, text: str) -> Push:
        """A push from ``TIME,IMPULSE,AXIS[,BODY]``, e.g. ``1.0,0.2,x`` (the ``--push`` form).

        Raises:
            ParameterError: Not of that form, or a value out of range.
        """
        parts = [p.strip() for p in text.split(",")]
        if len(parts) not in (3, 4):
            raise ParameterError("push", text, "TIME,IMPULSE,AXIS[,BODY], e.g. 1.0,0.2,x")
        try:
            time, impulse = float(parts[0]), float(parts[1])
        except ValueError:
            raise ParameterError("push", text, "TIME and IMPULSE numbers") from None
        return cls(time, impulse, parts[2], *(parts[3:] or ["tip"]))

    @property
    def direction(self) -> np.ndarray:
        """Unit vector of the force."""
        sign = -1.0 if self.axis.startswith("-") else 1.0
        return sign * np.array(_AXES[self.axis.lstrip("+-")])


@dataclass(frozen=True)
class Disturbances:
    """Delay and pushes (the entries below are also the run commands' ``--help``).

    Attributes:
        delay_steps: Torques applied this many 2 ms steps late.
        pushes: Impulse [N s] at time T [s] along x|y|z|-x|.. on tip|forearm (repeatable).
    """

    delay_steps: int = 0
    pushes: tuple[Push, ...] = field(default=(), metadata=option(
        flag="push", multiple=True, metavar="T,IMPULSE,AXIS[,BODY]",
        parse=lambda text: Push.parse(text)))

    def __post_init__(self) -> None:
        if not (isinstance(self.delay_steps, int) and self.delay_steps >= 0):
            raise ParameterError("delay_steps", self.delay_steps, "an integer >= 0")


def push_schedule(mj_model: mujoco.MjModel, pushes: tuple[Push, ...], steps: int
                   ) -> list[tuple[int, int, int, np.ndarray, bool]]:  # fmt: skip
    """(first step, end step, body id, force [N], at the tip) per push; sum F dt = impulse."""
    dt = float(mj_model.opt.timestep)
    out = []
    for p in pushes:
        first = int(round(p.time / dt))
        n = max(1, int(round(p.duration / dt)))
        body = mj_model.body("pendulum" if p.body == "tip" else "forearm_link").id
        out.append((first, min(first + n, steps), body, p.impulse / (n * dt) * p.direction,
                    p.body == "tip"))  # fmt: skip
    return out
