"""The rig sweep's page and the Rerun recording of a run."""

import shutil
import subprocess

import pandas as pd
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.experiments.rig_page import derive, goal_rows, render_rig_page
from pacro.rig import LAB_FRAME_LATENCY


def _row(controller, distance=0.0, latency=LAB_FRAME_LATENCY, delay="drawn", outcome="balanced",
         error=4e-4, seed=0, task="setpoint", configuration="rotated", rate=0.5):
    return {"task": task, "configuration": configuration, "direction": "x", "orientation": -1,
            "distance": distance, "controller": controller, "pendulum_latency_s": latency,
            "compute_delay": delay, "noise_seed": seed, "outcome": outcome,
            "position_error_m": error, "run_position_error_m": error,
            "run_angle_error_deg": 0.1, "torque_rate_nm.j1": rate, "torque_rate_nm.j2": 0.1,
            "torque_rate_nm.j3": 0.1, "torque_rate_nm.j4": 0.1,
            "estimator_angle_rms_deg": 0.04, "estimator_rate_rms_deg_s": 2.0,
            "estimator_step_median_ms": 0.15, "host_probe_ms": 0.1,
            "provenance.fingerprint": "abc"}


def test_the_page_judges_each_goal_on_its_own_figure():
    rows = [_row(c, seed=s) for c in ("pmpc", "lqr") for s in range(3)]
    rows += [_row("pmpc", 0.1, error=3e-3), _row("lqr", 0.1, error=9e-3, outcome="fell")]
    rows += [_row("pmpc", 0.1, latency=0.02, error=8e-3)]  # beyond the headline's bound
    rows += [_row("pmpc", task="circle", distance=None, error=5e-3, rate=1.5)]
    frame = derive(pd.DataFrame(rows))
    verdicts = {g: v for g, _, _, v in goal_rows(frame)}
    assert verdicts["pmpc: hold, whole-run tip error (mean of 3 seeds)"] == "met"
    assert verdicts["pmpc: headline at 20 ms latency (mean of 1)"] == "not met"
    assert verdicts["lqr: headline, tip error (report's window; mean of 1)"] == "not met"
    assert verdicts["pmpc: smooth, max over tasks and joints of mean abs dtau"] == "not met"
    page = render_rig_page(frame, ["pacro sweep rig --out x"])
    assert "- headline: pmpc 3.00e-03 m (0 failed) against lqr 9.00e-03 m (1 failed): MPC " \
           "beats the lab's controller." in page


def test_a_run_writes_a_rerun_recording(tmp_path):
    pytest.importorskip("rerun")
    out = tmp_path / "run.rrd"
    result = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--duration", "0.2",
                                       "--rerun", str(out)])  # fmt: skip
    assert result.exit_code in (0, 1), result.output  # a fall is a result, recorded too
    assert out.read_bytes()[:4] == b"RRF2"
    if shutil.which("rerun"):
        text = subprocess.run(["rerun", "rrd", "print", str(out)], capture_output=True,
                              text=True, timeout=60).stdout  # fmt: skip
        for entity in ("/world/markers", "/world/pole/estimate", "/world/pole/truth",
                       "/hinge_x_deg/estimate", "/torque/j4", "/world/target"):
            assert entity in text
    bad = CliRunner().invoke(main, ["run-setpoint", "--rerun", str(tmp_path / "x.txt")])
    assert bad.exit_code == 2 and "FILE.rrd" in bad.output
    assert not (tmp_path / "x.txt").exists()
