"""The messages between a robot and pacro's controller, and the link that carries them.

:mod:`~pacro.wire.messages` (ROS 2 layouts in CDR), :mod:`~pacro.wire.gate` (what is admitted,
what is dropped and why) and :mod:`~pacro.wire.transport` (Eclipse Zenoh, loopback unless
asked). ``pacro robot`` and ``pacro serve`` speak it; so can a real robot's driver.
"""

from .gate import DROP_REASONS, Bounds, Gate
from .messages import (
                       JOINTS,
                       TOPICS,
                       JointReading,
                       MarkerFrame,
                       Status,
                       TorqueCommand,
                       decode,
                       encode,
                       message_definition,
                       type_hash,
                       warm_up,
)
from .transport import CALLBACKS, DEFAULT_PORT, Link, LinkError, LinkSettings, middleware_threads

__all__ = [
    "CALLBACKS",
    "DEFAULT_PORT",
    "DROP_REASONS",
    "JOINTS",
    "TOPICS",
    "Bounds",
    "Gate",
    "JointReading",
    "Link",
    "LinkError",
    "LinkSettings",
    "MarkerFrame",
    "Status",
    "TorqueCommand",
    "decode",
    "encode",
    "message_definition",
    "middleware_threads",
    "type_hash",
    "warm_up",
]
