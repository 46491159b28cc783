"""The state estimator: linearisation, late frames, gate, and estimates against MuJoCo's truth."""

import mujoco
import numpy as np
import pytest

from pacro.control import PlantSettings, RunConfig, SetpointTask, prepare
from pacro.estimation import EkfSettings, ExtendedKalmanFilter
from pacro.exceptions import ParameterError
from pacro.models import load_pinocchio, preset_params

DT = 0.002


@pytest.fixture(scope="module")
def model():
    return load_pinocchio(preset_params("default", "rotated"))


def _x0(model):
    from pacro.models import get_configuration

    return np.concatenate([np.array(get_configuration("rotated").q), np.zeros(model.nv)])


def _step(f, z, u, h):
    f.z[:] = z
    f._propagate(h, u)
    return f.z.copy()


@pytest.mark.parametrize("friction", [{}, {"damping": (1.3, 0.5, 1.5, 0.15),
                                             "coulomb": (1.7, 1.4, 0.7, 0.85)},
                                      {"armature": 0.2, "frame_bias": 0.01}])
def test_the_linearisation_matches_finite_differences(model, friction):
    f = ExtendedKalmanFilter(model, EkfSettings(coulomb_velocity=0.5, **friction), dt=DT)
    rng = np.random.default_rng(1)
    z = np.concatenate([_x0(model) + rng.normal(0, 0.05, 12), rng.normal(0, 0.5, 4),
                        rng.uniform(0.0, 0.005, f.nz - 16)])  # bias, rotor inertia
    u = rng.normal(0, 2.0, 4)
    f.z[:] = z
    f._propagate(DT, u)
    F = f._F.copy()
    eps, fd = 1e-6, np.zeros_like(F)
    for i in range(z.size):
        dz = np.zeros_like(z)
        dz[i] = eps
        fd[:, i] = (_step(f, z + dz, u, DT) - _step(f, z - dz, u, DT)) / (2 * eps)
    np.testing.assert_allclose(F, fd, atol=1e-6, rtol=1e-4)


def _direction(model, q):
    import pinocchio as pin

    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    r = (data.oMf[model.getFrameId("pendulum_tip")].translation
         - data.oMi[model.getJointId("pendulum_x")].translation)
    return r / np.linalg.norm(r)


def test_the_direction_model_matches_finite_differences(model):
    f = ExtendedKalmanFilter(model, dt=DT)
    rng = np.random.default_rng(2)
    x0 = _x0(model)
    x0[4:6] = (0.4, -0.3)  # tilted: the model holds at any tilt
    f.reset(x0)
    q = x0[:6]
    u = _direction(model, q)
    assert f.update_direction(u, f.t)  # no innovation: the estimate stays
    np.testing.assert_allclose(f.state, x0, atol=1e-12)
    eps, fd = 1e-6, np.zeros((3, 6))
    for i in range(6):
        dq = np.zeros(6)
        dq[i] = eps
        fd[:, i] = (_direction(model, q + dq) - _direction(model, q - dq)) / (2 * eps)
    H = f._H[:, :6]
    # H's rows are two unit vectors across u, applied to du/dq.
    # du/dq is across u (rank 2), so E is found up to a multiple of u: take it across u.
    E = np.linalg.lstsq(fd.T, H.T, rcond=None)[0].T
    E -= np.outer(E @ u, u)
    np.testing.assert_allclose(E @ fd, H, atol=1e-7)
    np.testing.assert_allclose(E @ E.T, np.eye(2), atol=1e-6)
    # A tilted measurement moves the hinges towards it, not the arm's encoders' states much.
    f.reset(x0)
    x1 = x0.copy()
    x1[4] += 0.01
    assert f.update_direction(_direction(model, x1[:6]), f.t)
    assert abs(f.state[4] - x0[4]) > 0.5 * 0.01 * f.P[4, 4] / (f.P[4, 4] + 2e-3**2) - 1e-6
    assert f.state[4] > x0[4]
    _ = rng


