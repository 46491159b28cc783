"""The robot-controller messages: ROS 2 layouts, the gate, the Zenoh link on loopback."""

import os
import time

import numpy as np
import os_sockets
import pytest

pytest.importorskip("zenoh")
pytest.importorskip("rosbags")

from pacro.exceptions import ParameterError  # noqa: E402
from pacro.wire import (  # noqa: E402
    JOINTS,
    Bounds,
    Gate,
    JointReading,
    Link,
    LinkError,
    LinkSettings,
    MarkerFrame,
    Status,
    TorqueCommand,
    decode,
    encode,
    message_definition,
)

BOUNDS = Bounds((-2.6, -2.0, -2.8, -0.9), (2.6, 2.0, 2.8, 3.1), (25.0, 20.0, 15.0, 15.0))


def test_every_message_survives_its_ros2_layout():
    reading = JointReading(12.002, np.array([0.1, -0.2, 0.3, 1.4]), np.array([1.0, 2, 3, 4]))
    back = decode("joint_states", encode("joint_states", reading))
    assert back.stamp == pytest.approx(12.002, abs=1e-9)
    assert np.array_equal(back.q, reading.q) and np.array_equal(back.tau, reading.tau)
    frame = MarkerFrame(0.25, np.arange(12.0).reshape(4, 3) / 10, (0, 1, 2, 3))
    back = decode("markers", encode("markers", frame))
    assert np.array_equal(back.markers, frame.markers) and back.ids == (0, 1, 2, 3)
    command = decode("joint_commands", encode("joint_commands",
                                              TorqueCommand(0.004, np.array([-1.0, 0, 2, 3]))))
    assert command.stamp == pytest.approx(0.004) and command.tau[0] == -1.0
    status = Status(1.5, "robot", "safe-hold", 1, "no command for 10 ms")
    assert decode("status", encode("status", status)) == status
    # the ROS 2 type's own definition, as an MCAP ros2msg schema needs it
    assert "float64[] effort" in message_definition("joint_states")


def test_the_keys_are_rmw_zenoh_s_and_the_settings_are_checked():
    key = LinkSettings().key("joint_states")
    assert key.startswith("0/pacro/joint_states/sensor_msgs::msg::dds_::JointState_/RIHS01_")
    assert LinkSettings(listen=False, peer="127.0.0.1:7600").endpoint == "tcp/127.0.0.1:7600"
    for bad in ({"port": 0}, {"port": 70000}, {"host": "localhostt"}, {"peer": "nohost"},
                {"peer": "1.2.3.4:x"}, {"domain": 300}, {"callbacks": "main"}):  # fmt: skip
        with pytest.raises(ParameterError):
            LinkSettings(**bad)


def test_the_gate_admits_in_order_and_counts_each_reason():
    gate = Gate("joint_states", BOUNDS, max_age_s=0.05)

    def reading(stamp, q=(0.0, 0.0, 0.0, 0.0), tau=(0.0,) * 4):
        return encode("joint_states", JointReading(stamp, np.array(q), np.array(tau)))

    assert gate.admit(reading(0.0), now=10.0) is not None
    assert gate.admit(reading(0.002), now=10.002) is not None
    assert gate.admit(reading(0.002), now=10.003) is None  # duplicate
    assert gate.admit(reading(0.001), now=10.003) is None  # out of order
    assert gate.admit(reading(0.004, q=(np.nan, 0, 0, 0)), now=10.004) is None
    assert gate.admit(reading(0.006, q=(3.0, 0, 0, 0)), now=10.006) is None  # beyond J1's range
    assert gate.admit(reading(0.008, tau=(30.0, 0, 0, 0)), now=10.008) is None
    assert gate.admit(b"\x00\x01not a JointState", now=10.01) is None
    assert gate.admit(reading(0.010), now=10.2) is None  # 0.19 s slower than the fastest
    assert gate.admit(reading(0.012), now=10.013) is not None
    counts = gate.counts()
    assert counts == {"admitted": 3, "schema": 1, "non-finite": 1, "out of range": 2,
                      "out of order": 1, "duplicate": 1, "stale": 1}  # fmt: skip
    # a command of another topic's type is a schema error, not a reading
    assert Gate("joint_commands", BOUNDS).admit(
        encode("markers", MarkerFrame(0.0, np.zeros((4, 3)), (0, 1, 2, 3))), 0.0) is None
    named = encode("joint_commands", TorqueCommand(0.0, np.zeros(4))).replace(
        JOINTS[0].encode(), b"wam_jX")  # fmt: skip
    with pytest.raises(ParameterError):
        decode("joint_commands", named)


@pytest.mark.skipif(not os_sockets.AVAILABLE, reason="needs Linux's /proc/net")
def test_the_link_carries_messages_on_loopback_only():
    port = 7700 + os.getpid() % 200
    clock = time.monotonic
    robot = Link(LinkSettings(port=port), clock, ("joint_states",))
    controller = Link(LinkSettings(port=port, listen=False), clock)
    try:
        got = []
        controller.subscribe("joint_states", lambda data, t: got.append(decode("joint_states",
                                                                                data)))
        with pytest.raises(LinkError, match="in use"):
            Link(LinkSettings(port=port), clock)
        deadline = time.monotonic() + 10
        k = 0
        while len(got) < 5 and time.monotonic() < deadline:
            robot.publish("joint_states", encode("joint_states", JointReading(
                0.002 * k, np.zeros(4), np.zeros(4))))  # fmt: skip
            k += 1
            time.sleep(0.01)
        assert len(got) >= 5 and all(np.array_equal(m.q, np.zeros(4)) for m in got)
        sockets = os_sockets.bound([os.getpid()])
        assert ("tcp", "127.0.0.1", port) in sockets
        assert all(os_sockets.is_loopback(a) for _, a, _ in sockets), sockets
    finally:
        controller.close()
        robot.close()


