"""The link between the robot and the controller: Eclipse Zenoh, on loopback unless asked.

Why Zenoh (``docs/realtime.md``): it is what ROS 2's ``rmw_zenoh`` speaks, it installs from
PyPI, and a session can be told exactly where to listen (``tcp/127.0.0.1:PORT``) with its
multicast scouting off, so nothing binds beyond loopback. Cyclone DDS binds its receive
sockets to every interface whatever it is configured to send on.

One side listens (the robot, by default on ``127.0.0.1:7447``), the other connects to it
(``--peer``). Topics are keyed as ``rmw_zenoh`` keys ROS 2 topics:
``<domain>/<namespace>/<topic>/<ROS 2 type>/<type hash>``, the payload the message's CDR.
"""

from __future__ import annotations

import ipaddress
import json
import os
import re
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..exceptions import InputError, ParameterError
from .messages import TOPICS, Status, decode, encode, type_hash

if TYPE_CHECKING:
    from .mcap import McapRecorder

DEFAULT_PORT = 7447
"""Zenoh's own default port; the robot side listens on it unless told otherwise."""

CALLBACKS = ("receive-thread", "python-thread")
"""Where a :class:`Link` hands received messages over (:attr:`LinkSettings.callbacks`)."""

_ZENOH_THREAD = re.compile(r"(app|acc|net|rx|tx)-\d+")
"""The names of Zenoh's runtime threads (application, acceptor, network, receive, transmit)."""


def middleware_threads() -> dict[int, str]:
    """Zenoh's runtime threads in this process, thread id to name (empty where not Linux).

    They are made as the session needs them (the receive and transmit threads once a peer is
    connected), and shared by every session of the process.
    """
    try:
        tids = os.listdir("/proc/self/task")
    except OSError:
        return {}
    threads = {}
    for tid in tids:
        try:
            with open(f"/proc/self/task/{tid}/comm") as f:
                name = f.read().strip()
        except OSError:  # the thread ended meanwhile
            continue
        if _ZENOH_THREAD.fullmatch(name):
            threads[int(tid)] = name
    return threads


class LinkError(InputError):
    """The link cannot be opened as asked (a port in use, an unreachable peer).

    Attributes:
        endpoint: The Zenoh endpoint (``tcp/host:port``).
        problem: What went wrong.
    """

    def __init__(self, endpoint: str, problem: str) -> None:
        self.endpoint, self.problem = endpoint, problem
        super().__init__(f"link {endpoint}: {problem}")


def _check_host(field: str, host: str) -> None:
    try:
        ipaddress.ip_address(host)
    except ValueError as e:
        raise ParameterError(field, host, "an IP address, e.g. 127.0.0.1") from e


@dataclass(frozen=True)
class LinkSettings:
    """Where the two sides meet.

    Attributes:
        host: Address the listening side binds (loopback unless asked).
        port: Its TCP port.
        listen: This side listens (the robot) or connects (the controller).
        peer: ``host:port`` the connecting side dials (default ``host:port``).
        domain: ROS 2 domain id, the keys' first part.
        namespace: The topics' namespace (``/pacro/joint_states`` ...).
        callbacks: Where received messages are handed over: ``"receive-thread"``, on Zenoh's
            receive thread itself (which a loop raises to its priority:
            :class:`~pacro.realtime.clock.HelperThreads`), or ``"python-thread"``,
            zenoh-python's default, a Python thread of its own at the normal scheduler (a slow
            callback then does not hold up Zenoh's receive thread, but any busy process on the
            core delays every message).
    """

    host: str = "127.0.0.1"
    port: int = DEFAULT_PORT
    listen: bool = True
    peer: str | None = None
    domain: int = 0
    namespace: str = "pacro"
    callbacks: str = "receive-thread"

    def __post_init__(self) -> None:
        _check_host("host", self.host)
        if not (isinstance(self.port, int) and 1 <= self.port <= 65535):
            raise ParameterError("port", self.port, "an integer in [1, 65535]")
        if self.peer is not None:
            host, sep, port = self.peer.rpartition(":")
            if not sep or not port.isdigit() or not 1 <= int(port) <= 65535:
                raise ParameterError("peer", self.peer, "HOST:PORT, e.g. 127.0.0.1:7447")
            _check_host("peer", host.strip("[]"))
        if not (isinstance(self.domain, int) and 0 <= self.domain <= 232):
            raise ParameterError("domain", self.domain, "a ROS 2 domain id in [0, 232]")
        if not self.namespace.replace("_", "").isalnum():
            raise ParameterError("namespace", self.namespace, "letters, digits and _")
        if self.callbacks not in CALLBACKS:
            raise ParameterError("callbacks", self.callbacks, " or ".join(CALLBACKS))

    @property
    def endpoint(self) -> str:
        """The Zenoh endpoint this side listens on or connects to."""
        if self.listen:
            return f"tcp/{self.host}:{self.port}"
        return f"tcp/{self.peer or f'{self.host}:{self.port}'}"

    def key(self, topic: str) -> str:
        """The topic's Zenoh key, as ``rmw_zenoh`` names a ROS 2 topic."""
        typename = TOPICS[topic][0].replace("/msg/", "::msg::dds_::") + "_"
        return f"{self.domain}/{self.namespace}/{topic}/{typename}/{type_hash(topic)}"


