"""Validation: agreement of pacro's pairs, detection of perturbations, third-party robots."""

import json
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import JointMatchError, ModelFileError
from pacro.models import generate, preset_params
from pacro.validate import (
    BUILTIN_FRAMES,
    ModelPair,
    Tolerances,
    ValidationSettings,
    mjcf_from_urdf,
    validate_builtin,
    validate_files,
    validate_pair,
)

FAST = ValidationSettings(samples=200, seed=1, rollout_time=0.6)
FILES = generate(preset_params("default", "rotated"))
_UR5 = "ur_description/urdf/ur5_robot.urdf"
ROBOTS = Path(__import__("example_robot_data").getModelPath(_UR5)).resolve()
ERD = ROBOTS / _UR5


def _validate_mjcf(mjcf: str, urdf: str = FILES.urdf):
    pair = ModelPair.load(urdf, mjcf, is_text=True, frames=BUILTIN_FRAMES)
    return validate_pair(pair, FAST)


@pytest.mark.parametrize("mount", ["standard", "rotated"])
@pytest.mark.parametrize("preset", ["default", "report"])
def test_builtin_models_agree_to_machine_precision(mount, preset):
    report = validate_builtin(preset_params(preset, mount), FAST)
    assert report.passed, report.diagnosis
    assert report.diagnosis is None
    assert report.joints == (
        "shoulder_yaw",
        "shoulder_pitch",
        "shoulder_roll",
        "elbow",
        "pendulum_x",
        "pendulum_y",
    )
    for name in ("mass matrix", "bias forces", "gravity", "inverse dynamics", "frame position"):
        assert report.result(name).max_error < 1e-12, name
    assert report.result("rollout joints").max_error < 1e-9


def _perturb(pattern: str, repl: str, text: str = FILES.mjcf) -> str:
    new, count = re.subn(pattern, repl, text, count=1)
    assert count == 1, pattern
    return new


def test_detects_one_percent_mass_change():
    report = _validate_mjcf(_perturb(r'mass="1.06513649"', 'mass="1.0757878549"'))
    assert not report.passed
    assert report.diagnosis.startswith("body forearm_link: mass 1.06513649 vs 1.075787855 kg")
    assert not report.result("mass matrix").passed


def test_detects_one_millimetre_com_shift():
    report = _validate_mjcf(_perturb(r'pos="0.01095471 ', 'pos="0.01195471 '))
    assert not report.passed
    assert report.diagnosis.startswith("body forearm_link: COM")
    assert report.result("body COM").max_error == pytest.approx(1e-3, rel=1e-6)


def test_detects_inertia_about_the_link_origin():
    report_l1 = "0.2948635 0.11350017 0.25065343 -0.00795023 -9.311e-05 0.00018711"
    mjcf = _perturb(r'fullinertia="0.13488033 [^"]*"', f'fullinertia="{report_l1}"')
    report = _validate_mjcf(mjcf)
    assert not report.passed
    assert report.diagnosis.startswith("body shoulder_yaw_link: inertia about the COM differs")


def test_detects_flipped_axis():
    report = _validate_mjcf(
        _perturb(r'name="shoulder_roll" axis="0 -1 0"', 'name="shoulder_roll" axis="0 1 0"')
    )
    assert report.diagnosis.startswith("joint shoulder_roll: axis")
    assert report.result("joint axis").worst_item == "shoulder_roll"


def test_detects_half_millimetre_joint_offset():
    report = _validate_mjcf(
        _perturb(
            r'name="forearm_link" pos="0.045 -0.55 0"', 'name="forearm_link" pos="0.0455 -0.55 0"'
        )
    )
    assert report.diagnosis.startswith("joint elbow: anchor")
    assert report.result("joint placement").max_error == pytest.approx(5e-4, rel=1e-6)


@pytest.mark.parametrize("attribute", ["armature", "damping"])
def test_detects_armature_or_damping_in_one_file_only(attribute):
    mjcf = _perturb(r'(name="elbow" [^/]*)/>', rf'\1 {attribute}="0.05"/>')
    report = _validate_mjcf(mjcf)
    assert report.diagnosis == f"joint elbow: {attribute} 0 vs 0.05 " + (
        "kg m^2" if attribute == "armature" else "N m s/rad"
    )
    assert not report.result("inverse dynamics").passed  # both enter the dynamics comparison


def test_armature_and_damping_in_both_files_agree():
    params = preset_params(
        "default", "rotated", armature=(0.1, 0.1, 0.05, 0.05), damping=(1.3, 0.5, 1.5, 0.15)
    )
    report = validate_builtin(params, FAST)
    assert report.passed, report.diagnosis
    assert report.result("armature").per_item["elbow"] == 0.0


def test_detects_missing_frame():
    mjcf = _perturb(r'<site name="pendulum_tip"[^>]*/>', "")
    mjcf = re.sub(r'<frame\w+ name="pendulum_tip_\w+"[^>]*/>', "", mjcf)  # and its sensors
    report = _validate_mjcf(mjcf)
    assert not report.passed
    assert report.diagnosis == "frame pendulum_tip: 'pendulum_tip' is no site or body of the MJCF"