@pytest.mark.skipif(not os_sockets.AVAILABLE, reason="needs Linux's /proc")
@pytest.mark.parametrize("callbacks", ["receive-thread", "python-thread"])
def test_messages_are_handed_over_on_the_thread_asked_for(callbacks):
    """On Zenoh's receive thread (which a loop raises), or zenoh-python's own Python thread."""
    import threading

    from pacro.wire import middleware_threads

    port = 7500 + os.getpid() % 190 + (callbacks == "python-thread")
    robot = Link(LinkSettings(port=port), time.monotonic, ("joint_states",))
    controller = Link(LinkSettings(port=port, listen=False, callbacks=callbacks), time.monotonic)
    try:
        threads = []
        controller.subscribe("joint_states", lambda data, t: threads.append(
            (threading.get_native_id(), threading.current_thread().name)))  # fmt: skip
        deadline = time.monotonic() + 10
        while len(threads) < 3 and time.monotonic() < deadline:
            robot.publish("joint_states", encode("joint_states", JointReading(
                0.0, np.zeros(4), np.zeros(4))))  # fmt: skip
            time.sleep(0.01)
        assert len(threads) >= 3
        zenoh_threads = middleware_threads()
        assert set(zenoh_threads.values()) >= {"rx-0", "tx-0"}, zenoh_threads
        on_zenoh = [tid in zenoh_threads and zenoh_threads[tid].startswith("rx-")
                    for tid, _ in threads]  # fmt: skip
        assert all(on_zenoh) if callbacks == "receive-thread" else not any(on_zenoh)
        assert all(tid != threading.get_native_id() for tid, _ in threads)
    finally:
        controller.close()
        robot.close()


def test_helper_threads_are_raised_below_the_loop_and_put_back():
    import threading

    from pacro.realtime.clock import HelperThreads

    ready, done = threading.Event(), threading.Event()
    worker = threading.Thread(target=lambda: (ready.set(), done.wait(10)))
    worker.start()
    ready.wait(5)
    tid = worker.native_id
    try:
        before = os.sched_getscheduler(tid)
        helpers = HelperThreads(10, lambda: {tid: "rx-0"})
        described = helpers.take()
        if described.startswith("middleware threads normal (SCHED_FIFO refused"):
            pytest.skip("this OS refuses SCHED_FIFO")
        assert described == "middleware threads (rx-0) SCHED_FIFO 9"
        assert os.sched_getscheduler(tid) == os.SCHED_FIFO
        assert os.sched_getparam(tid).sched_priority == 9
        assert helpers.take() == described  # taken once, however often asked
        helpers.restore()
        assert os.sched_getscheduler(tid) == before
        assert HelperThreads(1, lambda: {tid: "rx-0"}).priority == 1  # never below 1
        assert HelperThreads(None, lambda: {tid: "rx-0"}).take() == \
            "middleware threads normal (not asked)"  # fmt: skip
        assert os.sched_getscheduler(tid) == before
    finally:
        done.set()
        worker.join()


def test_an_mcap_keeps_every_message_with_its_ros2_schema(tmp_path):
    from mcap.reader import make_reader

    from pacro.exceptions import LogFileError
    from pacro.wire.mcap import McapRecorder, read_mcap

    rec = McapRecorder()
    for k in range(3):
        rec.add("joint_states", encode("joint_states", JointReading(
            0.002 * k, np.full(4, 0.1 * k), np.zeros(4))), 0.002 * k + 1e-4)  # fmt: skip
    rec.add("status", encode("status", Status(0.0, "robot", "running")), 0.0)
    path = rec.write(tmp_path / "m.mcap")
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    schemas = {s.name: s for s in summary.schemas.values()}
    assert schemas["sensor_msgs/msg/JointState"].encoding == "ros2msg"
    assert {c.topic for c in summary.channels.values()} == {"/pacro/joint_states",
                                                           "/pacro/status"}
    back = read_mcap(path)
    assert [t for t, _, _ in back] == ["status", "joint_states", "joint_states", "joint_states"]
    assert back[-1][2].q[0] == pytest.approx(0.2)
    (tmp_path / "bad.mcap").write_bytes(b"not an mcap")
    with pytest.raises(LogFileError):
        read_mcap(tmp_path / "bad.mcap")


def test_a_loop_thread_gets_its_scheduler_and_collector_back():
    import gc

    from pacro.realtime.clock import loop_thread

    before = os.sched_getscheduler(0)
    with loop_thread(10) as scheduling:
        assert not gc.isenabled()
        assert scheduling.startswith(("SCHED_FIFO 10", "normal (SCHED_FIFO refused"))
    assert gc.isenabled() and os.sched_getscheduler(0) == before
    with loop_thread(None) as scheduling:
        assert scheduling == "normal (not asked)"