def _drive(filters, model, steps, frames):
    """Run filters on a fixed torque sequence; ``frames`` maps step -> list of (f, y, t)."""
    rng = np.random.default_rng(0)
    x0 = _x0(model)
    for f in filters:
        f.reset(x0)
    for k in range(1, steps + 1):
        u = rng.normal(0, 1.0, 4)
        y = x0[:4] + rng.normal(0, 5e-4, 4)
        for f in filters:
            f.apply(u)
            f.predict()
            f.update_joints(y)
        for f, hinge, t in frames.get(k, []):
            f.update_frame(hinge, t)


def test_a_late_frame_gives_the_estimate_of_an_early_one(model):
    a, b, c = (ExtendedKalmanFilter(model, dt=DT) for _ in range(3))
    y = np.array([0.002, -0.001])
    t_grid, t_off = 5 * DT, 5 * DT + 0.0007  # on the 2 ms grid, and between two steps
    # a: the grid frame on time; b: the same 4 steps late; c: the off-grid frame 1 step late,
    # b also gets that one 4 steps late.
    frames = {5: [(a, y, t_grid)], 9: [(b, y, t_grid)], 6: [(a, y, t_off), (c, y, t_off)],
              10: [(b, y, t_off)]}  # fmt: skip
    _drive([a, b, c], model, 12, frames)
    # The replay re-propagates through each step's stored linearisation: equal to the
    # second order of the frame's correction (1e-3 rad here), far below any sensor's noise.
    # c differs from a only by the grid frame it never saw: that frame's effect.
    effect = np.abs(a.z - c.z).max()
    assert np.abs(b.z - a.z).max() < 0.01 * effect
    assert np.linalg.norm(b.P - a.P) < 1e-3 * np.linalg.norm(a.P)
    assert b.stats.replayed_steps > 0 and b.stats.frame_updates == 2


def test_the_gate_rejects_an_outlier_and_old_frames_are_dropped(model):
    f = ExtendedKalmanFilter(model, EkfSettings(history=0.01), dt=DT)
    _drive([f], model, 10, {})
    before, rejected = f.z.copy(), f.stats.rejected
    assert not f.update_frame(np.radians([30.0, 0.0]), f.t)
    assert f.stats.rejected == rejected + 1
    np.testing.assert_array_equal(f.z, before)
    assert not f.update_frame(np.zeros(2), f.t - 0.05)
    assert f.stats.too_old == 1
    assert not f.update_frame(np.zeros(2), f.t + 0.01)  # from the future: refused


def test_settings_are_validated(model):
    with pytest.raises(ParameterError, match="gate_probability"):
        EkfSettings(gate_probability=1.0)
    with pytest.raises(ParameterError, match="joint_noise"):
        EkfSettings(joint_noise=0.0)
    with pytest.raises(ParameterError, match="dt"):
        ExtendedKalmanFilter(model, dt=float("nan"))


def _plant_and_filter(task, plant, settings=None):
    """A 3 s run's models, MuJoCo at rest at its start, an EKF and the controller reset there."""
    p = prepare(task, RunConfig(duration=3.0, plant=plant))
    m, d = p.mj_model, mujoco.MjData(p.mj_model)
    d.qpos[:] = p.q0
    mujoco.mj_forward(m, d)
    f = ExtendedKalmanFilter(p.pin_model, settings, dt=DT)
    x = np.concatenate([d.qpos, d.qvel])
    f.reset(x)
    p.controller.reset(x)
    return p, m, d, f


