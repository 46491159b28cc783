"""The arm's inertials: Barrett's specification mapped from its DH frames into pacro's."""

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from pacro.cli import main
from pacro.models import _barrett, generate, get_configuration, load_pinocchio, preset_params
from pacro.validate import COM_TOLERANCE, check_mjcf, check_urdf

MODEL = load_pinocchio(preset_params("default", "standard"))
LINK_IDS = [MODEL.getFrameId(n) for n in _barrett.LINKS]


def _pacro_frames(q):
    data = MODEL.createData()
    full = np.zeros(MODEL.nq)
    full[:4] = q
    pin.framesForwardKinematics(MODEL, data, full)
    return [data.oMf[i].homogeneous for i in LINK_IDS]


def _dh_base():
    """Barrett's frame 0 on the standard mount: at the shoulder, z up, x along pacro's -y."""
    data = MODEL.createData()
    pin.forwardKinematics(MODEL, data, np.zeros(MODEL.nq))
    base = np.eye(4)
    base[:3, :3] = pin.rpy.rpyToMatrix(0.0, 0.0, -np.pi / 2)
    base[:3, 3] = data.oMi[1].translation
    return base


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-2.5, 2.5), min_size=4, max_size=4))
def test_spec_frames_sit_where_the_written_transforms_say(q):
    for pacro_frame, spec_frame, (rot, offset) in zip(
        _pacro_frames(np.array(q)), _barrett.dh_frames(np.array(q), _dh_base()),
        _barrett.SPEC_TO_LINK, strict=True):  # fmt: skip
        relative = np.linalg.inv(pacro_frame) @ spec_frame
        np.testing.assert_allclose(relative[:3, :3], rot, atol=1e-12)
        np.testing.assert_allclose(relative[:3, 3], offset, atol=1e-12)


def test_mapping_keeps_masses_and_principal_moments():
    for (mass, _, six), (mass2, _, six2) in zip(_barrett.SPEC, _barrett.link_inertials(),
                                                strict=True):  # fmt: skip
        assert mass2 == mass
        np.testing.assert_allclose(np.linalg.eigvalsh(_barrett._matrix(six2)),
                                   np.linalg.eigvalsh(_barrett._matrix(six)), rtol=1e-12)


def test_upper_arm_and_forearm_coms_lie_along_their_links():
    upper, forearm = _barrett.link_inertials()[2][1], _barrett.link_inertials()[3][1]
    assert upper[1] == pytest.approx(-0.3425, abs=1e-4)  # 0.3425 m from the shoulder
    assert abs(upper[0]) < 0.01  # near the shoulder-elbow line
    assert np.hypot(forearm[0] + 0.045, forearm[1]) == pytest.approx(0.011, abs=2e-4)


@pytest.mark.parametrize("mount", ["standard", "rotated"])
def test_every_com_of_the_default_preset_lies_inside_its_geometry(tmp_path, mount):
    files = generate(preset_params("default", mount))
    (tmp_path / "a.urdf").write_text(files.urdf)
    (tmp_path / "a.xml").write_text(files.mjcf)
    for report in (check_urdf(tmp_path / "a.urdf"), check_mjcf(tmp_path / "a.xml")):
        assert report.passed
        assert all(b.com_outside_m == 0.0 for b in report.bodies), report.bodies


def test_the_report_presets_coms_are_flagged_with_their_distance(tmp_path):
    files = generate(preset_params("report", "standard"))
    (tmp_path / "r.urdf").write_text(files.urdf)
    report = check_urdf(tmp_path / "r.urdf")
    outside = {b.body: b.com_outside_m for b in report.bodies if b.com_outside_m > COM_TOLERANCE}
    assert set(outside) == {"upper_arm_link", "forearm_link"}
    assert outside["upper_arm_link"] == pytest.approx(0.2075, abs=2e-3)
    assert outside["forearm_link"] == pytest.approx(0.021, abs=2e-3)
    result = CliRunner().invoke(main, ["validate-models", "--urdf", str(tmp_path / "r.urdf")])
    assert result.exit_code == 1 and "lies 0.208 m outside its geometry" in result.output


def test_a_pair_reports_implausible_bodies_without_failing_the_comparison():
    from pacro.validate import ValidationSettings, validate_builtin

    settings_ = ValidationSettings(samples=50, rollout_time=0.05)
    report = validate_builtin(preset_params("report", "standard"), settings_)
    assert report.passed
    assert any("upper_arm_link: centre of mass" in line for line in report.plausibility)
    assert validate_builtin(preset_params("default", "standard"), settings_).plausibility == ()


def test_the_lab_configuration_holds_the_pendulum_upright_on_the_standard_mount():
    conf = get_configuration("lab")
    assert conf.mount == "standard" and conf.q == (0.0, -1.3, 0.0, 1.3, 0.0, 0.0)
    for mount, tilt in (("standard", 0.0), ("rotated", 90.0)):
        model = load_pinocchio(preset_params("default", mount))
        data = model.createData()
        pin.framesForwardKinematics(model, data, np.array(conf.q))
        pivot = data.oMf[model.getFrameId("pendulum_base")].translation
        tip = data.oMf[model.getFrameId("pendulum_tip")].translation
        axis = (tip - pivot) / np.linalg.norm(tip - pivot)
        assert np.degrees(np.arccos(np.clip(axis[2], -1, 1))) == pytest.approx(tilt, abs=1e-9)
