"""Model layer: generated URDF and MJCF describe the same robot."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import ParameterError, UnknownNameError
from pacro.models import (
    ARM_JOINTS,
    CONFIGURATIONS,
    FRAMES,
    MOUNTS,
    PENDULUM_JOINTS,
    Inertial,
    PendulumParams,
    WamParams,
    build_wam,
    configurations_for,
    generate,
    get_configuration,
    load_mujoco,
    load_pinocchio,
    preset_params,
)

ASSETS = Path(__file__).resolve().parents[1] / "assets"
SPEC_MASSES = (10.7677, 3.8749, 1.8023, 1.0651)  # Barrett inertial specification [kg]
SETUPS = [(m, p) for m in MOUNTS for p in ("default", "report")]


@pytest.fixture(params=SETUPS, ids=lambda s: f"{s[0]}-{s[1]}")
def setup(request):
    mount, preset = request.param
    params = preset_params(preset, mount)
    return params, load_pinocchio(params), load_mujoco(params)


def test_joint_names_order_axes_limits_agree(setup):
    params, pm, mm = setup
    names = [pm.names[i] for i in range(1, pm.njoints)]
    assert names == list(ARM_JOINTS + PENDULUM_JOINTS)
    assert [mm.joint(i).name for i in range(mm.njnt)] == names
    assert pm.nq == pm.nv == mm.nq == mm.nv == 6
    robot = build_wam(params)
    pd = pm.createData()
    pin.forwardKinematics(pm, pd, np.zeros(pm.nq))
    for i, joint in enumerate(robot.movable_joints):
        pin_axis = np.asarray(pd.joints[i + 1].S).ravel()[3:]  # angular part of the motion subspace
        assert np.allclose(pin_axis, joint.axis) and np.allclose(mm.jnt_axis[i], joint.axis)
        assert pm.lowerPositionLimit[i] == pytest.approx(mm.jnt_range[i, 0])
        assert pm.upperPositionLimit[i] == pytest.approx(mm.jnt_range[i, 1])
        assert bool(mm.jnt_limited[i]) == (joint.name in ARM_JOINTS)
    # torque limits: URDF effort == MJCF actuator ctrlrange, passive hinges have none
    assert mm.nu == 4
    for a in range(mm.nu):
        j = mm.actuator_trnid[a, 0]
        assert mm.actuator_ctrlrange[a, 1] == pytest.approx(pm.effortLimit[j])
        assert mm.actuator_ctrlrange[a, 1] == pytest.approx(params.torque_limits[a])
    assert np.all(pm.effortLimit[4:] == 0.0)


def test_urdf_loads_in_yourdfpy():
    robot = yourdfpy.URDF.load(str(ASSETS / "wam4_rotated.urdf"))
    assert robot.actuated_joint_names == list(ARM_JOINTS + PENDULUM_JOINTS)
    robot.update_cfg(np.array(get_configuration("rotated").q))
    tip = robot.get_transform("pendulum_tip")[:3, 3]
    pm = load_pinocchio(preset_params("default", "rotated"))
    pd = pm.createData()
    pin.framesForwardKinematics(pm, pd, np.array(get_configuration("rotated").q))
    assert np.allclose(tip, pd.oMf[pm.getFrameId("pendulum_tip")].translation, atol=1e-9)


def test_moving_mass_is_spec_plus_pendulum(setup):
    params, pm, mm = setup
    expected = sum(SPEC_MASSES) + params.pendulum.mass
    pin_mass = sum(pm.inertias[i].mass for i in range(1, pm.njoints))
    assert pin_mass == pytest.approx(expected, abs=1e-3)  # spec masses are rounded to 0.1 g
    assert mm.body_subtreemass[mm.body("shoulder_yaw_link").id] == pytest.approx(pin_mass, 1e-12)
    assert build_wam(params).moving_mass == pytest.approx(pin_mass, 1e-12)


@pytest.mark.parametrize("name", list(CONFIGURATIONS))
def test_frames_agree_at_named_configurations(name):
    config = get_configuration(name)
    params = WamParams(mount=config.mount)
    pm, mm = load_pinocchio(params), load_mujoco(params)
    pd, md = pm.createData(), mujoco.MjData(mm)
    q = np.array(config.q)
    pin.framesForwardKinematics(pm, pd, q)
    md.qpos[:] = q
    mujoco.mj_forward(mm, md)
    for frame in FRAMES:
        a = pd.oMf[pm.getFrameId(frame)].translation
        assert np.abs(a - md.site(frame).xpos).max() < 1e-9, frame
    axis = md.site("pendulum_tip").xpos - md.site("pendulum_base").xpos
    assert np.linalg.norm(axis) == pytest.approx(params.pendulum.length, 1e-12)
    assert math.degrees(math.acos(axis[2] / np.linalg.norm(axis))) < 2.0


def test_keyframes_are_the_named_configurations():
    for mount in MOUNTS:
        mm = load_mujoco(WamParams(mount=mount))
        configs = configurations_for(mount)
        assert mm.nkey == len(configs)
        for c in configs:
            assert np.allclose(mm.key(c.name).qpos, c.q)


def test_inertias_are_physical(setup):
    _, pm, mm = setup
    for i in range(1, pm.njoints):
        inertia = pm.inertias[i].inertia
        if pm.inertias[i].mass == 0.0:
            continue
        assert np.allclose(inertia, inertia.T)
        eig = np.linalg.eigvalsh(inertia)
        assert eig[0] > 0
        assert eig[0] + eig[1] >= eig[2] - 1e-12
    assert np.all(mm.body_inertia[mm.body_mass > 0] > 0)


def test_pendulum_inertia_from_geometry():
    inertial = PendulumParams().inertial
    assert inertial.inertia[0] == pytest.approx(3.778125e-3)
    assert inertial.inertia[2] == pytest.approx(5.625e-5)
    report = preset_params("report").pendulum.inertial
    assert report.inertia[:3] == (0.0065625, 0.0065625, 0.005625)


def test_report_preset_reproduces_their_files():
    params = preset_params("report", "rotated")
    assert params.torque_limits == (1500.0, 1250.0, 400.0, 600.0)
    l1 = build_wam(params).link("shoulder_yaw_link").inertial
    # their L1 Ixx is the COM tensor shifted to the link origin
    m, (_, cy, cz) = l1.mass, l1.com
    assert l1.inertia[0] == pytest.approx(0.13488033 + m * (cy**2 + cz**2), abs=1e-7)


def test_contacts_do_not_change_dynamics():
    params = WamParams(mount="rotated")
    robot_only = load_mujoco(params)
    scene = load_mujoco(params, scene=True)
    rng = np.random.default_rng(0)
    datas = [mujoco.MjData(robot_only), mujoco.MjData(scene)]
    for d in datas:
        d.qpos[:] = get_configuration("rotated").q
    for _ in range(300):
        u = rng.uniform(-5, 5, 4)
        for d, m in zip(datas, (robot_only, scene), strict=True):
            d.ctrl[:] = d.qfrc_bias[:4] + u  # gravity held: the arm moves but never lands
            mujoco.mj_step(m, d)
            assert d.ncon == 0
    assert np.array_equal(datas[0].qpos, datas[1].qpos)


def test_golden_assets_are_up_to_date():
    for mount in MOUNTS:
        for preset in ("default", "report"):
            files = generate(preset_params(preset, mount))
            for name, text in (
                (files.urdf_filename, files.urdf),
                (files.mjcf_filename, files.mjcf),
                (files.scene_filename, files.scene),
            ):
                on_disk = (ASSETS / name).read_text()
                assert on_disk == text, f"assets/{name} is stale: run pacro build-models"


def test_scene_file_loads_from_disk():
    mm = mujoco.MjModel.from_xml_path(str(ASSETS / "scene_wam4_rotated.xml"))
    assert mm.ngeom > 0 and mm.geom("floor").id >= 0
    assert mm.opt.timestep == pytest.approx(0.002)
    assert mm.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER


@pytest.mark.parametrize(
    ("factory", "field"),
    [
        (lambda: PendulumParams(mass=0.0), "pendulum.mass"),
        (lambda: PendulumParams(length=-0.3), "pendulum.length"),
        (lambda: PendulumParams(radius=float("nan")), "pendulum.radius"),
        (lambda: WamParams(torque_limits=(1, 2, 3)), "torque_limits"),
        (lambda: WamParams(pole_length=0.0), "pole_length"),
        (lambda: Inertial(1.0, (0, 0, 0), (1.0, 1.0, 3.0, 0, 0, 0)), "inertia"),
        (lambda: Inertial(1.0, (0, 0, 0), (1.0, -1.0, 1.0, 0, 0, 0)), "inertia"),
        (lambda: Inertial(-1.0, (0, 0, 0), (1.0, 1.0, 1.0, 0, 0, 0)), "mass"),
    ],
)
def test_bad_parameters_name_the_field(factory, field):
    with pytest.raises(ParameterError) as info:
        factory()
    assert info.value.field == field
    assert field in str(info.value)


def test_unknown_names_list_choices():
    with pytest.raises(UnknownNameError, match="standard, rotated"):
        WamParams(mount="sideways")
    with pytest.raises(UnknownNameError, match="human-like"):
        get_configuration("upside-down")
    with pytest.raises(UnknownNameError, match="default, report"):
        preset_params("ideal")


def test_cli_build_models(tmp_path):
    result = CliRunner().invoke(
        main, ["build-models", "--mount", "rotated", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    for name in ("wam4_rotated.urdf", "wam4_rotated.xml", "scene_wam4_rotated.xml"):
        assert (tmp_path / name).read_text() == (ASSETS / name).read_text()
        assert f"wrote {tmp_path / name}" in result.output
    result = CliRunner().invoke(
        main, ["build-models", "--pendulum-length", "0.5", "--out", str(tmp_path / "long")]
    )
    assert result.exit_code == 0
    mm = mujoco.MjModel.from_xml_path(str(tmp_path / "long" / "scene_wam4_standard.xml"))
    assert mm.site("pendulum_tip").pos[2] == pytest.approx(0.5)


def test_cli_bad_input_is_one_line_exit_2(tmp_path):
    result = CliRunner().invoke(
        main, ["build-models", "--pendulum-mass", "-1", "--out", str(tmp_path / "x")]
    )
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        "error: invalid pendulum_mass = -1.0: must be a finite number > 0"
    ]
    assert not (tmp_path / "x").exists()
    result = CliRunner().invoke(
        main, ["build-models", "--mount", "sideways", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "standard" in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("mount", ["standard", "rotated"])
def test_pinocchio_reads_our_mjcf_like_our_urdf(mount, tmp_path):
    """A third parser's opinion: Pinocchio's MJCF parser against the URDF, up to the base pose.

    Pinocchio's MJCF parser takes the top body (wam_base) as its root and drops that body's
    pose in the world; the comparison puts it back (gravity and frames in the base frame). It
    also misplaces a site in a body welded to another welded body (pendulum_base, on the pole:
    pin 4.0.0 puts it 0.35 m low), so frames are compared on bodies and the tip site.
    """
    import mujoco
    import pinocchio as pin

    files = generate(preset_params("default", mount))
    (tmp_path / "r.xml").write_text(files.mjcf)
    from_urdf = pin.buildModelFromXML(files.urdf)
    from_mjcf = pin.buildModelFromMJCF(str(tmp_path / "r.xml"))
    assert from_mjcf.nq == from_urdf.nq == 6 and from_mjcf.nv == 6
    mm = mujoco.MjModel.from_xml_string(files.mjcf)
    base = pin.XYZQUATToSE3(np.r_[mm.body("wam_base").pos,
                                  np.roll(mm.body("wam_base").quat, -1)])  # fmt: skip
    from_mjcf.gravity = pin.Motion(np.r_[base.rotation.T @ from_urdf.gravity.linear, 0, 0, 0])
    a, b = from_urdf.createData(), from_mjcf.createData()
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 6)
        ma, mb = pin.crba(from_urdf, a, q), pin.crba(from_mjcf, b, q)
        assert np.abs(np.triu(ma) - np.triu(mb)).max() < 1e-12
        ga = pin.computeGeneralizedGravity(from_urdf, a, q)
        gb = pin.computeGeneralizedGravity(from_mjcf, b, q)
        assert np.abs(ga - gb).max() < 1e-10
        pin.framesForwardKinematics(from_urdf, a, q)
        pin.framesForwardKinematics(from_mjcf, b, q)
        for name in ("forearm_link", "plate", "pole", "pendulum", "ee", "pendulum_tip"):
            world = base * b.oMf[from_mjcf.getFrameId(name)]
            assert np.abs(world.translation - a.oMf[from_urdf.getFrameId(name)].translation
                          ).max() < 1e-12  # fmt: skip