def test_it_tracks_mujocos_pendulum_and_learns_a_torque_bias():
    bias = 0.5  # [N m] on every arm joint, unknown to the planner
    p, m, d, f = _plant_and_filter(SetpointTask("x", 0.1, -1), PlantSettings(torque_bias=bias))
    rng = np.random.default_rng(0)
    frame_noise, period, latency = 2e-3, 1 / 120, 0.008
    pending, next_frame, errors = [], period, []
    for k in range(1500):
        t = k * DT
        x = np.concatenate([d.qpos, d.qvel])
        if k:
            f.predict()
            f.update_joints(d.qpos[:4] + rng.normal(0, 5e-4, 4))
            while pending and pending[0][0] <= t + 1e-12:
                _, taken, y = pending.pop(0)
                f.update_frame(y, taken)
        if next_frame <= t + 1e-12:  # frames at 120 Hz, taken on the step grid here
            y = d.qpos[4:6] + rng.normal(0, frame_noise, 2)
            pending.append((t + latency, t, y))
            next_frame += period
        u = p.controller.step(x, t)  # the controller reads the truth; the filter follows
        f.apply(u)
        d.ctrl[:] = u + bias
        mujoco.mj_step(m, d)
        errors.append(f.state - x)
    e = np.array(errors)[500:]
    rms_angle = np.sqrt((e[:, 4:6] ** 2).mean())
    assert rms_angle < 0.8 * frame_noise  # better than a single frame
    np.testing.assert_allclose(f.disturbance, bias, atol=0.15)
    assert f.stats.rejected == 0 and f.stats.frame_updates > 300


def test_computation_delay_forecasts_the_state_its_torques_act_on():
    from pacro.control import MpcSettings, run

    task = SetpointTask("x", 0.1, -1)
    base = run(task, RunConfig(duration=1.0))
    one = run(task, RunConfig(duration=1.0, mpc=MpcSettings(compute_delay=1)))
    assert not np.array_equal(one.record.tau, base.record.tau)  # the delay is applied
    assert one.outcome == "balanced"
    late = run(task, RunConfig(duration=1.0, mpc=MpcSettings(compute_delay=10)))  # 20 ms
    assert late.outcome == "balanced" and not np.array_equal(late.record.tau, base.record.tau)
    assert late.metrics.position_error_m == pytest.approx(base.metrics.position_error_m,
                                                          rel=0.05)  # fmt: skip
    with pytest.raises(ParameterError, match="compute_delay"):
        MpcSettings(horizon=5, factor=2, compute_delay=9)


def test_the_unmodelled_torque_is_the_disturbance_minus_the_modelled_friction(model):
    s = EkfSettings(damping=(1.0, 2.0, 0.0, 0.5), coulomb=(1.5, 0.0, 0.7, 0.2))
    f = ExtendedKalmanFilter(model, s, dt=DT)
    x = _x0(model)
    x[6:10] = (0.2, -0.1, 0.0, 1.0)
    f.reset(x)
    f.z[12:] = (0.3, -0.2, 0.1, 0.0)
    v = x[6:10]
    friction = np.multiply(s.damping, v) + np.multiply(s.coulomb, np.tanh(v / s.coulomb_velocity))
    np.testing.assert_allclose(f.unmodelled_torque, f.disturbance - friction, atol=1e-12)


def test_compensation_removes_most_of_the_steady_tilt_friction_leaves():
    """The identified friction in the plant only, exact sensing, the EKF in the loop."""
    from pacro.control import SensingSettings, run

    task = SetpointTask("x", 0.1, -1)
    runs = {c: run(task, RunConfig(duration=3.0, plant=PlantSettings(friction="identified"),
                                   sensing=SensingSettings(estimator="ekf",
                                                           compensate_disturbance=c)))
            for c in (False, True)}  # fmt: skip
    off, on = (runs[c].metrics for c in (False, True))
    assert runs[True].outcome == "balanced"
    assert on.angle_error_deg < 0.8 * off.angle_error_deg
    assert on.position_error_m < off.position_error_m


