"""``pacro robot`` and ``pacro serve`` as two real processes on the wall clock, and their faults.

Short runs of the LQR on the hold under the rig, the watchdogs at 200 ms (a test host is
busy; the defaults are 10 and 20 ms).
"""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import os_sockets
import psutil
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.runs import load_run

pytest.importorskip("zenoh")
pytest.importorskip("rosbags")

WATCHDOG = ["--watchdog", "0.2"]


def _port() -> int:
    return 7300 + (os.getpid() * 7 + int(time.monotonic() * 1000)) % 300


def _start(side: str, port: int, out, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "pacro.cli", side, "--port", str(port),
                             "--out", str(out), *WATCHDOG, *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})  # fmt: skip


def _wait_for(proc: subprocess.Popen, text: str, timeout: float = 60.0) -> str:
    """Lines of ``proc`` up to one containing ``text``."""
    seen = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            break
        seen.append(line)
        if text in line:
            return "".join(seen)
    raise AssertionError(f"{text!r} not seen: {''.join(seen)}")


def _finish(proc: subprocess.Popen, timeout: float = 60.0) -> tuple[int, str]:
    out, _ = proc.communicate(timeout=timeout)
    return proc.returncode, out


def test_the_pendulum_balances_with_the_controller_in_its_own_process(tmp_path):
    port = _port()
    robot = _start("robot", port, tmp_path / "r", "--duration", "1.5")
    _wait_for(robot, "listening")
    if os_sockets.AVAILABLE:  # the robot listens on loopback only, and binds nothing else
        sockets = os_sockets.bound([robot.pid])
        assert ("tcp", "127.0.0.1", port) in sockets
        assert all(os_sockets.is_loopback(a) for _, a, _ in sockets), sockets
    serve = _start("serve", port, tmp_path / "c", "--duration", "1.5")
    code_r, out_r = _finish(robot)
    code_c, out_c = _finish(serve)
    assert code_r == 0, out_r
    assert code_c == 0, out_c
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    figures = summary["wall_clock"]
    assert figures["outcome"] == "balanced" and figures["steps"] == 750
    assert figures["run_position_error_m"] < 0.02  # a fall or a dead controller: far more
    assert summary["settings"]["controller"] == "lqr"
    # the run folder of every run: measured as a simulated run is, with its page
    assert summary["outcome"] == "balanced"
    assert summary["run_position_error_m"] == pytest.approx(figures["run_position_error_m"])
    run = load_run(tmp_path / "r")
    assert run.arrays["q"].shape == (750, 6) and (tmp_path / "r" / "index.html").is_file()
    assert "Wall clock" in (tmp_path / "r" / "index.html").read_text()
    # one machine clock: each reading arrived after the robot sent it, its torques went after
    with np.load(tmp_path / "r" / "wall_clock.npz") as w, \
            np.load(tmp_path / "c" / "controller.npz") as c:  # fmt: skip
        sent = w["sent"][np.round(c["t"] / 0.002).astype(int)]
        assert np.all(c["received"] > sent) and np.all(c["answered"] >= c["received"])
        assert np.median(c["received"] - sent) < 0.01
    served = json.loads((tmp_path / "c" / "controller.json").read_text())
    assert served["reason"] == "the robot ended the run" and served["readings"] > 300
    # every message is in the robot's MCAP, in ROS 2's layouts, and pacro reads it back
    from pacro.wire.mcap import read_mcap

    topics = [topic for topic, _, _ in read_mcap(tmp_path / "r" / "messages.mcap")]
    # one reading per tick begun (a tick begun late steps the physics through the missed ones)
    sent = topics.count("joint_states")
    assert 750 - figures["missed_ticks"] - 1 <= sent <= 750 and topics.count("markers") >= 150
    assert topics.count("joint_commands") > 300 and "status" in topics
    r = CliRunner().invoke(main, ["log", "import", str(tmp_path / "r" / "messages.mcap"),
                                  "--format", "pacro-mcap", "--out", str(tmp_path / "log")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "log" / "summary.json").is_file()


def test_mpc_solves_in_a_process_of_its_own_beside_the_loop(tmp_path):
    port = _port()
    robot = _start("robot", port, tmp_path / "r", "--duration", "1.5", "--controller", "mpc")
    _wait_for(robot, "listening")
    serve = _start("serve", port, tmp_path / "c", "--duration", "1.5", "--controller", "mpc")
    _wait_for(serve, "serve:")  # printed once the solver process is up
    children = psutil.Process(serve.pid).children(recursive=True)
    assert children  # the solver's process
    code_r, out_r = _finish(robot)
    code_c, out_c = _finish(serve)
    assert code_r == 0, out_r
    assert code_c == 0, out_c
    figures = json.loads((tmp_path / "r" / "summary.json").read_text())["wall_clock"]
    assert figures["outcome"] == "balanced" and figures["run_position_error_m"] < 0.02
    served = json.loads((tmp_path / "c" / "controller.json").read_text())
    # one solve per control period (8 ms at f 4) at most, and far more than one in 1.5 s
    assert 20 < served["solves"] <= 1.5 / 0.008 + 2
    assert served["iterations_mean"] >= 1
    assert not any(c.is_running() and c.status() != psutil.STATUS_ZOMBIE for c in children)


def test_a_killed_controller_leaves_the_robot_in_a_safe_hold_and_its_record_whole(tmp_path):
    port = _port()
    robot = _start("robot", port, tmp_path / "r", "--duration", "3")
    _wait_for(robot, "listening")
    serve = _start("serve", port, tmp_path / "c", "--duration", "3")
    _wait_for(serve, "serve:")
    time.sleep(2.0)  # the run is under way (or the pendulum held by the robot, waiting)
    serve.send_signal(signal.SIGKILL)
    serve.wait(timeout=10)
    code, out = _finish(robot)
    assert "no command for 200 ms" in (tmp_path / "r" / "summary.json").read_text(), out
    figures = json.loads((tmp_path / "r" / "summary.json").read_text())["wall_clock"]
    assert figures["safe_hold_share"] > 0
    assert any("safe-hold: no command" in what for _, what in figures["events"])
    assert code in (0, 1)  # the pendulum may fall once nobody balances it: a result


def test_a_controller_on_standby_takes_over_and_the_run_goes_on(tmp_path):
    """The active controller is SIGKILLed mid-run; the robot holds safe for its watchdog,
    the standby takes over at once, the robot hands control back, the pendulum stays up."""
    port = _port()
    robot = _start("robot", port, tmp_path / "r", "--duration", "5", "--watchdog", "0.02")
    _wait_for(robot, "listening")
    standby = _start("serve", port, tmp_path / "s", "--duration", "5", "--standby")
    _wait_for(standby, "(standby)")
    active = _start("serve", port, tmp_path / "c", "--duration", "5")
    _wait_for(active, "serve:")
    time.sleep(2.0)  # the run is under way
    active.send_signal(signal.SIGKILL)
    active.wait(timeout=10)
    code_r, out_r = _finish(robot)
    code_s, out_s = _finish(standby)
    assert code_r == 0 and code_s == 0, out_r + out_s
    figures = json.loads((tmp_path / "r" / "summary.json").read_text())["wall_clock"]
    assert figures["outcome"] == "balanced" and figures["run_position_error_m"] < 0.02
    events = [what for _, what in figures["events"]]
    assert events[:2] == ["safe-hold: no command for 20 ms", "running: commands again"], events
    assert 0 < figures["safe_hold_share"] < 0.02  # a few ticks of 2500
    served = json.loads((tmp_path / "s" / "controller.json").read_text())
    assert 1.0 < served["took_over"] < 5.0 and "took over at" in out_s, out_s


def test_a_silent_robot_stops_the_controller_and_sigterm_stops_both_cleanly(tmp_path):
    port = _port()
    robot = _start("robot", port, tmp_path / "r", "--duration", "4")
    _wait_for(robot, "listening")
    serve = _start("serve", port, tmp_path / "c", "--duration", "4")
    _wait_for(serve, "serve:")
    time.sleep(1.5)
    robot.send_signal(signal.SIGSTOP)  # the robot hangs: no reading comes
    try:
        code_c, out_c = _finish(serve, timeout=30)
    finally:
        robot.send_signal(signal.SIGCONT)
    assert code_c == 1 and "no joint reading for 200 ms" in out_c, out_c
    assert (tmp_path / "c" / "controller.json").is_file()
    robot.send_signal(signal.SIGTERM)
    code_r, out_r = _finish(robot)
    assert "stopped (signal)" in out_r or "fell" in out_r or "safe-hold" in out_r, out_r
    assert (tmp_path / "r" / "summary.json").is_file() and (tmp_path / "r" / "run.npz").is_file()


def test_a_restarted_robot_finds_the_controller_ready_again(tmp_path):
    port = _port()
    serve = _start("serve", port, tmp_path / "c", "--duration", "1", "--keep-serving")
    _wait_for(serve, "serve:")
    for run in (1, 2):  # the robot ends and starts again: its clock from 0, a new run
        robot = _start("robot", port, tmp_path / f"r{run}", "--duration", "1")
        code, out = _finish(robot)
        assert code == 0, out
        figures = json.loads((tmp_path / f"r{run}" / "summary.json").read_text())["wall_clock"]
        assert figures["outcome"] == "balanced"
    serve.send_signal(signal.SIGTERM)
    code, out = _finish(serve)
    assert code == 0, out
    for run in (1, 2):
        served = json.loads((tmp_path / "c" / f"run-{run}" / "controller.json").read_text())
        assert served["reason"] == "the robot ended the run" and served["readings"] > 200
        assert served["dropped"]["joint_states"]["out of order"] == 0  # the gates started over


def test_bad_link_options_are_one_line_errors_before_any_work(tmp_path):
    for args, text in ((["robot", "--port", "0"], "port"),
                       (["robot", "--host", "somewhere"], "IP address"),
                       (["serve", "--peer", "nohost"], "HOST:PORT"),
                       (["serve", "--watchdog", "0"], "watchdog"),
                       (["robot", "--task", "orbit"], "hold")):  # fmt: skip
        r = CliRunner().invoke(main, [*args, "--out", str(tmp_path / "x")])
        assert r.exit_code == 2, (args, r.output)
        assert text in r.output and "Traceback" not in r.output
    assert not (tmp_path / "x").exists()
