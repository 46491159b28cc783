"""The controller does not know the plant: under the rig, a plant-only change leaves the
planner, the plan, the controller's settings and everything the estimator is built from alone."""

from dataclasses import replace

import numpy as np
import pytest

import pacro.rig.sensing as sensing_module
from pacro.control import RunConfig, SetpointTask, prepare
from pacro.rig import PlantSettings, get_preset
from pacro.rig.sensing import EstimatedSensing

BASE = get_preset("lab").apply(RunConfig(controller="pmpc", duration=0.2))
# Each changes only the plant or the world's sensors, never what the controller is told.
PLANT_ONLY = {
    "pendulum mass": lambda c: replace(c, plant=replace(c.plant, pendulum_mass=0.6)),
    "armature": lambda c: replace(c, plant=replace(c.plant, armature=0.1)),
    "armature scale": lambda c: replace(c, plant=replace(c.plant, armature_scale=1.5)),
    "plant friction": lambda c: replace(c, plant=replace(c.plant, friction="none")),
    "torque bias": lambda c: replace(c, plant=PlantSettings(friction="identified",
                                                             torque_bias=0.5)),
    "joint noise": lambda c: replace(c, sensing=replace(c.sensing, joint_noise=2e-3)),
    "marker noise": lambda c: replace(c, sensing=replace(c.sensing, marker_noise=5e-3)),
    "noise seed": lambda c: replace(c, sensing=replace(c.sensing, seed=7)),
    "plant seed": lambda c: replace(c, plant=replace(c.plant, sample_seed=11)),
    "no uncertainty": lambda c: replace(c, plant=replace(c.plant, uncertainty="none")),
}


def _model_digest(model) -> tuple:
    return (model.nq, tuple(float(i.mass) for i in model.inertias),
            tuple(np.round(np.concatenate([i.lever for i in model.inertias]), 12)),
            tuple(model.armature), tuple(model.damping))  # fmt: skip


def _controller_side(config, monkeypatch) -> dict:
    built = {}
    real = sensing_module.make_estimator

    def spy(name, inputs):
        built["estimator"] = (name, _model_digest(inputs.model), inputs.dt, inputs.joint_noise,
                              inputs.frame_noise, inputs.damping, inputs.coulomb,
                              inputs.disturbance_rate, inputs.frame_bias)  # fmt: skip
        return real(name, inputs)

    monkeypatch.setattr(sensing_module, "make_estimator", spy)
    p = prepare(SetpointTask("x", 0.1, -1), config)
    EstimatedSensing(p.config.sensing, p.pin_model, p.mj_model.nq, float(p.mj_model.opt.timestep))
    # The delay draws follow the noise seed: they stand for the controller's computer, not
    # for the plant, and are the only field the seed may move.
    mpc = replace(p.config.mpc, delay_seed=0)
    return {"planner": p.params, "model": _model_digest(p.pin_model), "mpc": mpc,
            "plan": (np.asarray(p.plan.xs).tobytes(), np.asarray(p.plan.us).tobytes()),
            **built}  # fmt: skip


@pytest.fixture(scope="module")
def nominal():
    mp = pytest.MonkeyPatch()
    try:
        yield _controller_side(BASE, mp)
    finally:
        mp.undo()


@pytest.mark.parametrize("change", sorted(PLANT_ONLY))
def test_a_plant_only_change_leaves_the_controller_and_the_estimator_alone(nominal, change,
                                                                             monkeypatch):
    changed = PLANT_ONLY[change](BASE)
    side = _controller_side(changed, monkeypatch)
    for part in ("planner", "model", "mpc", "plan", "estimator"):
        assert side[part] == nominal[part], f"{change} reached the controller's {part}"


def test_the_plant_does_change(nominal):
    # the check above is not vacuous: the same changes reach the plant's model
    p = prepare(SetpointTask("x", 0.1, -1), PLANT_ONLY["armature"](BASE))
    q = prepare(SetpointTask("x", 0.1, -1), BASE)
    assert not np.array_equal(p.mj_model.dof_armature, q.mj_model.dof_armature)
    r = prepare(SetpointTask("x", 0.1, -1), PLANT_ONLY["plant seed"](BASE))
    assert not np.array_equal(r.mj_model.dof_damping, q.mj_model.dof_damping)
    # the scale multiplies the drawn rotor inertia, joint by joint
    s = prepare(SetpointTask("x", 0.1, -1), PLANT_ONLY["armature scale"](BASE))
    np.testing.assert_allclose(s.mj_model.dof_armature[:4], 1.5 * q.mj_model.dof_armature[:4])
    assert q.mj_model.dof_armature[:4].min() > 0.05


def inputs_bias(sensing) -> float:
    model = prepare(SetpointTask("x", 0.1, -1), BASE).pin_model
    return sensing_module.estimator_inputs(sensing, model, 0.002, 0.4).frame_bias


def test_the_estimators_tuning_is_its_own_under_the_rig():
    s = BASE.sensing
    assert (s.estimator_joint_noise, s.estimator_marker_noise) == (5e-4, 1e-3)
    assert inputs_bias(s) == 0.01  # the EKF's own default, not from a draw
    inputs = sensing_module.estimator_inputs(replace(s, estimator_joint_noise=3e-3),
                                             prepare(SetpointTask("x", 0.1, -1),
                                                     BASE).pin_model, 0.002, 0.4)  # fmt: skip
    assert inputs.joint_noise == 3e-3  # a tuning choice reaches the filter
    fast = sensing_module.estimator_inputs(replace(s, estimator_disturbance_rate=77.0),
                                           prepare(SetpointTask("x", 0.1, -1),
                                                   BASE).pin_model, 0.002, 0.4)  # fmt: skip
    assert sensing_module.make_estimator("ekf", fast).s.disturbance_rate == 77.0
    assert inputs_bias(replace(s, estimator_frame_bias=0.0)) == 0.0  # told none: none


@pytest.mark.parametrize("value", [-0.5, float("nan"), float("inf")])
def test_a_bad_scale_or_rate_is_refused_by_name(value):
    from pacro.exceptions import ParameterError
    from pacro.rig import SensingSettings

    with pytest.raises(ParameterError, match="armature_scale"):
        PlantSettings(armature_scale=value)
    with pytest.raises(ParameterError, match="estimator_disturbance_rate"):
        SensingSettings(estimator_disturbance_rate=value)
