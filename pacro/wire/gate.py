"""The gate every received message passes: schema, values, order and age; the rest is counted.

A :class:`Gate` per topic admits a message only if it decodes as the topic's type
(:func:`~pacro.wire.messages.decode`), holds finite values within their ranges, is newer than
the last one admitted (not out of order, not a duplicate) and is not stale. A dropped message
is never applied; its reason is counted in :attr:`Gate.dropped`.

Age without a shared clock: each side stamps with its own run clock, so the gate learns the
offset between the sender's stamps and its own clock as the smallest ``now - stamp`` seen (the
fastest transit) and calls a message stale when it arrives more than ``max_age_s`` later
than that.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from .._numbers import is_finite
from ..exceptions import ParameterError
from .messages import JointReading, MarkerFrame, Message, Status, TorqueCommand, decode

DROP_REASONS: tuple[str, ...] = ("schema", "non-finite", "out of range", "out of order",
                                 "duplicate", "stale")  # fmt: skip
"""Why a gate drops a message, in the order it checks."""

MARKER_REACH = 5.0
"""Markers further than this from the world's origin are out of range [m]."""


@dataclass(frozen=True)
class Bounds:
    """What a value may be, per joint.

    Attributes:
        q_low: Lowest joint positions J1..J4 [rad] (a reading may exceed the joint's range
            by ``margin``).
        q_high: Highest joint positions [rad].
        torque: Largest torque magnitude per joint [N m].
        margin: Tolerance beyond the joint range for a reading [rad].
    """

    q_low: tuple[float, ...]
    q_high: tuple[float, ...]
    torque: tuple[float, ...]
    margin: float = 0.05  # [rad]

    def __post_init__(self) -> None:
        n = len(self.torque)
        if not (len(self.q_low) == len(self.q_high) == n >= 1):
            raise ParameterError("bounds", (len(self.q_low), len(self.q_high), n),
                                 "one value per joint in each")  # fmt: skip
        if not all(is_finite(v) for v in (*self.q_low, *self.q_high, *self.torque)):
            raise ParameterError("bounds", "non-finite", "finite values")
        if any(lo > hi for lo, hi in zip(self.q_low, self.q_high, strict=True)):
            raise ParameterError("bounds.q_low", self.q_low, "at most q_high")
        if any(t <= 0 for t in self.torque) or not (is_finite(self.margin) and self.margin >= 0):
            raise ParameterError("bounds.torque", self.torque, "positive, with margin >= 0")


class Gate:
    """Admits a topic's messages (built once per topic and receiver).

    Args:
        topic: One of :data:`~pacro.wire.messages.TOPICS`.
        bounds: The joints' ranges and torque limits.
        max_age_s: A message later than this beyond the fastest seen is stale [s].
    """

    def __init__(self, topic: str, bounds: Bounds, max_age_s: float = 0.05) -> None:
        if not (is_finite(max_age_s) and max_age_s > 0):
            raise ParameterError("max_age_s", max_age_s, "a positive number of seconds")
        self.topic, self.bounds, self.max_age_s = topic, bounds, float(max_age_s)
        self._low = np.array(bounds.q_low) - bounds.margin
        self._high = np.array(bounds.q_high) + bounds.margin
        self._torque = np.array(bounds.torque)
        self.dropped: Counter[str] = Counter()
        self.admitted = 0
        self.reset()

    def reset(self) -> None:
        """Forget the last stamp and the clock offset (a new run or a restarted sender)."""
        self.last = -np.inf
        self._offset = np.inf

    def admit(self, data: bytes, now: float) -> Message | None:
        """The message in ``data`` received at ``now`` (the receiver's clock, s), or ``None``."""
        try:
            msg = decode(self.topic, data)
        except ParameterError:
            return self._drop("schema")
        reason = self._check(msg)
        if reason:
            return self._drop(reason)
        if msg.stamp < self.last:
            return self._drop("out of order")
        if msg.stamp == self.last:
            return self._drop("duplicate")
        transit = now - msg.stamp
        self._offset = min(self._offset, transit)
        if transit - self._offset > self.max_age_s:
            return self._drop("stale")
        self.last = msg.stamp
        self.admitted += 1
        return msg

    def _drop(self, reason: str) -> None:
        self.dropped[reason] += 1
        return None

    def _check(self, msg: Message) -> str:
        if not is_finite(msg.stamp):
            return "non-finite"
        if isinstance(msg, JointReading):
            if not (np.all(np.isfinite(msg.q)) and np.all(np.isfinite(msg.tau))):
                return "non-finite"
            if np.any(msg.q < self._low) or np.any(msg.q > self._high):
                return "out of range"
            return "out of range" if np.any(np.abs(msg.tau) > self._torque) else ""
        if isinstance(msg, TorqueCommand):
            if not np.all(np.isfinite(msg.tau)):
                return "non-finite"
            return "out of range" if np.any(np.abs(msg.tau) > self._torque) else ""
        if isinstance(msg, MarkerFrame):
            if not np.all(np.isfinite(msg.markers)):
                return "non-finite"
            if len(msg.markers) < 2 or np.any(np.linalg.norm(msg.markers, axis=1) > MARKER_REACH):
                return "out of range"
            return ""
        if isinstance(msg, Status):
            return "" if msg.level in (0, 1, 2) else "out of range"
        return "schema"

    def counts(self) -> dict[str, int]:
        """Dropped messages per reason (every reason, zeros included), and the admitted."""
        return {"admitted": self.admitted, **{r: int(self.dropped[r]) for r in DROP_REASONS}}
