"""The plant drawn from what is known of the real arm: in range, per seed, recorded, checked."""

import json
import math

import mujoco
import numpy as np
import pytest

from pacro.control import RunConfig, SetpointTask, prepare
from pacro.exceptions import ModelFileError, ParameterError, UnknownNameError
from pacro.models import load_mujoco, preset_params, read_joint_params
from pacro.models.options import LAB_JOINTS_FILE
from pacro.rig import PlantSettings, get_preset
from pacro.rig.uncertainty import (
    JOINT_FIELDS,
    PlantSample,
    PlantUncertainty,
    get_uncertainty,
    lab_uncertainty,
    perturb_plant,
    read_joint_intervals,
)


@pytest.fixture(scope="module")
def lab():
    return lab_uncertainty()


def test_the_lab_intervals_are_pacro_identifys_on_the_lab_logs(lab):
    # the shipped file is the real page's identification (the real arm's rotor inertia)
    assert lab.joints.armature[1][0] < 0.407 < lab.joints.armature[1][1]
    assert lab.joints.damping[0][0] < 1.82 < lab.joints.damping[0][1]


@pytest.mark.parametrize("seed", range(8))
def test_a_draw_lies_within_the_intervals_and_ranges(lab, seed):
    s = lab.sample(seed, markers=4)
    for name in JOINT_FIELDS:
        for v, (lo, hi) in zip(getattr(s, name), getattr(lab.joints, name), strict=True):
            assert lo <= v <= hi, name
    assert lab.pendulum_mass_scale[0] <= s.pendulum_mass_scale <= lab.pendulum_mass_scale[1]
    assert lab.pendulum_com_shift[0] <= s.pendulum_com_shift <= lab.pendulum_com_shift[1]
    assert 0 <= s.hinge_friction <= lab.hinge_friction[1]
    assert len(s.marker_offsets) == 4
    assert all(np.linalg.norm(o) <= lab.marker_offset + 1e-15 for o in s.marker_offsets)
    assert math.hypot(*s.base_tilt) <= lab.base_tilt + 1e-15


def test_the_same_seed_draws_the_same_arm_and_another_seed_another(lab):
    assert lab.sample(3, 4) == lab.sample(3, 4)
    assert lab.sample(3, 4).damping != lab.sample(4, 4).damping


def test_the_draw_reaches_the_plant_and_its_record():
    config = get_preset("lab").apply(RunConfig(duration=0.2))
    p = prepare(SetpointTask("x", 0.1, -1), config)
    s = p.config.plant.sample
    assert s is not None and s.seed == config.sensing.seed and s.source == "lab"
    dof = [p.mj_model.jnt_dofadr[i] for i in range(4)]
    np.testing.assert_allclose(p.mj_model.dof_armature[dof], s.armature)
    np.testing.assert_allclose(p.mj_model.dof_frictionloss[dof], s.coulomb)
    assert p.mj_model.dof_damping[4] == pytest.approx(s.hinge_damping)
    # the controller's model is the identified arm's nominal one, never the draw
    assert p.params.armature == read_joint_params(LAB_JOINTS_FILE).armature != s.armature
    # a replay of the resolved settings is the same arm, not a new draw
    q = prepare(SetpointTask("x", 0.1, -1), p.config)
    np.testing.assert_array_equal(q.mj_model.dof_damping, p.mj_model.dof_damping)


def test_given_plant_fields_win_over_the_draw():
    config = get_preset("lab").apply(RunConfig(duration=0.2))
    config = config.__class__(**{**config.__dict__,
                                 "plant": PlantSettings(uncertainty="lab", armature=0.0)})
    p = prepare(SetpointTask("x", 0.1, -1), config)
    assert p.plant_params.armature == (0.0,) * 4
    assert p.plant_params.damping == p.config.plant.sample.damping


def test_the_offsets_are_subtracted_from_the_applied_torque(lab):
    plant = PlantSettings(uncertainty="lab", torque_bias=0.1).resolved(5)
    assert plant.torque_offsets == pytest.approx(
        tuple(0.1 - o for o in plant.sample.offset))
    assert not plant.exact_actuation


def test_perturbing_the_plant_turns_gravity_shifts_the_com_and_moves_markers():
    from dataclasses import replace
    m = load_mujoco(replace(preset_params("default", "standard"), markers=(0.4, 0.7, 1.0)))
    before = (m.opt.gravity.copy(), m.body_ipos.copy(), m.site_pos.copy())
    s = PlantSample(pendulum_com_shift=0.01, hinge_friction=2e-4,
                    marker_offsets=((0.001, 0, 0),) * 3, base_tilt=(0.01, 0.0))
    perturb_plant(m, s)
    assert np.linalg.norm(m.opt.gravity) == pytest.approx(np.linalg.norm(before[0]))
    angle = math.acos(-m.opt.gravity[2] / np.linalg.norm(m.opt.gravity))
    assert angle == pytest.approx(0.01, rel=1e-9)
    pend = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "pendulum")
    assert m.body_ipos[pend, 2] - before[1][pend, 2] == pytest.approx(0.01)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "marker_1")
    assert m.site_pos[site, 0] - before[2][site, 0] == pytest.approx(0.001)
    assert m.dof_frictionloss[4] == m.dof_frictionloss[5] == pytest.approx(2e-4)


def _identify_file(tmp_path, **changes):
    data = json.loads(LAB_JOINTS_FILE.read_text())
    for key, value in changes.items():
        target = data
        *path, last = key.split(".")
        for k in path:
            target = target[k]
        target[last] = value
    f = tmp_path / "params.json"
    f.write_text(json.dumps(data))
    return str(f)


def test_a_user_file_gives_its_own_intervals(tmp_path):
    f = _identify_file(tmp_path, **{"ci95.damping": [[1.0, 1.0]] * 4})
    u = get_uncertainty(f)
    assert u.sample(0).damping == (1.0,) * 4


@pytest.mark.parametrize("changes, error", [
    ({"ci95.damping": [[2.0, 1.0]] * 4}, "low <= high"),  # inverted
    ({"ci95.coulomb": [[-1.0, 1.0]] * 4}, ">= 0"),  # negative
    ({"ci95.armature": [[float("nan"), 1.0]] * 4}, "low <= high"),
    ({"damping": [-1.0, 0, 0, 0]}, ">= 0"),
    ({"ci95": None}, "no 95 % intervals"),
])  # fmt: skip
def test_a_bad_file_is_refused(tmp_path, changes, error):
    with pytest.raises(ModelFileError, match=error):
        get_uncertainty(_identify_file(tmp_path, **changes))


def test_inverted_stated_ranges_and_unknown_names_are_refused(lab):
    with pytest.raises(ParameterError, match="low <= high"):
        PlantUncertainty(lab.joints, hinge_damping=(1e-3, 0.0))
    with pytest.raises(UnknownNameError, match="lab"):
        PlantSettings(uncertainty="lba")
    with pytest.raises(ModelFileError):
        read_joint_intervals("/nonexistent/params.json")