def test_the_pole_direction_error_is_free_of_the_hinges_parametrisation():
    from pacro.models import get_configuration
    from pacro.runs.metrics import estimator_metrics

    for name, hinge, ratio in (("rotated", 4, (0.9, 1.1)), ("human-like", 4, (0.0, 0.1))):
        m = load_pinocchio(preset_params("default", get_configuration(name).mount))
        q = np.tile(np.array(get_configuration(name).q), (5, 1))
        v = np.zeros_like(q)
        est = np.concatenate([q, v], axis=1)
        est[:, hinge] += 0.01  # the first hinge off by 0.01 rad
        e = estimator_metrics(q, v, est, (), m)
        # Per axis: 0.01 rad on one of two axes is 0.01 / sqrt(2) pooled over both.
        lo, hi = ratio
        assert lo * 0.01 / np.sqrt(2) <= np.radians(e["estimator_direction_rms_deg"]) \
            <= hi * 0.01 / np.sqrt(2) + 1e-9
        assert np.radians(e["estimator_angle_rms_deg"]) == pytest.approx(0.01 / np.sqrt(2))


def test_estimator_options_alone_leave_the_sensing_exact():
    from pacro.control import SensingSettings

    assert SensingSettings(compensate_disturbance=False).exact
    assert SensingSettings(estimator_friction="identified").exact
    assert not SensingSettings(estimator="ekf").exact


def _biased_run(frame_bias: float, bias=(0.01, -0.006), steps=2500):
    """A hold in MuJoCo (the controller reads the truth) whose frames are biased by ``bias``."""
    import pinocchio as pin

    p = prepare(SetpointTask("x", 0.0, -1), RunConfig(duration=steps * DT))
    m, d = p.mj_model, mujoco.MjData(p.mj_model)
    d.qpos[:] = p.q0
    mujoco.mj_forward(m, d)
    model = p.pin_model
    data = model.createData()
    f = ExtendedKalmanFilter(model, EkfSettings(frame_bias=frame_bias), dt=DT)
    rng = np.random.default_rng(3)
    x = np.concatenate([d.qpos, d.qvel])
    f.reset(x)
    p.controller.reset(x)
    tip, pivot = model.getFrameId("pendulum_tip"), model.getJointId("pendulum_x")
    errors = []
    for k in range(steps):
        t = k * DT
        x = np.concatenate([d.qpos, d.qvel])
        if k:
            f.predict()
            f.update_joints(d.qpos[:4] + rng.normal(0, 5e-4, 4))
        if k % 4 == 0:  # a frame every 8 ms, of the pole seen off by the bias
            pin.framesForwardKinematics(model, data, d.qpos)
            r = data.oMf[tip].translation - data.oMi[pivot].translation
            u = r / np.linalg.norm(r) + np.array([*bias, 0.0]) + rng.normal(0, 1e-3, 3)
            f.update_direction(u / np.linalg.norm(u), t)
        ctrl = p.controller.step(x, t)
        f.apply(ctrl)
        d.ctrl[:] = ctrl
        mujoco.mj_step(m, d)
        errors.append(f.state[4:6] - d.qpos[4:6])
    return f, np.abs(np.array(errors)[-250:]).mean()


def test_it_learns_a_frame_bias_and_then_sees_the_pole_itself():
    learned, error = _biased_run(0.01)
    np.testing.assert_allclose(learned.frame_bias, (0.01, -0.006), atol=2.5e-3)
    _, unlearned = _biased_run(0.0)
    assert unlearned > 4e-3  # the bias goes into the hinge estimate without the state
    assert error < 0.3 * unlearned


def test_the_frame_bias_enters_the_direction_model_as_its_derivative(model):
    f = ExtendedKalmanFilter(model, EkfSettings(frame_bias=0.01), dt=DT)
    x0 = _x0(model)
    f.reset(x0)
    assert f.nz == 18 and f.frame_bias.shape == (2,)
    f.z[f._b] = (0.004, -0.002)
    f._store()  # a frame is applied to the stored estimate of its instant
    u = _direction(model, x0[:6]) + np.array([0.004, -0.002, 0.0])
    before = f.z.copy()
    assert f.update_direction(u / np.linalg.norm(u), f.t)  # what the model predicts: no move
    np.testing.assert_allclose(f.z, before, atol=1e-9)
    # H's bias columns against finite differences of the biased direction's across-pole part
    E = np.linalg.svd(np.eye(3) - np.outer(u, u) / (u @ u))[0][:, :2].T  # any basis across u
    basis = f._H[:, f._b]
    eps, fd = 1e-6, np.zeros((3, 2))
    for i in range(2):
        db = np.zeros(3)
        db[i] = eps
        up, um = u + db, u - db
        fd[:, i] = (up / np.linalg.norm(up) - um / np.linalg.norm(um)) / (2 * eps)
    # the filter's rows span the same plane as E: compare through a 2x2 rotation
    R = np.linalg.lstsq((E @ fd).T, basis.T, rcond=None)[0].T
    # (to first order in the bias: its normalisation scales the columns by 1 / |u + b|)
    np.testing.assert_allclose(R @ E @ fd, basis, atol=1e-3)
    np.testing.assert_allclose(R @ R.T, np.eye(2), atol=1e-3)


