"""The plant as it differs from the planner: mismatch, sensors, delay, torque errors, pushes."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import (
    Disturbances,
    PlantSettings,
    Push,
    RunConfig,
    SensingSettings,
    SetpointTask,
    prepare,
    run,
    simulate,
)
from pacro.exceptions import ParameterError, UnknownNameError
from pacro.models import IDENTIFIED_FRICTION, generate, load_mujoco, preset_params
from pacro.validate import BUILTIN_FRAMES, ModelPair, ValidationSettings, validate_pair

Q0 = np.array([0, -0.78, 0, 2.37, 0, 0])


class Ramp:
    """A controller that commands k * (1, 2, 3, 4) mN m at step k and remembers what it read."""

    def reset(self, x0):
        self.k, self.seen = 0, []

    def step(self, x, t):
        self.seen.append(x.copy())
        self.k += 1
        return 1e-3 * (self.k - 1) * np.array([1.0, 2.0, 3.0, 4.0])


def _sim(steps=40, **kw):
    model = load_mujoco(preset_params("default", "rotated"))
    ctrl = Ramp()
    rec = simulate(model, ctrl, Q0, np.zeros((steps, 3)), steps, **kw)
    return rec, ctrl


def test_friction_plant_has_mujoco_damping_and_frictionloss_and_planner_none():
    p = prepare(SetpointTask(), RunConfig(plant=PlantSettings(friction="identified"),
                                          duration=0.1))  # fmt: skip
    mm = p.mj_model
    assert np.allclose(mm.dof_damping[:4], IDENTIFIED_FRICTION["damping"])
    assert np.allclose(mm.dof_frictionloss[:4], IDENTIFIED_FRICTION["coulomb"])
    assert np.all(p.pin_model.damping == 0) and p.params.friction == (0.0,) * 4


@pytest.mark.parametrize(
    ("plant", "expected"),
    [
        (PlantSettings(friction="identified"),
         {(q, j) for q in ("damping", "friction") for j in ("shoulder_yaw", "shoulder_pitch",
                                                             "shoulder_roll", "elbow")}),
        (PlantSettings(pendulum_mass=0.55), {("body mass", "pendulum"), ("body inertia",
                                                                         "pendulum")}),
        (PlantSettings(armature=0.1), {("armature", j) for j in ("shoulder_yaw",
                                       "shoulder_pitch", "shoulder_roll", "elbow")}),
    ],
)  # fmt: skip
def test_validation_of_planner_against_plant_reports_exactly_the_mismatch(plant, expected):
    planner = preset_params("default", "rotated")
    urdf = generate(planner).urdf
    mjcf = generate(plant.apply(planner)).mjcf
    pair = ModelPair.load(urdf, mjcf, is_text=True, frames=BUILTIN_FRAMES)
    report = validate_pair(pair, ValidationSettings(samples=30, rollout_time=0.1))
    assert {(d.quantity, d.item) for d in report.discrepancies} == expected


def test_delay_applies_torques_late_and_scale_bias_apply():
    rec, _ = _sim(disturbances=Disturbances(delay_steps=3))
    assert np.array_equal(rec.tau_applied[3:], rec.tau[:-3])
    assert np.array_equal(rec.tau_applied[:3], np.repeat(rec.tau[:1], 3, axis=0))
    scaled, _ = _sim(plant=PlantSettings(torque_scale=0.9, torque_bias=1.5))
    assert np.allclose(scaled.tau_applied, 0.9 * scaled.tau + 1.5)
    exact, _ = _sim()
    assert np.array_equal(exact.tau_applied, exact.tau)


def test_a_push_applies_the_requested_impulse():
    push = Push(time=0.02, impulse=0.3, axis="-y", body="tip", duration=0.01)
    rec, _ = _sim(disturbances=Disturbances(pushes=(push,)))
    impulse = rec.push_force.sum(axis=0) * 0.002
    assert np.allclose(impulse, [0, -0.3, 0], atol=1e-12)
    assert np.count_nonzero(rec.push_force[:, 1]) == 5  # 10 ms of 2 ms steps, from t = 20 ms
    calm, _ = _sim()
    assert np.abs(rec.tip[-1] - calm.tip[-1]).max() > 1e-5  # and it moves the tip


def test_sensing_noise_is_seeded_quantised_and_pendulum_measurement_is_held_and_late():
    _, a = _sim(sensing=SensingSettings(joint_noise=1e-3, seed=4))
    _, b = _sim(sensing=SensingSettings(joint_noise=1e-3, seed=4))
    _, exact = _sim()
    assert np.array_equal(np.array(a.seen), np.array(b.seen))
    noise = np.array(a.seen)[:, :6] - np.array(exact.seen)[:, :6]
    assert 5e-4 < noise.std() < 2e-3
    _, q = _sim(sensing=SensingSettings(encoder_resolution=1e-3))
    read = np.array(q.seen)[:, :4]
    assert np.allclose(read / 1e-3, np.round(read / 1e-3), atol=1e-9)
    _, slow = _sim(sensing=SensingSettings(pendulum_rate_hz=100.0, pendulum_latency_s=0.004,
                                           estimator="none"))  # the raw, held reading
    seen = np.array(slow.seen)[:, 4:6]
    assert np.array_equal(seen[0], seen[4]) and np.array_equal(seen[5], seen[9])  # 5-step hold
    true = np.array(exact.seen)[:, 4:6]
    assert np.array_equal(seen[10], true[8])  # the sample at step 10 is 2 steps (4 ms) old


def test_settings_reject_bad_values_with_parameter_errors():
    with pytest.raises(ParameterError, match="torque_scale"):
        PlantSettings(torque_scale=0)
    with pytest.raises(UnknownNameError, match="none, identified"):
        PlantSettings(friction="sticky")
    with pytest.raises(UnknownNameError, match="tip, forearm"):
        Push(1.0, 0.1, body="elbow")
    with pytest.raises(ParameterError, match="delay_steps"):
        Disturbances(delay_steps=-1)
    with pytest.raises(ParameterError, match="joint_noise"):
        SensingSettings(joint_noise=float("nan"))


def test_run_options_reach_the_run_and_its_summary(tmp_path):
    out = tmp_path / "d"
    result = CliRunner().invoke(main, [
        "run-setpoint", "--duration", "0.3", "--pendulum-length", "0.35", "--plant-friction",
        "identified", "--plant-pendulum-mass", "0.45", "--torque-scale", "0.95",
        "--joint-noise", "1e-4", "--delay-steps", "1", "--push", "0.1,0.05,x",
        "--pendulum-rate", "120", "--no-plots", "--out", str(out)])  # fmt: skip
    assert result.exit_code in (0, 1), result.output
    settings = json.loads((out / "summary.json").read_text())["settings"]
    assert settings["model"]["pendulum_length"] == 0.35
    assert settings["plant"] == {"pendulum_mass": 0.45, "pendulum_length": None,
                                 "friction": "identified", "armature": None,
                                 "armature_scale": None, "torque_scale": 0.95, "torque_bias": 0.0,
                                 "uncertainty": None, "sample_seed": None,
                                 "sample": None}  # fmt: skip
    assert settings["sensing"]["joint_noise"] == 1e-4
    assert settings["sensing"]["pendulum_rate_hz"] == 120.0
    assert settings["disturbances"]["delay_steps"] == 1
    assert settings["disturbances"]["pushes"][0]["impulse"] == 0.05
    for args, message in ((["--push", "0.1,x"], "TIME,IMPULSE,AXIS"),
                          (["--torque-scale", "0"], "torque_scale"),
                          (["--plant-armature-scale", "-1"], "plant-armature-scale"),
                          (["--estimator-disturbance-rate", "nan"], "disturbance"),
                          (["--plant-friction", "sticky"], "sticky")):  # fmt: skip
        bad = CliRunner().invoke(main, ["run-setpoint", *args])
        assert bad.exit_code == 2 and message in bad.output, bad.output


def test_the_noise_seed_draws_the_noise_and_only_the_noise():
    def tau(sensing: SensingSettings) -> np.ndarray:
        return run(SetpointTask(), RunConfig(controller="mpc", duration=0.3, plant=PlantSettings(),
                                             sensing=sensing, disturbances=Disturbances())
                   ).record.tau  # fmt: skip

    exact = tau(SensingSettings())
    np.testing.assert_array_equal(tau(SensingSettings(seed=9)), exact)  # nothing to draw
    noisy = tau(SensingSettings(joint_noise=1e-5, seed=9))
    assert not np.array_equal(noisy, exact)
    np.testing.assert_array_equal(tau(SensingSettings(joint_noise=1e-5, seed=9)), noisy)
    assert not np.array_equal(tau(SensingSettings(joint_noise=1e-5, seed=10)), noisy)


def test_a_late_or_slow_pendulum_reading_gets_the_ekf_and_balances():
    from pacro.control import RunConfig, SetpointTask, run

    assert SensingSettings().resolved_estimator == "none"
    assert SensingSettings(pendulum_rate_hz=120.0).resolved_estimator == "ekf"
    assert SensingSettings(pendulum_latency_s=0.008).resolved_estimator == "ekf"
    assert SensingSettings(pendulum_rate_hz=120.0, estimator="none").resolved_estimator == "none"
    # The held, late reading alone falls within 3 s (measured: 0.18 m at the fall); the filter
    # predicting between frames balances at the report's window.
    r = run(SetpointTask("x", 0.1, -1), RunConfig(sensing=SensingSettings(
        pendulum_rate_hz=120.0, pendulum_latency_s=0.008), duration=3.0))  # fmt: skip
    assert not r.fell and r.metrics.position_error_m < 2e-3
