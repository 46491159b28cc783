"""The messages between the robot and the controller, in ROS 2's layouts (CDR, no ROS needed).

Four topics, each one ROS 2 message type (:data:`TOPICS`), serialised to CDR by ``rosbags``
so that a ROS 2 node reading those types decodes them as they are:

- ``joint_states`` (robot -> controller, every 2 ms): ``sensor_msgs/msg/JointState``, the arm's
  encoder positions [rad] and the torques it applied [N m], stamped when read;
- ``markers`` (robot -> controller, 120 Hz): ``geometry_msgs/msg/PoseArray``, the pole's
  markers as the capture system measured them [m] (the poses' positions), stamped when the
  frame was *taken*, delivered when the capture system delivers it (its latency);
- ``joint_commands`` (controller -> robot): ``sensor_msgs/msg/JointState``, the torques to hold
  [N m] in ``effort``, stamped with the reading they answer (the robot measures its own
  measurement-to-torque latency from it);
- ``status`` (both ways): ``diagnostic_msgs/msg/DiagnosticStatus``, what a side is doing and why
  (level 0 ok, 1 warn, 2 error; ``name`` the side, ``message`` the state, ``values`` the reasons).

pacro's side of each is a small frozen dataclass (:class:`JointReading`, :class:`MarkerFrame`,
:class:`TorqueCommand`, :class:`Status`); :func:`encode` and :func:`decode` turn them into and
out of CDR bytes. A stamp is seconds on the sender's run clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..exceptions import ParameterError

JOINTS: tuple[str, ...] = ("wam_j1", "wam_j2", "wam_j3", "wam_j4")
"""The arm's joints, as every joint message names them."""


@dataclass(frozen=True)
class JointReading:
    """The arm's encoders at one 2 ms tick (robot -> controller).

    Attributes:
        stamp: When read, on the robot's run clock [s].
        q: Joint positions, J1..J4 [rad].
        tau: Torques the robot applied over the step before [N m].
    """

    stamp: float
    q: np.ndarray
    tau: np.ndarray


@dataclass(frozen=True)
class MarkerFrame:
    """One motion-capture frame of the pole's markers (robot -> controller).

    Attributes:
        stamp: When taken, on the robot's run clock [s] (it arrives later: the latency).
        markers: The visible markers as measured, N x 3, in the world [m].
        ids: Which of the model's markers each row is (marker i is site ``marker_i``).
    """

    stamp: float
    markers: np.ndarray
    ids: tuple[int, ...]


@dataclass(frozen=True)
class TorqueCommand:
    """Torques to apply and hold until the next command (controller -> robot).

    Attributes:
        stamp: The stamp of the joint reading these torques answer [s].
        tau: Torques J1..J4 [N m].
    """

    stamp: float
    tau: np.ndarray


@dataclass(frozen=True)
class Status:
    """What one side is doing (both ways; also a heartbeat).

    Attributes:
        stamp: On the sender's run clock [s].
        side: ``robot`` or ``controller``.
        state: E.g. ``waiting``, ``running``, ``safe-hold``, ``stopped``.
        level: 0 ok, 1 warning, 2 error (ROS 2's DiagnosticStatus levels).
        reason: Why, in one line ("" when nothing is wrong).
    """

    stamp: float
    side: str
    state: str
    level: int = 0
    reason: str = ""


Message = JointReading | MarkerFrame | TorqueCommand | Status

TOPICS: dict[str, tuple[str, type]] = {
    "joint_states": ("sensor_msgs/msg/JointState", JointReading),
    "markers": ("geometry_msgs/msg/PoseArray", MarkerFrame),
    "joint_commands": ("sensor_msgs/msg/JointState", TorqueCommand),
    "status": ("diagnostic_msgs/msg/DiagnosticStatus", Status),
}
"""Topic -> (ROS 2 message type, pacro's message class)."""


@cache
def typestore():
    """ROS 2 Jazzy's message definitions (``rosbags``: no ROS installation needed)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def type_hash(topic: str) -> str:
    """The ROS 2 type hash (``RIHS01_...``, REP 2011) of a topic's message type."""
    return typestore().hash_rihs01(TOPICS[topic][0])


def message_definition(topic: str) -> str:
    """The topic's message definition text (MCAP's ``ros2msg`` schema)."""
    return typestore().generate_msgdef(TOPICS[topic][0])[0]


def _time(ts, stamp: float):
    sec = math.floor(stamp)
    return ts.types["builtin_interfaces/msg/Time"](sec=int(sec),
                                                   nanosec=int(round((stamp - sec) * 1e9)))


def _header(ts, stamp: float, frame: str = "world"):
    return ts.types["std_msgs/msg/Header"](stamp=_time(ts, stamp), frame_id=frame)


