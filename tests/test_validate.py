"""Validation: agreement of pacro's pairs, detection of perturbations, third-party robots."""

import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import JointMatchError, ModelFileError
from pacro.models import generate, preset_params
from pacro.validate import (
    BUILTIN_FRAMES,
    ModelPair,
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
    assert report.diagnosis.startswith("body forearm_link: mass 1.06514 vs 1.07579 kg")
    assert not report.result("mass matrix").passed


def test_detects_one_millimetre_com_shift():
    report = _validate_mjcf(_perturb(r'pos="-0.03404529 ', 'pos="-0.03304529 '))
    assert not report.passed
    assert report.diagnosis.startswith("body forearm_link: COM")
    assert report.result("body COM").max_error == pytest.approx(1e-3, rel=1e-6)


def test_detects_inertia_about_the_link_origin():
    report_l1 = "0.2948635 0.11350017 0.25065343 -0.00795023 -9.311e-05 0.00018711"
    mjcf = _perturb(r'fullinertia="0.13488033 [^"]*"', f'fullinertia="{report_l1}"')
    report = _validate_mjcf(mjcf)
    assert not report.passed
    assert report.diagnosis.startswith("body shoulder_yaw_link: inertia about the COM")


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
    # a hinge with another type, name and axis cannot be matched by any step
    mjcf = re.sub(r'<joint name="elbow"([^>]*)axis="[^"]*"', r'<joint name="knee"\1axis="1 1 0"',
                  FILES.mjcf, count=1).replace('joint="elbow"', 'joint="knee"')  # fmt: skip
    assert mjcf != FILES.mjcf
    with pytest.raises(JointMatchError) as info:
        ModelPair.load(FILES.urdf, mjcf, is_text=True)
    assert "elbow" in info.value.only_first and "knee" in info.value.only_second
    pair = ModelPair.load(FILES.urdf, mjcf, is_text=True, joint_map={"elbow": "knee"})
    assert not validate_pair(pair, FAST).passed  # matched as asked; the axis differs


def test_names_that_differ_are_matched_and_the_mapping_said():
    # a lab's pair: prefixed one way in the URDF, another way (and inconsistently) in the MJCF
    urdf, mjcf = FILES.urdf, FILES.mjcf
    for i, name in enumerate(("shoulder_yaw", "shoulder_pitch", "shoulder_roll", "elbow",
                              "pendulum_x", "pendulum_y")):  # fmt: skip
        urdf = re.sub(rf'<joint name="{name}"', f'<joint name="wam_{name}_joint"', urdf)
        mj_name = f"WAM/{name.title().replace('_', '')}" if i % 2 else f"wam-{name}"
        mjcf = mjcf.replace(f'name="{name}"', f'name="{mj_name}"').replace(
            f'joint="{name}"', f'joint="{mj_name}"')
    pair = ModelPair.load(urdf, mjcf, is_text=True, frames=BUILTIN_FRAMES)
    assert [j.mj_name for j in pair.joints][:2] == ["wam-shoulder_yaw", "WAM/ShoulderPitch"]
    assert any("normalised name" in note for note in pair.matching)
    assert validate_pair(pair, FAST).passed


def test_names_that_say_nothing_are_matched_by_tree_position():
    mjcf = FILES.mjcf
    for i, name in enumerate(("shoulder_yaw", "shoulder_pitch", "shoulder_roll", "elbow",
                              "pendulum_x", "pendulum_y")):  # fmt: skip
        mjcf = mjcf.replace(f'name="{name}"', f'name="q{7 * i + 3}"').replace(
            f'joint="{name}"', f'joint="q{7 * i + 3}"')
    pair = ModelPair.load(FILES.urdf, mjcf, is_text=True, frames=BUILTIN_FRAMES)
    assert [j.mj_name for j in pair.joints] == ["q3", "q10", "q17", "q24", "q31", "q38"]
    assert any("tree position" in note for note in pair.matching)
    assert validate_pair(pair, FAST).passed


def test_same_seed_same_numbers():
    a = validate_builtin(preset_params("default", "rotated"), FAST)
    b = validate_builtin(preset_params("default", "rotated"), FAST)
    assert [r.max_error for r in a.results] == [r.max_error for r in b.results]


THIRD_PARTY = [
    "ur_description/urdf/ur5_robot.urdf",
    "double_pendulum_description/urdf/double_pendulum_continuous.urdf",  # continuous joints
    "z1_description/urdf/z1.urdf",  # joint friction
    "panda_description/urdf/panda.urdf",  # mimic fingers: an equality constraint
]


@pytest.mark.parametrize("urdf", THIRD_PARTY)
def test_third_party_robots_pass_at_their_printed_precision(urdf, tmp_path):
    path = ROBOTS / urdf
    mjcf = tmp_path / "robot.xml"
    mjcf.write_text(mjcf_from_urdf(path))
    report = validate_files(str(path), str(mjcf), settings=FAST)
    assert report.passed, report.diagnosis
    assert any("MJCF 6 significant digits" in note for note in report.notes)
    # strict: the same pair fails on rounding, and says where, readably
    strict = validate_files(str(path), str(mjcf), settings=replace(FAST, strict=True))
    assert not strict.passed
    if strict.discrepancies:
        a, b = strict.discrepancies[0].description.split(" vs ")[:2]
        assert a.split()[-1] != b.split()[0]  # the printed values show the difference
    # ... and a 1 % mass error still fails, naming the body
    body = re.search(r'<body name="([^"]+)"[^>]*>\s*<inertial[^>]*mass="([^"]+)"[^>]*/>\s*<joint',
                     mjcf.read_text())  # a moving body  # fmt: skip
    heavy = mjcf.read_text().replace(f'mass="{body[2]}"', f'mass="{float(body[2]) * 1.01:g}"', 1)
    mjcf.write_text(heavy)
    wrong = validate_files(str(path), str(mjcf), settings=FAST)
    assert not wrong.passed and wrong.diagnosis.startswith(f"body {body[1]}: mass")


Z1 = ROBOTS / "z1_description/urdf/z1.urdf"


def _z1(tmp_path, mjcf_edit=None, urdf_edit=None):
    mjcf_text = mjcf_from_urdf(Z1)
    urdf_text = Z1.read_text()
    if mjcf_edit:
        mjcf_text = _perturb(*mjcf_edit, mjcf_text)
    if urdf_edit:
        urdf_text = _perturb(*urdf_edit, urdf_text)
    (tmp_path / "z1.urdf").write_text(urdf_text)
    (tmp_path / "z1.xml").write_text(mjcf_text)
    return validate_files(str(tmp_path / "z1.urdf"), str(tmp_path / "z1.xml"), settings=FAST)


@pytest.mark.parametrize(
    ("mjcf_edit", "urdf_edit", "diagnosis"),
    [
        ((r'mass="1.19132"', 'mass="1.20323"'), None, "body link02: mass 1.19132 vs 1.20323"),
        ((r'pos="-0.110126 ', 'pos="-0.109126 '), None, "body link02: COM"),
        ((r'pos="-0.35 0 0"', 'pos="-0.3505 0 0"'), None, "joint joint3: anchor"),
        ((r'(<body name="link03"[^>]*>\s*<inertial[^>]*/>\s*<joint[^>]*axis=")0 1 0',
          r"\g<1>0 -1 0"), None, "joint joint3: axis"),
        (None, (r'ixy="0.00062358" ixz="5.13e-06"', 'ixy="5.13e-06" ixz="0.00062358"'),
         "body link02: inertia about the COM"),
    ],
    ids=["1% mass", "1 mm COM", "0.5 mm joint offset", "flipped axis", "swapped product"],
)
def test_rounded_pair_still_catches_real_errors(tmp_path, mjcf_edit, urdf_edit, diagnosis):
    report = _z1(tmp_path, mjcf_edit, urdf_edit)
    assert not report.passed
    assert report.diagnosis.startswith(diagnosis), report.diagnosis


def test_every_discrepancy_is_listed_in_chain_order_with_observability():
    mjcf = _perturb(r'mass="1.06513649"', 'mass="1.0757878549"')  # forearm, 1 %
    # shoulder_yaw_link rotates about one axis only: its products of inertia are unseen
    mjcf = _perturb(r'fullinertia="0.13488033 0.11328369 0.0904633 -0.00213041 -0.00012485 '
                    r'0.00068555"', 'fullinertia="0.13488033 0.11328369 0.0904633 -0.00012485 '
                    '-0.00213041 0.00068555"', mjcf)  # fmt: skip
    report = _validate_mjcf(mjcf)
    items = [(d.quantity, d.item, d.observable) for d in report.discrepancies]
    assert items == [("body inertia", "shoulder_yaw_link", False),
                     ("body mass", "forearm_link", True)], items  # fmt: skip
    assert report.diagnosis == report.discrepancies[0].description
    assert all(d.urdf_value is not None and d.mjcf_value is not None for d in report.discrepancies)
    data = report.to_dict()
    assert [d["item"] for d in data["discrepancies"]] == ["shoulder_yaw_link", "forearm_link"]
    assert data["discrepancies"][0]["observable"] is False


def test_an_unlimited_motor_is_named_as_such():
    mjcf = re.sub(r'(<motor[^>]*joint="elbow"[^>]*?) ctrlrange="[^"]*"', r"\1", FILES.mjcf)
    mjcf = re.sub(r'(<motor[^>]*joint="elbow"[^>]*?) ctrllimited="true"', r"\1", mjcf)
    assert mjcf != FILES.mjcf
    report = _validate_mjcf(mjcf)
    desc = next(d.description for d in report.discrepancies if d.quantity == "torque limit")
    assert desc == "joint elbow: torque limit 60 N m vs none"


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
    assert "diagnosis: body forearm_link: mass 1.06514 vs 1.07579 kg" in result.output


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


def test_cli_frame_map_without_both_files_is_a_usage_error(tmp_path):
    urdf = tmp_path / "a.urdf"
    urdf.write_text(FILES.urdf)
    result = CliRunner().invoke(main, ["validate-models", "--urdf", str(urdf), "--joint", "a=b"])
    assert result.exit_code == 2
    assert "--frame and --joint need both --urdf and --mjcf" in result.output


def test_plausibility_flags_the_report_presets_bodies_and_passes_the_default(tmp_path):
    from pacro.validate import check_mjcf, check_urdf

    for preset in ("default", "report"):
        files = generate(preset_params(preset, "rotated"))
        (tmp_path / "a.urdf").write_text(files.urdf)
        (tmp_path / "a.xml").write_text(files.mjcf)
        for report in (check_urdf(tmp_path / "a.urdf"), check_mjcf(tmp_path / "a.xml")):
            flagged = [b.body for b in report.bodies if not b.plausible]
            expected_flags = ["upper_arm_link", "forearm_link", "pendulum"]  # COM, COM, inertia
            assert flagged == ([] if preset == "default" else expected_flags), (preset, flagged)
            pendulum = next(b for b in report.bodies if b.body == "pendulum")
            # a solid cylinder's largest-possible ratio about its axis is 1/2
            expected = 0.5 if preset == "default" else 50.0
            assert pendulum.ratio == pytest.approx(expected, rel=1e-3)
            assert pendulum.solid[int(np.argmax(pendulum.moments))] > 0


def test_cli_one_file_checks_plausibility(tmp_path):
    files = generate(preset_params("report", "standard"))
    (tmp_path / "r.urdf").write_text(files.urdf)
    result = CliRunner().invoke(main, ["validate-models", "--urdf", str(tmp_path / "r.urdf"),
                                       "--json", str(tmp_path / "p.json")])  # fmt: skip
    assert result.exit_code == 1, result.output
    assert "body pendulum: principal moment 0.005625 kg m^2 is 50 x" in result.output
    assert json.loads((tmp_path / "p.json").read_text())["passed"] is False
    bad = CliRunner().invoke(main, ["validate-models", "--mjcf", str(tmp_path / "none.xml")])
    assert bad.exit_code == 2 and "no such file" in bad.output


def test_cli_unwritable_json_is_refused_before_any_work(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = CliRunner().invoke(main, ["validate-models", "--json", str(blocker / "r.json")])
    assert result.exit_code == 2 and result.output.startswith("error: ")
    assert "PASS" not in result.output


_TWIN_URDF = """<robot name="twin">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0"
    ixz="0" iyz="0"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0"
    ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0"
    ixz="0" iyz="0"/></inertial></link>
  <joint name="{a}" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="{b}" type="revolute"><parent link="base"/><child link="l2"/>
    <origin xyz="-0.1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"""
_TWIN_MJCF = """<mujoco><worldbody><body name="base">
  <body name="l1" pos="0.1 0 0"><inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
    <joint name="left" axis="0 0 1" range="-1 1"/></body>
  <body name="l2" pos="-0.1 0 0"><inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
    <joint name="right" axis="0 0 1" range="-1 1"/></body>
</body></worldbody></mujoco>"""


def test_ambiguous_joints_are_refused_naming_the_candidates():
    with pytest.raises(JointMatchError) as info:
        ModelPair.load(_TWIN_URDF.format(a="j7", b="j9"), _TWIN_MJCF, is_text=True)
    assert info.value.ambiguous == ("j7 -> left or right", "j9 -> left or right")
    assert "give --joint" in str(info.value)
    pair = ModelPair.load(_TWIN_URDF.format(a="j7", b="j9"), _TWIN_MJCF, is_text=True,
                          joint_map={"j7": "left", "j9": "right"})  # fmt: skip
    assert [j.mj_name for j in pair.joints] == ["left", "right"]


def test_no_mujoco_log_file_is_left_behind(tmp_path, monkeypatch):
    import mujoco

    from pacro.rig import route_mujoco_warnings

    monkeypatch.chdir(tmp_path)
    route_mujoco_warnings()
    model = mujoco.MjModel.from_xml_string(FILES.mjcf)
    data = mujoco.MjData(model)
    data.qacc_warmstart[:] = float("nan")
    data.qvel[:] = 1e30  # blows up: MuJoCo warns
    mujoco.mj_step(model, data)
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number > 0
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
