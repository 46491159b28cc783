"""Real robot logs: readers, conventions, measuring, the model against the arm, identification."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import FileTask, RunConfig
from pacro.exceptions import LogFileError, ModelFileError, ParameterError, UnknownNameError
from pacro.logs import (
    ImportSettings,
    LogKinematics,
    LogModel,
    estimate_start,
    measure_log,
    read_log,
    save_log_run,
)
from pacro.logs.dynamics import compare, lean_consistency, signals
from pacro.logs.identify import identify, residual_rms
from pacro.models import (
    JointParams,
    ModelOptions,
    get_conventions,
    load_mujoco,
    load_pinocchio,
    read_joint_params,
)
from pacro.models.joint_params import dumps

DATA = Path(__file__).parent / "data" / "lab-wam"
HOLD, TRACK, EIGHT = DATA / "hold_head.npz", DATA / "tracking_head.npz", DATA / "eight_head.npz"
LAB = get_conventions("lab-wam")


def _lab_file(path: Path, t, q, v, tau, direction) -> Path:
    """Write pacro-convention arrays as a lab-wam log (J1 negated, world rotated back)."""
    signs = np.array(LAB.joint_signs)
    np.savez(path, ts=t, pos=np.column_stack([q * signs, direction @ LAB.rotation]),
             vel=v * signs, torques=tau * signs)  # fmt: skip
    return path


def _synthetic(n: int = 400, seed: int = 0):
    rng = np.random.default_rng(seed)
    t = np.cumsum(0.008 + 0.001 * rng.uniform(-1, 1, n))
    q = np.array([0.0, -1.3, 0.0, 1.3]) + 0.1 * np.sin(np.outer(t, [1.1, 0.7, 1.3, 0.9]))
    v = 0.1 * np.cos(np.outer(t, [1.1, 0.7, 1.3, 0.9])) * [1.1, 0.7, 1.3, 0.9]
    tilt = 0.3 * np.column_stack([np.sin(t), np.cos(0.5 * t)])
    d = np.column_stack([np.sin(tilt[:, 0]), np.sin(tilt[:, 1]), np.ones(n)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return t, q, v, rng.normal(size=(n, 4)), d


# --- conventions ------------------------------------------------------------------------------

LAB_CHAIN = """<robot name="lab"><link name="world"/><link name="l1"/><link name="l2"/>
<link name="l3"/><link name="l4"/><link name="ee"/>
<joint name="j1" type="revolute"><parent link="world"/><child link="l1"/>
<origin xyz="0.22 0.14 2.146"/><axis xyz="0 0 1"/>LIMIT</joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
<origin rpy="-1.570796327 0 0"/><axis xyz="0 0 1"/>LIMIT</joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
<origin rpy="1.570796327 0 0"/><axis xyz="0 0 1"/>LIMIT</joint>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
<origin xyz="0.045 0 0.55" rpy="-1.570796327 0 0"/><axis xyz="0 0 1"/>LIMIT</joint>
<joint name="plate" type="fixed"><parent link="l4"/><child link="ee"/>
<origin xyz="-0.045 -0.35 0" rpy="1.570796327 0 0"/></joint></robot>""".replace(
    "LIMIT", '<limit effort="1" velocity="1" lower="-3" upper="3"/>')
"""The lab model's kinematic chain (Barrett's DH: J1 about +z), joint origins from its URDF."""


def test_lab_conventions_map_the_lab_chain_onto_pacros_exactly():
    lab = pin.buildModelFromXML(LAB_CHAIN)
    lab_data = lab.createData()
    ours = load_pinocchio()
    data = ours.createData()
    ee_lab, ee = lab.getFrameId("ee"), ours.getFrameId("ee")
    rng = np.random.default_rng(3)
    for q in rng.uniform(-1.5, 1.5, (20, 4)):
        pin.framesForwardKinematics(lab, lab_data, q)
        pin.framesForwardKinematics(ours, data, np.r_[LAB.joints(q), 0.0, 0.0])
        lab_pose, pose = lab_data.oMf[ee_lab], data.oMf[ee]
        np.testing.assert_allclose(LAB.rotation @ lab_pose.rotation, pose.rotation, atol=1e-8)
        rel_lab = lab_pose.translation - np.array(LAB.shoulder)
        rel = pose.translation - data.oMi[1].translation
        np.testing.assert_allclose(LAB.vectors(rel_lab), rel, atol=1e-8)
        # Positions back into the lab's world
        back = LAB.positions_to_theirs(pose.translation, data.oMi[1].translation)
        np.testing.assert_allclose(back, lab_pose.translation, atol=1e-8)


def test_without_the_conventions_the_chains_differ():
    lab = pin.buildModelFromXML(LAB_CHAIN)
    lab_data = lab.createData()
    ours = load_pinocchio()
    data = ours.createData()
    q = np.array([0.5, 0.5, 0.5, 0.5])
    pin.framesForwardKinematics(lab, lab_data, q)
    pin.framesForwardKinematics(ours, data, np.r_[q, 0.0, 0.0])
    rel_lab = lab_data.oMf[lab.getFrameId("ee")].translation - np.array(LAB.shoulder)
    rel = data.oMf[ours.getFrameId("ee")].translation - data.oMi[1].translation
    assert np.linalg.norm(LAB.vectors(rel_lab) - rel) > 0.1


# --- readers ----------------------------------------------------------------------------------


def test_lab_reader_converts_joints_and_directions(tmp_path):
    t, q, v, tau, d = _synthetic()
    log = read_log(_lab_file(tmp_path / "log.npz", t, q, v, tau, d), "lab-wam")
    np.testing.assert_allclose(log.q, q, atol=1e-12)
    np.testing.assert_allclose(log.v, v, atol=1e-12)
    np.testing.assert_allclose(log.tau, tau, atol=1e-12)
    np.testing.assert_allclose(log.direction, d, atol=1e-12)
    assert log.t[0] == 0.0 and log.rows == t.size and log.skipped_rows == ()


def test_pacro_format_reads_as_is(tmp_path):
    t, q, v, tau, d = _synthetic()
    np.savez(tmp_path / "log.npz", t=t, q=q, v=v, tau=tau, direction=d)
    log = read_log(tmp_path / "log.npz", "pacro")
    np.testing.assert_allclose(log.q, q)
    np.testing.assert_allclose(log.direction, d)


def test_nan_rows_are_reported_and_skipped_not_interpolated(tmp_path):
    t, q, v, tau, d = _synthetic()
    q[[10, 200]] = np.nan
    tau[50, 2] = np.inf
    log = read_log(_lab_file(tmp_path / "log.npz", t, q, v, tau, d))
    assert log.skipped_rows == (10, 50, 200)
    assert log.rows == t.size - 3
    kept = np.delete(np.arange(t.size), [10, 50, 200])
    np.testing.assert_allclose(log.t, t[kept] - t[0])


@pytest.mark.parametrize("case, message", [
    ("missing", "no array 'torques'"), ("shape", "must be"), ("back", "go back"),
    ("empty", "no usable rows"), ("unit", "not a unit vector"), ("nofile", "no such file"),
])  # fmt: skip
def test_bad_logs_fail_with_one_message(tmp_path, case, message):
    t, q, v, tau, d = _synthetic(50)
    path = tmp_path / "log.npz"
    pos = np.column_stack([q, d])
    if case == "missing":
        np.savez(path, ts=t, pos=pos, vel=v)
    elif case == "shape":
        np.savez(path, ts=t, pos=pos, vel=v[:, :3], torques=tau)
    elif case == "back":
        t[20] = t[18]
        np.savez(path, ts=t, pos=pos, vel=v, torques=tau)
    elif case == "empty":
        pos[1:] = np.nan
        np.savez(path, ts=t, pos=pos, vel=v, torques=tau)
    elif case == "unit":
        pos[5, 4:] *= 2
        np.savez(path, ts=t, pos=pos, vel=v, torques=tau)
    with pytest.raises(LogFileError, match=message):
        read_log(path)
    result = CliRunner().invoke(main, ["log", "import", str(path), "--out",
                                       str(tmp_path / "out")])  # fmt: skip
    assert result.exit_code == 2
    assert result.output.count("\n") == 1 and "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


def test_unknown_format_lists_the_formats():
    with pytest.raises(UnknownNameError, match="lab-wam"):
        read_log(HOLD, "rosbag")


# --- measuring --------------------------------------------------------------------------------


def test_tip_is_pacros_kinematics_of_the_logged_joints_and_direction(tmp_path):
    t, q, v, tau, d = _synthetic()
    run = measure_log(read_log(_lab_file(tmp_path / "log.npz", t, q, v, tau, d)))
    model = LogKinematics(LogModel()).pin_model
    data = model.createData()
    tip = model.getFrameId("pendulum_tip")
    for i in (0, 123, 399):
        # The recorded hinge angles put the model's pole along the logged direction.
        pin.framesForwardKinematics(model, data, run.record.q[i])
        np.testing.assert_allclose(data.oMf[tip].translation, run.record.tip[i], atol=1e-9)
    assert run.kind == "hold"
    np.testing.assert_allclose(run.record.tip_target, np.tile(run.nominal_tip, (t.size, 1)))
    err = np.linalg.norm(run.record.tip - run.nominal_tip, axis=1).mean()
    assert run.position_error_m == pytest.approx(err) == run.lab_figures["hold_m"]


def test_reference_start_is_found():
    t = np.arange(0.0, 30.0, 0.008)
    t_ref = np.arange(0.0, 12.0, 0.008)
    offsets = 0.1 * np.column_stack([np.sin(2 * np.pi * t_ref / 12), np.sin(4 * np.pi * t_ref / 12),
                                     np.zeros_like(t_ref)])  # fmt: skip
    lag = 3.456
    u = t - lag
    rel = np.column_stack([np.interp(u, t_ref, offsets[:, i]) for i in range(3)])
    rel[u < 0] = 0.0
    rel += np.random.default_rng(0).normal(0.0, 0.002, rel.shape)
    assert estimate_start(t, rel, t_ref, offsets) == pytest.approx(lag, abs=0.01)


def test_tracking_excerpt_with_the_lab_reference(tmp_path):
    log = read_log(TRACK)
    run = measure_log(log, ImportSettings(reference=str(EIGHT), reference_start=4.784))
    assert run.kind == "tracking" and run.loops == 1
    assert run.window_s == pytest.approx((4.784, log.duration))
    inside = run.record.t >= 4.784
    # Before the reference starts the target is the nominal tip.
    np.testing.assert_allclose(run.record.tip_target[~inside], run.nominal_tip[None, :].repeat(
        (~inside).sum(), axis=0))  # fmt: skip
    assert 0.005 < run.position_error_m < 0.1  # the real tip follows the eight (cm level)
    assert "tracking_m" in run.lab_figures and "hold_m" not in run.lab_figures
    written = save_log_run(run, tmp_path / "run", plots=False)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["task"] == "real-tracking" and summary["reference_start_s"] == 4.784
    assert {p.name for p in written} == {"summary.json", "run.npz", "index.html"}


def test_cli_import_writes_a_run_folder_that_renders(tmp_path):
    out = tmp_path / "hold"
    result = CliRunner().invoke(main, ["log", "import", str(HOLD), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "lab's hold figure, its way" in result.output
    for name in ("summary.json", "run.npz", "tip.png", "torques.png", "index.html"):
        assert (out / name).is_file()
    result = CliRunner().invoke(main, ["render", str(out), "--fps", "2", "--size", "160x128"])
    assert result.exit_code == 0, result.output
    assert (out / "run.mp4").stat().st_size > 0


def test_import_checks_the_reference_before_work(tmp_path):
    result = CliRunner().invoke(main, ["log", "import", str(HOLD), "--reference",
                                       str(tmp_path / "none.npz"), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "no such file" in result.output
    assert not (tmp_path / "o").exists()


# --- the model against the arm ----------------------------------------------------------------

TRUE = JointParams(damping=(1.0, 0.8, 0.6, 0.3), armature=(0.1, 0.08, 0.05, 0.02))


def _simulated_log(tmp_path, seconds: float = 14.0, tilt_x: float = 0.0) -> Path:
    """A lab-wam log of MuJoCo's arm with known damping and armature (no Coulomb friction),
    its pendulum held near upright by a hinge spring (the arm's torques are exact anyway);
    ``tilt_x`` turns the base about x (gravity gains -9.81 sin(tilt) along y) [rad]."""
    model = LogModel()
    params = replace(model.params(), damping=TRUE.damping, armature=TRUE.armature)
    m = load_mujoco(params)
    m.jnt_stiffness[4:] = 20.0
    m.opt.gravity[:] = (0.0, -9.81 * math.sin(tilt_x), -9.81 * math.cos(tilt_x))
    d = mujoco.MjData(m)
    q0 = np.array([0.0, -1.3, 0.0, 1.3, 0.0, 0.0])
    d.qpos[:] = q0
    mujoco.mj_forward(m, d)
    tip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "pendulum_tip")
    base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "pendulum_base")
    rows = []
    freq = np.array([0.4, 0.3, 0.5, 0.6])
    for k in range(int(seconds / m.opt.timestep)):
        t = k * m.opt.timestep
        target = q0[:4] + 0.3 * np.sin(2 * np.pi * freq * t)
        d.ctrl[:] = d.qfrc_bias[:4] + 60.0 * (target - d.qpos[:4]) - 8.0 * d.qvel[:4]
        if k % 4 == 0:
            p = d.site_xpos[tip] - d.site_xpos[base]
            unit = p / np.linalg.norm(p)
            rows.append((t, d.qpos[:4].copy(), d.qvel[:4].copy(), d.ctrl.copy(), unit))
        mujoco.mj_step(m, d)
    t, q, v, tau, dirs = (np.array(x) for x in zip(*rows, strict=True))
    return _lab_file(tmp_path / f"sim_{tilt_x:g}.npz", t, q, v, tau, dirs)


@pytest.fixture(scope="module")
def sim_log(tmp_path_factory):
    return read_log(_simulated_log(tmp_path_factory.mktemp("sim")))


def test_the_model_explains_a_simulated_log_with_its_true_parameters(sim_log):
    true = residual_rms(sim_log, TRUE)[0]
    none = residual_rms(sim_log, "none")[0]
    assert true < 0.1 * none  # the right model explains the torques; no friction does not
    comparison = compare(sim_log, friction="none")
    assert comparison.gravity_included
    assert comparison.joints[1].shares["gravity"] > 0.5


def test_identify_recovers_damping_and_armature(sim_log, tmp_path):
    ident = identify([sim_log])
    np.testing.assert_allclose(ident.params.damping, TRUE.damping, rtol=0.15, atol=0.05)
    np.testing.assert_allclose(ident.params.armature, TRUE.armature, rtol=0.15, atol=0.01)
    assert max(abs(c) for c in ident.params.coulomb) < 0.1
    for name in ("damping", "armature"):
        for value, (lo, hi) in zip(getattr(ident.params, name), ident.ci95[name], strict=True):
            assert lo <= value <= hi
    path = tmp_path / "params.json"
    path.write_text(ident.document())
    assert read_joint_params(path) == ident.params
    applied = ModelOptions(friction=str(path)).apply(LogModel().params())
    assert applied.damping == ident.params.damping and applied.armature == ident.params.armature


def test_gravity_compensated_torques_are_told_apart(sim_log):
    kin = LogKinematics(LogModel())
    s = signals(sim_log, kin)
    del s
    zero = np.zeros(6)
    model, data = kin.pin_model, kin.data
    gravity = np.array([pin.rnea(model, data, np.r_[q, 0.0, 0.0], zero, zero)[:4]
                        for q in sim_log.q])  # fmt: skip
    compensated = replace(sim_log, tau=sim_log.tau - gravity)
    assert not compare(compensated, friction="none").gravity_included


def test_lean_follows_the_pivot_only_in_the_right_frames():
    """The real excerpt: with the lab's conventions the pivot's acceleration follows g x lean
    on the same axes; read as if in pacro's conventions it does not."""
    right = read_log(TRACK, "lab-wam")
    arrays = np.load(TRACK)
    wrong = replace(right, q=arrays["pos"][:, :4], direction=arrays["pos"][:, 4:] /
                    np.linalg.norm(arrays["pos"][:, 4:], axis=1, keepdims=True))  # fmt: skip
    kin = LogKinematics(LogModel())
    m_right, r2_right = lean_consistency(kin, signals(right, kin))
    m_wrong, r2_wrong = lean_consistency(kin, signals(wrong, kin))
    def diagonal(m):  # share of the gain on the diagonal
        return (abs(m[0, 0]) + abs(m[1, 1])) / np.abs(m).sum()

    assert m_right[0, 0] > 0 and m_right[1, 1] > 0 and diagonal(m_right) > 0.9
    assert diagonal(m_wrong) < 0.2  # the lean drives the other axis: a rotated world
    assert r2_right > 0.3


def test_identify_cli_writes_params_that_run_options_accept(tmp_path):
    out = tmp_path / "p.json"
    result = CliRunner().invoke(main, ["identify", str(TRACK), "--test", str(HOLD), "--out",
                                       str(out), "--corrections"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "below the default" in result.output and "corrections: base tilt" in result.output
    doc = json.loads(out.read_text())
    assert doc["format"] == "pacro-joint-params" and str(HOLD) in doc["tests"]
    assert set(doc["corrections"]) == {"tilt_rad", "payload_kg", "cv_rms_nm", "supported"}
    result = CliRunner().invoke(main, ["validate-log", str(HOLD), "--friction", str(out)])
    assert result.exit_code == 0, result.output
    assert "include gravity" in result.output
    result = CliRunner().invoke(main, ["run-setpoint", "--plant-friction", str(out),
                                       "--show-settings"])  # fmt: skip
    assert result.exit_code == 0, result.output
    bad = CliRunner().invoke(main, ["run-setpoint", "--friction", str(tmp_path / "x.json")])
    assert bad.exit_code == 2 and "no such parameter file" in bad.output


def test_joint_params_reject_bad_files(tmp_path):
    path = tmp_path / "p.json"
    path.write_text("{}")
    with pytest.raises(ModelFileError, match="pacro-joint-params"):
        read_joint_params(path)
    path.write_text(dumps(JointParams()).replace('"damping": [', '"damping": [1, '))
    with pytest.raises(ModelFileError, match="bad field"):
        read_joint_params(path)
    with pytest.raises(ParameterError):
        JointParams(damping=(-1.0, 0.0, 0.0, 0.0))


# --- simulation beside the real run -----------------------------------------------------------


def test_lab_reference_task_is_relative_rotated_and_looped():
    task = FileTask(str(EIGHT), format="lab-wam", loops=2)
    p0 = np.array([0.1, 0.2, 0.3])
    traj = task.build(p0, None, 0.002)
    raw = np.load(EIGHT)["pos"][:, 0, :]
    assert traj.t[-1] == pytest.approx(2 * raw.shape[0] * 0.008 - 0.008)
    np.testing.assert_allclose(traj.p[0], p0, atol=1e-9)
    k = int(round(1.0 / 0.002))  # t = 1 s is sample 125 of the 8 ms reference
    np.testing.assert_allclose(traj.p[k] - p0, LAB.vectors(raw[125]), atol=1e-9)
    with pytest.raises(UnknownNameError):
        FileTask(str(EIGHT), format="bag")


def test_initial_q_is_validated_and_used():
    from pacro.control import SetpointTask, prepare

    with pytest.raises(ParameterError, match="initial_q"):
        RunConfig(initial_q=(0.0, 1.0))
    q = (0.05, -1.25, 0.02, 1.31, 0.01, -0.02)
    prepared = prepare(SetpointTask("x", 0.0, -1), RunConfig(configuration="lab",
                                                            controller="mpc", initial_q=q))
    np.testing.assert_allclose(prepared.q0, q)


def test_run_trajectory_takes_the_lab_reference_and_a_log_start(tmp_path):
    args = ["run-trajectory", "--reference", str(EIGHT), "--format", "lab-wam", "--loops", "1",
            "--config", "lab", "--start-from", str(HOLD), "--show-settings"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    settings = json.loads(result.output)
    q0 = settings["settings"]["initial_q"]
    log = read_log(HOLD)
    np.testing.assert_allclose(q0[:4], log.q[0])
    both = CliRunner().invoke(main, ["run-trajectory", str(EIGHT), "--reference", str(EIGHT)])
    assert both.exit_code == 2
    assert math.isfinite(q0[4]) and math.isfinite(q0[5])


def test_pacro_format_with_a_rows_reference(tmp_path):
    t = np.arange(0.0, 8.0, 0.008)
    n = t.size
    q = np.tile([0.0, -1.3, 0.0, 1.3], (n, 1))
    d = np.tile([0.0, 0.0, 1.0], (n, 1))
    np.savez(tmp_path / "log.npz", t=t, q=q, v=np.zeros((n, 4)), tau=np.zeros((n, 4)),
             direction=d)  # fmt: skip
    tr = 0.008 * np.arange(375)
    ref = np.column_stack([tr, 0.05 * np.sin(tr), np.zeros(375), np.zeros(375)])
    np.savetxt(tmp_path / "ref.csv", ref, delimiter=",", header="t,x,y,z")
    run = measure_log(read_log(tmp_path / "log.npz", "pacro"),
                      ImportSettings(reference=str(tmp_path / "ref.csv"), reference_start=2.0,
                                     loops=1))
    # The arm holds still: the error is the reference's own offset while it plays.
    inside = (run.record.t >= 2.0) & (run.record.t <= 2.0 + ref[-1, 0])
    expected = np.abs(np.interp(run.record.t[inside] - 2.0, ref[:, 0], ref[:, 1])).mean()
    assert run.position_error_m == pytest.approx(expected, rel=1e-6)
    # Played as often as the log holds: twice, the second play from 5 s (375 samples of 8 ms).
    looped = measure_log(read_log(tmp_path / "log.npz", "pacro"),
                         ImportSettings(reference=str(tmp_path / "ref.csv"), reference_start=2.0))
    assert looped.loops == 2
    k = int(np.searchsorted(looped.record.t, 5.5))
    u = looped.record.t[k] - 5.0
    np.testing.assert_allclose(looped.record.tip_target[k] - looped.nominal_tip,
                               [0.05 * np.sin(u), 0.0, 0.0], atol=1e-6)


@pytest.mark.parametrize("args, message", [
    (["identify", "missing.npz", "--out", "p.json"], "no such file"),
    (["identify", str(HOLD), "--out", "p.txt"], "PARAMS.json"),
    (["validate-log", str(HOLD), "--friction", "sticky"], "valid choices"),
    (["validate-log", str(HOLD), "--cutoff", "100"], "Nyquist"),
    (["log", "import", str(HOLD), "--format", "bag", "--out", "o"], "bag"),
])  # fmt: skip
def test_log_commands_reject_bad_input_in_one_line(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not any(tmp_path.iterdir())


def test_estimator_takes_an_identified_params_file(tmp_path):
    from pacro.control import SensingSettings
    from pacro.rig.sensing import EstimatedSensing

    path = tmp_path / "p.json"
    path.write_text(dumps(JointParams(damping=(1.5, 1.0, 0.5, 0.25), coulomb=(1.0, 0.8, 0.4, 0.2))))
    sensing = SensingSettings(markers=4, estimator_friction=str(path))
    model = load_pinocchio(replace(LogModel().params(), markers=(0.4, 0.6, 0.8, 1.0)))
    chain = EstimatedSensing(sensing, model, model.nq, 0.002)
    assert tuple(chain.filter.s.damping) == (1.5, 1.0, 0.5, 0.25)
    assert tuple(chain.filter.s.coulomb) == (1.0, 0.8, 0.4, 0.2)
    with pytest.raises(UnknownNameError, match="PARAMS.json"):
        SensingSettings(markers=4, estimator_friction="sticky")


def test_corrections_find_a_tilted_base_and_reject_a_level_one(sim_log, tmp_path):
    from pacro.logs.corrections import check_corrections

    level = check_corrections([sim_log])
    assert not level.supported
    assert max(abs(a) for a in level.tilt_rad) < math.radians(0.1)
    tilted = check_corrections([read_log(_simulated_log(tmp_path, tilt_x=math.radians(2.0)))])
    assert tilted.supported
    assert math.degrees(tilted.tilt_rad[0]) == pytest.approx(2.0, abs=0.1)
    assert abs(math.degrees(tilted.tilt_rad[1])) < 0.1
    assert abs(tilted.payload_kg) < 0.05