def _seconds(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def encode(topic: str, message: Message) -> bytes:
    """``message`` as the CDR bytes of the topic's ROS 2 type.

    Raises:
        ParameterError: Unknown topic, or a message of another topic's class.
    """
    if topic not in TOPICS:
        raise ParameterError("topic", topic, f"one of {', '.join(TOPICS)}")
    typename, cls = TOPICS[topic]
    if not isinstance(message, cls):
        raise ParameterError("message", type(message).__name__, f"a {cls.__name__} on {topic}")
    ts = typestore()
    t = ts.types
    if isinstance(message, JointReading | TorqueCommand):
        q = message.q if isinstance(message, JointReading) else np.zeros(0)
        msg = t[typename](header=_header(ts, message.stamp), name=list(JOINTS),
                          position=np.asarray(q, dtype=float), velocity=np.zeros(0),
                          effort=np.asarray(message.tau, dtype=float))  # fmt: skip
    elif isinstance(message, MarkerFrame):
        pose, point, quat = (t["geometry_msgs/msg/Pose"], t["geometry_msgs/msg/Point"],
                             t["geometry_msgs/msg/Quaternion"])  # fmt: skip
        msg = t[typename](header=_header(ts, message.stamp, ",".join(map(str, message.ids))),
                          poses=[pose(position=point(x=float(p[0]), y=float(p[1]),
                                                     z=float(p[2])),
                                      orientation=quat(x=0.0, y=0.0, z=0.0, w=1.0))
                                 for p in np.asarray(message.markers, dtype=float)])
    else:
        kv = t["diagnostic_msgs/msg/KeyValue"]
        msg = t[typename](level=int(message.level), name=message.side,
                          message=message.state, hardware_id="pacro",
                          values=[kv(key="stamp", value=repr(float(message.stamp))),
                                  kv(key="reason", value=message.reason)])  # fmt: skip
    return bytes(ts.serialize_cdr(msg, typename))


def decode(topic: str, data: bytes) -> Message:
    """The pacro message in CDR bytes of the topic's type.

    Raises:
        ParameterError: Unknown topic, bytes that are not the topic's type, or a message that
            breaks its schema (joint names, lengths); values are checked by
            :class:`~pacro.wire.gate.Gate`.
    """
    if topic not in TOPICS:
        raise ParameterError("topic", topic, f"one of {', '.join(TOPICS)}")
    typename, cls = TOPICS[topic]
    try:
        msg = typestore().deserialize_cdr(bytes(data), typename)
    except Exception as e:  # rosbags raises several kinds on truncated or foreign bytes
        raise ParameterError(topic, f"{len(data)} bytes", f"a CDR {typename}") from e
    if cls is Status:
        values = {v.key: v.value for v in msg.values}
        try:
            stamp = float(values.get("stamp", "nan"))
        except ValueError as e:
            raise ParameterError("status.stamp", values.get("stamp"), "a number") from e
        level = msg.level[0] if isinstance(msg.level, bytes | bytearray) else int(msg.level)
        return Status(stamp, msg.name, msg.message, level, values.get("reason", ""))
    stamp = _seconds(msg.header)
    if cls is MarkerFrame:
        ids = tuple(int(i) for i in msg.header.frame_id.split(",") if i.strip().isdigit())
        markers = np.array([[p.position.x, p.position.y, p.position.z] for p in msg.poses],
                           dtype=float).reshape(-1, 3)  # fmt: skip
        if len(ids) != len(markers):
            raise ParameterError("markers.ids", msg.header.frame_id,
                                 f"{len(markers)} marker indices")  # fmt: skip
        return MarkerFrame(stamp, markers, ids)
    if tuple(msg.name) != JOINTS:
        raise ParameterError(f"{topic}.name", tuple(msg.name), f"the joints {JOINTS}")
    effort = np.array(msg.effort, dtype=float)
    if effort.shape != (len(JOINTS),):
        raise ParameterError(f"{topic}.effort", effort.shape, f"{len(JOINTS)} values")
    if cls is TorqueCommand:
        return TorqueCommand(stamp, effort)
    q = np.array(msg.position, dtype=float)
    if q.shape != (len(JOINTS),):
        raise ParameterError(f"{topic}.position", q.shape, f"{len(JOINTS)} values")
    return JointReading(stamp, q, effort)


def warm_up() -> None:
    """Encode and decode one message of every topic.

    ``rosbags`` builds a type's serialiser on its first use, which takes 10-20 ms; a side does
    this before its loop starts, or its first frame stalls the loop (seen: the controller's
    first frame of markers kept its readings back past its 20 ms watchdog).
    """
    samples = {
        "joint_states": JointReading(0.0, np.zeros(len(JOINTS)), np.zeros(len(JOINTS))),
        "markers": MarkerFrame(0.0, np.zeros((2, 3)), (0, 1)),
        "joint_commands": TorqueCommand(0.0, np.zeros(len(JOINTS))),
        "status": Status(0.0, "robot", "waiting"),
    }
    for topic, message in samples.items():
        decode(topic, encode(topic, message))
