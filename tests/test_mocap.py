"""Motion capture: line fit at any tilt, hinge angles, frames at their own times, dropout."""

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from pacro.cli import main
from pacro.exceptions import ParameterError, UnknownNameError
from pacro.models import get_configuration, hinge_angles, load_pinocchio, preset_params
from pacro.rig import MocapSettings, MotionCapture, line_direction


@pytest.fixture(scope="module")
def model():
    return load_pinocchio(preset_params("default", "rotated"))


@settings(max_examples=50, deadline=None)
@given(st.floats(0.0, np.pi), st.floats(-np.pi, np.pi))
def test_the_line_fit_recovers_any_direction(polar, azimuth):
    d = np.array([np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth),
                  np.cos(polar)])  # fmt: skip
    f = np.linspace(0.4, 1.0, 4)
    points = np.array([0.1, -0.2, 1.5]) + 0.3 * f[:, None] * d
    np.testing.assert_allclose(line_direction(points, f), d, atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2))
def test_hinge_angles_invert_the_hinges(a, b):
    rx, ry = pin.utils.rotate("x", a), pin.utils.rotate("y", b)
    assert hinge_angles(rx @ ry @ np.array([0.0, 0.0, 1.0])) == pytest.approx((a, b), abs=1e-9)


def _markers(model, q, n=4):
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    j = model.getJointId("pendulum_x")
    pivot = data.oMi[j].translation.copy()
    tip = data.oMf[model.getFrameId("pendulum_tip")].translation
    return pivot + np.linspace(0.4, 1.0, n)[:, None] * (tip - pivot)


def test_frames_are_taken_at_their_own_times_and_arrive_late(model):
    q = np.array(get_configuration("rotated").q, dtype=float)
    q[4:] = (0.05, -0.03)
    markers = _markers(model, q)
    mc = MotionCapture(MocapSettings(rate_hz=120.0, latency_s=0.008), model, 0.002)
    frames = []
    for k in range(60):  # 0.12 s of a still pole
        t = k * 0.002
        mc.observe(t, markers, q[:4])
        frames += [(t, f.taken, f.hinges) for f in mc.deliver(t)]
    taken = np.array([f[1] for f in frames])
    np.testing.assert_allclose(taken, np.arange(len(taken)) / 120.0, atol=1e-12)  # not rounded
    arrival = np.array([f[0] for f in frames])
    assert np.all(arrival >= taken + 0.008 - 1e-12) and np.all(arrival < taken + 0.010)
    np.testing.assert_allclose(frames[0][2], q[4:], atol=1e-9)


def test_dropout_skips_frames_with_fewer_than_two_markers(model):
    q = np.array(get_configuration("rotated").q, dtype=float)
    markers = _markers(model, q, 2)
    mc = MotionCapture(MocapSettings(rate_hz=500.0, markers=2, dropout=0.5, seed=3), model,
                       0.002)  # fmt: skip
    for k in range(500):
        mc.observe(k * 0.002, markers, q[:4])
    # both of 2 markers visible with probability 0.25
    assert 0.6 < mc.frames_skipped / mc.frames_taken < 0.9


def test_settings_and_cli_refuse_bad_values(tmp_path):
    with pytest.raises(ParameterError, match="markers"):
        MocapSettings(markers=1)
    with pytest.raises(UnknownNameError, match="gaussian"):
        MocapSettings(noise_law="laplace")
    bad = CliRunner().invoke(main, ["run-setpoint", "--rig", "shop", "--show-settings"])
    assert bad.exit_code == 2 and "lab" in bad.output
    shown = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--marker-noise", "0",
                                      "--show-settings"])  # fmt: skip
    assert shown.exit_code == 0, shown.output
    assert '"marker_noise": 0.0' in shown.output and '"markers": 4' in shown.output


def test_the_rig_grid_sets_every_preset_value_explicitly():
    from pacro.experiments.rig import RIG_COMPUTE_DELAYS, RIG_LATENCIES, rig_grid

    grid = rig_grid()
    # the preset's drawn delay is not one of the fixed delays studied (9 runs more than with
    # its former fixed 1 step), and its 2 ms latency one of the latencies scanned
    assert len(grid) == len({s.key for s in grid}) == 510
    assert {s.pendulum_latency_s for s in grid} == set(RIG_LATENCIES)
    assert {s.compute_delay for s in grid} == {*RIG_COMPUTE_DELAYS, "drawn"}
    assert all(s.markers == 4 and ("plant_uncertainty", "lab") in s.settings
               and s.delay_steps == 1 for s in grid)  # fmt: skip
    hold = next(s for s in grid if s.task == "setpoint" and s.distance == 0.0)
    sensing = hold.run_config().sensing
    assert sensing.markers == 4 and sensing.resolved_estimator == "ekf"


def test_markers_are_sites_of_the_generated_models():
    import mujoco

    from pacro.models import ModelOptions, load_mujoco, preset_params

    params = ModelOptions(markers=4).apply(preset_params("default", "rotated"))
    m = load_mujoco(params)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pivot, tip = d.site("pendulum_base").xpos, d.site("pendulum_tip").xpos
    for i, f in enumerate(np.linspace(0.4, 1.0, 4)):
        np.testing.assert_allclose(d.site(f"marker_{i}").xpos, pivot + f * (tip - pivot),
                                   atol=1e-12)  # fmt: skip
    pm = load_pinocchio(params)
    assert all(pm.existFrame(f"marker_{i}") for i in range(4))
    assert load_mujoco(preset_params("default", "rotated")).nsite == 3  # none unless asked


def test_markers_without_an_estimator_are_refused():
    from pacro.control import SensingSettings

    with pytest.raises(ParameterError, match="ekf or luenberger"):
        SensingSettings(markers=4, estimator="none")
    assert SensingSettings(markers=4).resolved_estimator == "ekf"
    assert SensingSettings().resolved_estimator == "none"