def test_it_learns_the_rotor_inertia_its_model_lacks_and_leaves_the_planners_alone():
    armature = 0.2  # [kg m^2] on every arm joint of the plant, none in the model
    p, m, d, f = _plant_and_filter(SetpointTask("x", 0.0, -1), PlantSettings(armature=armature),
                                   EkfSettings(armature=0.2))  # fmt: skip
    rng = np.random.default_rng(4)
    for k in range(1500):
        t = k * DT
        x = np.concatenate([d.qpos, d.qvel])
        if k:
            f.predict()
            f.update_joints(d.qpos[:4] + rng.normal(0, 5e-4, 4))
        # the controller reads the truth; a few newton-metres at 3-5 Hz excite the arm
        u = p.controller.step(x, t) + 3.0 * np.sin(2 * np.pi * np.array([3, 4, 5, 3.5]) * t)
        f.apply(u)
        d.ctrl[:] = u
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(f.armature, armature, atol=0.08)
    assert np.all(p.pin_model.armature == 0.0)  # the filter changed its own copy only


def test_an_online_controller_takes_the_learned_inertia_into_its_model():
    p = prepare(SetpointTask("x", 0.0, -1), RunConfig(duration=1.0))
    c, model = p.controller, p.controller.factory.model
    x0 = np.concatenate([p.q0, np.zeros(model.nv)])
    c.reset(x0)
    a0 = np.array(model.armature[:4])
    running, data = c.problem.runningModels[0], c.problem.runningDatas[0]
    u = np.ones(running.nu)
    running.calc(data, x0, u)
    before = np.array(data.xnext)
    c.adapt_inertia(np.array([0.1, 0.2, -5.0, 0.0]))  # never below no inertia
    np.testing.assert_allclose(model.armature[:4], np.maximum(a0 + [0.1, 0.2, -5.0, 0.0], 0.0))
    running.calc(data, x0, u)
    assert not np.allclose(data.xnext, before)  # the problem's dynamics see it
    c.reset(x0)
    np.testing.assert_array_equal(model.armature[:4], a0)


def test_under_unmodelled_rotor_inertia_the_adapting_pmpc_tracks_better_and_smoother(
        monkeypatch):  # fmt: skip
    """The rig's drawn arm (its rotor inertia), a controller's model without any: a circle."""
    from dataclasses import replace

    from pacro.control import CircleTask, run
    from pacro.control.mpc import MpcController
    from pacro.rig.presets import LAB

    task = CircleTask(radius=0.1, omega=1, plane="xz")
    config = LAB.apply(RunConfig(duration=2.0))
    config = replace(config, model=replace(config.model, friction="none"))

    def go(armature):
        return run(task, replace(config, sensing=replace(config.sensing,
                                                         estimator_armature=armature)))

    assert go(0.0).fell  # the inertia unlearned: the pendulum falls
    adapted = go(0.2)
    monkeypatch.delattr(MpcController, "adapt_inertia")
    learned = go(0.2)  # the estimator learns it, the controller's model stays without
    assert adapted.outcome == "balanced" and learned.outcome == "balanced"
    a, b = adapted.metrics, learned.metrics
    assert a.run_position_error_m < 0.85 * b.run_position_error_m
    assert a.torque_rate_nm[0] < 0.6 * b.torque_rate_nm[0]