def test_unmatched_joints_list_both_sides():
    mjcf = FILES.mjcf.replace('name="elbow"', 'name="elbow_joint"').replace(
        'joint="elbow"', 'joint="elbow_joint"'
    )
    with pytest.raises(JointMatchError) as info:
        ModelPair.load(FILES.urdf, mjcf, is_text=True)
    assert info.value.only_first == ("elbow",)
    assert info.value.only_second == ("elbow_joint",)
    pair = ModelPair.load(FILES.urdf, mjcf, is_text=True, joint_map={"elbow": "elbow_joint"})
    assert validate_pair(pair, FAST).passed


def test_same_seed_same_numbers():
    a = validate_builtin(preset_params("default", "rotated"), FAST)
    b = validate_builtin(preset_params("default", "rotated"), FAST)
    assert [r.max_error for r in a.results] == [r.max_error for r in b.results]


@pytest.mark.parametrize(
    "urdf",
    [
        "ur_description/urdf/ur5_robot.urdf",
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",  # continuous joints
        "z1_description/urdf/z1.urdf",  # joint friction
    ],
)
def test_third_party_robots_through_mujocos_importer(urdf, tmp_path):
    path = ROBOTS / urdf
    mjcf = tmp_path / "robot.xml"
    mjcf.write_text(mjcf_from_urdf(path))
    # MuJoCo's XML writer keeps 6 significant digits: a strict check reports exactly that ...
    strict = validate_files(str(path), str(mjcf), settings=FAST)
    assert any("6 significant digits" in note for note in strict.notes)
    # ... and with a tolerance at that level the pair passes.
    loose = ValidationSettings(
        samples=200, seed=1, rollout_time=0.6, tolerances=Tolerances(atol=1e-9, rtol=1e-5)
    )
    report = validate_files(str(path), str(mjcf), settings=loose)
    assert report.passed, report.diagnosis


def test_cli_builtin_passes_and_writes_json(tmp_path):
    out = tmp_path / "report.json"
    result = CliRunner().invoke(
        main, ["validate-models", "--samples", "50", "--rollout-time", "0.2", "--json", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert result.output.count(": PASS") == 4
    data = json.loads(out.read_text())
    assert len(data) == 4 and all(d["passed"] for d in data)


def test_cli_mismatch_exits_1_with_diagnosis(tmp_path):
    urdf, mjcf = tmp_path / "a.urdf", tmp_path / "b.xml"
    urdf.write_text(FILES.urdf)
    mjcf.write_text(_perturb(r'mass="1.06513649"', 'mass="1.0757878549"'))
    result = CliRunner().invoke(
        main,
        [
            "validate-models",
            "--urdf",
            str(urdf),
            "--mjcf",
            str(mjcf),
            "--samples",
            "50",
            "--frame",
            "pendulum_tip=pendulum_tip",
        ],
    )
    assert result.exit_code == 1
    assert "diagnosis: body forearm_link: mass 1.06513649 vs 1.075787855 kg" in result.output


def _bad_inputs(tmp_path):
    good_urdf, good_mjcf = tmp_path / "ok.urdf", tmp_path / "ok.xml"
    good_urdf.write_text(FILES.urdf)
    good_mjcf.write_text(FILES.mjcf)
    broken = tmp_path / "broken.xml"
    broken.write_text("<mujoco><worldbody>")
    not_compiling = tmp_path / "bad.xml"
    not_compiling.write_text(FILES.mjcf.replace('joint="elbow"', 'joint="no_such_joint"'))
    bad_urdf = tmp_path / "bad.urdf"
    bad_urdf.write_text(
        FILES.urdf.replace('<child link="forearm_link"/>', '<child link="nowhere"/>')
    )
    other = tmp_path / "other.xml"
    other.write_text(mjcf_from_urdf(ERD))
    return {
        "missing file": (tmp_path / "none.urdf", good_mjcf, "none.urdf: no such file"),
        "malformed xml": (good_urdf, broken, "broken.xml: malformed XML"),
        "not compiling": (good_urdf, not_compiling, "bad.xml: MuJoCo cannot compile"),
        "urdf rejected": (bad_urdf, good_mjcf, "bad.urdf: Pinocchio rejects"),
        "unmatched joints": (good_urdf, other, "joints cannot be matched"),
    }


@pytest.mark.parametrize(
    "case", ["missing file", "malformed xml", "not compiling", "urdf rejected", "unmatched joints"]
)
def test_cli_bad_input_exits_2_one_line_no_json(case, tmp_path):
    urdf, mjcf, message = _bad_inputs(tmp_path)[case]
    out = tmp_path / "r.json"
    result = CliRunner().invoke(
        main, ["validate-models", "--urdf", str(urdf), "--mjcf", str(mjcf), "--json", str(out)]
    )
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
    assert not out.exists()


def test_loading_errors_are_typed():
    with pytest.raises(ModelFileError):
        ModelPair.load("/nonexistent.urdf", "/nonexistent.xml")


def test_cli_urdf_without_mjcf_is_a_usage_error(tmp_path):
    urdf = tmp_path / "a.urdf"
    urdf.write_text(FILES.urdf)
    result = CliRunner().invoke(main, ["validate-models", "--urdf", str(urdf)])
    assert result.exit_code == 2
    assert "--urdf and --mjcf go together" in result.output