def _config(settings: LinkSettings):
    import zenoh

    c = zenoh.Config()
    c.insert_json5("mode", json.dumps("peer"))
    # Only the endpoint asked for: no multicast scouting, no gossip, no other listener.
    c.insert_json5("scouting/multicast/enabled", "false")
    c.insert_json5("scouting/gossip/enabled", "false")
    listen, connect = ([settings.endpoint], []) if settings.listen else ([], [settings.endpoint])
    c.insert_json5("listen/endpoints", json.dumps(listen))
    c.insert_json5("connect/endpoints", json.dumps(connect))
    if not settings.listen:  # keep dialling a robot that is not up yet, or restarted
        c.insert_json5("connect/timeout_ms", "-1")
        c.insert_json5("connect/exit_on_failure", "false")
    return c


class Link:
    """One side's Zenoh session: publish and receive pacro's topics (built once; close).

    Received messages go, as raw CDR bytes with the receiver's arrival time, to the callback
    given per topic; the callback runs on Zenoh's receive thread (not a Python thread of
    zenoh-python's: :meth:`subscribe`) and should only queue or store.

    Args:
        settings: Where to listen or what to dial.
        clock: The receiver's run clock (seconds), read on arrival.
        publishes: Topics this side sends (their publishers are declared at once).
        recorder: A :class:`~pacro.wire.mcap.McapRecorder` that keeps every message this side
            sends and receives.

    Raises:
        LinkError: The endpoint cannot be listened on (e.g. the port is in use).
    """

    def __init__(self, settings: LinkSettings, clock: Callable[[], float],
                 publishes: tuple[str, ...] = (),
                 recorder: McapRecorder | None = None) -> None:  # fmt: skip
        import zenoh

        self.settings, self.clock, self.recorder = settings, clock, recorder
        try:
            self.session = zenoh.open(_config(settings))
        except zenoh.ZError as e:
            problem = str(e).splitlines()[0] if str(e) else "cannot open"
            if "in use" in str(e).lower() or "bind" in str(e).lower():
                problem = "the port is in use (another pacro robot?); choose --port"
            raise LinkError(settings.endpoint, problem) from e
        self._publishers = {}
        self._subscribers = []
        self._lock = threading.Lock()
        for topic in publishes:  # declared now: a first message should not pay for it
            self._publisher(topic)

    def _publisher(self, topic: str):
        pub = self._publishers.get(topic)
        if pub is None:
            import zenoh

            pub = self.session.declare_publisher(
                self.settings.key(topic), congestion_control=zenoh.CongestionControl.DROP,
                express=True)  # fmt: skip
            self._publishers[topic] = pub
        return pub

    def publish(self, topic: str, data: bytes) -> None:
        """Send ``data`` (a message's CDR) on ``topic``; dropped, never queued, when congested."""
        self._publisher(topic).put(data)
        if self.recorder is not None:
            self.recorder.add(topic, data, self.clock())

    def subscribe(self, topic: str, callback: Callable[[bytes, float], None]) -> None:
        """Call ``callback(data, arrival)`` for every message received on ``topic``."""
        clock, recorder = self.clock, self.recorder

        def on_sample(sample) -> None:
            data, arrival = sample.payload.to_bytes(), clock()
            if recorder is not None:
                recorder.add(topic, data, arrival)
            callback(data, arrival)

        import zenoh

        # On Zenoh's receive thread by default: zenoh-python's own Python thread runs at the
        # normal scheduler, and any busy process on the core delayed it by tens of
        # milliseconds (the loop heard nothing; docs/realtime.md).
        handler = zenoh.handlers.Callback(
            on_sample, indirect=self.settings.callbacks == "python-thread")
        self._subscribers.append(self.session.declare_subscriber(self.settings.key(topic),
                                                                 handler))  # fmt: skip

    def send_status(self, status: Status) -> None:
        """Say what this side does (``status``)."""
        self.publish("status", encode("status", status))

    def on_status(self, callback: Callable[[Status], None]) -> None:
        """Call ``callback(status)`` for every status that decodes (the rest is ignored)."""

        def receive(data: bytes, arrival: float) -> None:
            try:
                callback(decode("status", data))
            except ParameterError:
                return

        self.subscribe("status", receive)

    def close(self) -> None:
        """Undeclare everything and close the session (idempotent)."""
        with self._lock:
            if self.session is None:
                return
            for s in self._subscribers:
                s.undeclare()
            for p in self._publishers.values():
                p.undeclare()
            self.session.close()
            self.session = None

