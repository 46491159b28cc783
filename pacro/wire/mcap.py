"""Every message of a wall-clock run as an MCAP file (ROS 2's bag format; Foxglove opens it).

:class:`McapRecorder` keeps each message's CDR bytes with its time in memory and writes the
file once, at the end (no file I/O inside the 2 ms loop): one channel per topic, each with
its ROS 2 type's ``ros2msg`` schema and the ``cdr`` encoding, as ``ros2 bag`` records them.
:func:`read_mcap` reads such a file back into pacro's messages.
"""

from __future__ import annotations

import os
from pathlib import Path

from .._io import write_atomic
from ..exceptions import LogFileError, ParameterError
from .messages import TOPICS, Message, decode, message_definition


class McapRecorder:
    """Messages kept for one MCAP file (built once; :meth:`add`, :meth:`write`).

    Args:
        namespace: The topics' namespace (``/pacro/joint_states`` ...).
    """

    def __init__(self, namespace: str = "pacro") -> None:
        self.namespace = namespace
        self.messages: list[tuple[str, int, int, bytes]] = []

    def add(self, topic: str, data: bytes, log_time_s: float) -> None:
        """Keep ``data`` of ``topic``, sent or received at ``log_time_s`` [s]."""
        ns = int(max(log_time_s, 0.0) * 1e9)
        self.messages.append((topic, ns, ns, bytes(data)))

    def write(self, path: str | os.PathLike) -> Path:
        """The MCAP file, written atomically, messages in log-time order."""
        import io

        from mcap.writer import Writer

        buffer = io.BytesIO()
        writer = Writer(buffer)
        writer.start(profile="ros2", library="pacro")
        channels = {}
        for topic in sorted({t for t, *_ in self.messages}):
            schema = writer.register_schema(TOPICS[topic][0], "ros2msg",
                                            message_definition(topic).encode())  # fmt: skip
            channels[topic] = writer.register_channel(f"/{self.namespace}/{topic}", "cdr",
                                                      schema)  # fmt: skip
        sequence: dict[str, int] = {}
        for topic, log_ns, stamp_ns, data in sorted(self.messages, key=lambda m: m[1]):
            sequence[topic] = sequence.get(topic, 0) + 1
            writer.add_message(channels[topic], log_time=log_ns, data=data,
                               publish_time=stamp_ns, sequence=sequence[topic])  # fmt: skip
        writer.finish()
        write_atomic(path, buffer.getvalue())
        return Path(path)


def read_mcap(path: str | os.PathLike) -> list[tuple[str, float, Message]]:
    """``(topic, log time [s], message)`` of every pacro message in an MCAP file, in order.

    Raises:
        LogFileError: A missing or malformed file, or a message that does not decode.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    path = str(path)
    if not Path(path).is_file():
        raise LogFileError(path, "no such file")
    out = []
    try:
        with open(path, "rb") as f:
            for _, channel, message in make_reader(f).iter_messages(log_time_order=True):
                topic = channel.topic.rsplit("/", 1)[-1]
                if topic not in TOPICS:
                    continue
                out.append((topic, message.log_time * 1e-9, decode(topic, message.data)))
    except (McapError, ParameterError, ValueError, EOFError) as e:
        raise LogFileError(path, f"not an MCAP of pacro's messages ({e})") from e
    return out
