"""The house: registries, the settings vocabulary, the shared closed loop, the CLI's surface."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import click
import numpy as np
import pytest
from click.testing import CliRunner

from pacro._vocabulary import attribute_docs, option, settings_of
from pacro.cli import main

HELP = Path(__file__).parent / "data" / "cli_help"


def _commands(cmd: click.Command, path: list[str]):
    yield path, cmd
    if isinstance(cmd, click.Group):
        for name in sorted(cmd.commands):
            yield from _commands(cmd.commands[name], [*path, name])


def _help(path: list[str]) -> str:
    return CliRunner().invoke(main, [*path, "--help"], terminal_width=100).output


@pytest.mark.parametrize("path", [p for p, _ in _commands(main, [])],
                         ids=lambda p: " ".join(p) or "pacro")
def test_every_commands_help_is_the_committed_one(path):
    """Options keep their names, types, defaults and help (tests/data/cli_help).

    After a deliberate change: PACRO_WRITE_HELP=1 python -m pytest tests/test_house.py -k help
    writes the files again; the diff is then reviewed and committed.
    """
    file = HELP / ("_".join(path or ["pacro"]) + ".txt")
    text = _help(path)
    if os.environ.get("PACRO_WRITE_HELP"):
        file.write_text(text)
    assert text == file.read_text()


def test_importing_the_cli_imports_no_solver_simulator_or_dynamics():
    code = ("import sys, pacro.cli; print(sorted(m for m in ('crocoddyl', 'pinocchio', "
            "'mujoco', 'scipy', 'pandas') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    assert out.strip() == "[]"


# -- registries: one file and one line, and it is on the command line ---------------------------


class _Truth:
    """A toy estimator: the joint readings and the frames' hinge angles as they come."""

    def __init__(self, inputs):
        from pacro.estimation import EstimatorStats

        self.n = inputs.model.nv
        self.z = np.zeros(2 * self.n + 4)
        self.t, self.dt, self.stats = 0.0, inputs.dt, EstimatorStats()

    def reset(self, x0, t0=0.0, u0=None):
        self.z[: 2 * self.n] = x0

    def apply(self, u):
        pass

    def predict(self):
        self.t += self.dt

    def update_joints(self, q_arm):
        self.z[:4] = q_arm
        self.stats.joint_updates += 1
        return True

    def update_frame(self, hinges, t_taken):
        self.z[4:6] = hinges
        self.stats.frame_updates += 1
        return True

    def update_capture(self, frame):
        return self.update_frame(frame.hinges, frame.taken)

    @property
    def state(self):
        return self.z[: 2 * self.n]

    @property
    def unmodelled_torque(self):
        return self.z[2 * self.n :]


def test_a_new_estimator_is_one_registry_line(monkeypatch):
    from pacro.estimation import ESTIMATORS, Estimator

    toy = type("Toy", (_Truth, Estimator), {})
    monkeypatch.setitem(ESTIMATORS, "toy", toy)
    assert "ekf|luenberger|toy|none" in _help(["run-setpoint"])
    result = CliRunner().invoke(main, ["run-setpoint", "--markers", "4", "--estimator", "toy",
                                       "--duration", "0.1", "--controller", "lqr"])  # fmt: skip
    assert result.exit_code in (0, 1), result.output  # a fall is a result: it reads no velocity
    assert "toy: hinge angle RMS error" in result.output


def test_the_estimator_contract_is_enforced():
    from pacro.estimation import Estimator

    class Half(Estimator):  # no update_frame
        def reset(self, x0, t0=0.0, u0=None): ...
        def apply(self, u): ...
        def predict(self): ...
        def update_joints(self, q_arm): ...

    with pytest.raises(TypeError, match="update_frame"):
        Half()


def test_a_new_controller_is_one_registry_line(monkeypatch):
    from pacro.control import CONTROLLERS, ControllerEntry, RunConfig, SolveStats, run
    from pacro.tasks import SetpointTask

    class Hold:
        """Gravity alone: a constant torque, whatever the state."""

        def __init__(self, inputs):
            self.u, self.stats = np.full(4, 0.5), SolveStats()

        def reset(self, x0):
            self.stats = SolveStats()

        def step(self, x, t):
            return self.u

    monkeypatch.setitem(CONTROLLERS, "hold", ControllerEntry(Hold, preplan=False))
    assert "--controller [pmpc|mpc|lqr|lab-lqr|hold]" in _help(["run-setpoint"])
    result = run(SetpointTask(), RunConfig(controller="hold", duration=0.05))
    np.testing.assert_array_equal(result.record.tau, 0.5)
    assert result.settings.preplan is None


def test_a_new_log_format_is_one_registry_line(monkeypatch, tmp_path):
    from pacro.logs import FORMATS, LogFormat, pacro_log, read_log

    monkeypatch.setitem(FORMATS, "toy", LogFormat(pacro_log.read))
    assert "lab-wam|pacro|pacro-mcap|toy" in _help(["log", "import"])
    n = 50
    t = np.arange(n) * 0.008
    np.savez(tmp_path / "l.npz", t=t, q=np.zeros((n, 4)), v=np.zeros((n, 4)),
             tau=np.zeros((n, 4)), direction=np.tile([0.0, 0.0, 1.0], (n, 1)))
    assert read_log(tmp_path / "l.npz", "toy").rows == n


def test_a_new_reference_format_is_one_registry_line(monkeypatch, tmp_path):
    from pacro.tasks import REFERENCE_FORMATS, load_reference

    monkeypatch.setitem(REFERENCE_FORMATS, "zeros", lambda path: np.zeros((10, 3)))
    assert "lab-wam|rows|zeros" in _help(["run-trajectory"])
    t, offsets = load_reference(tmp_path / "anything", "zeros", loops=2)
    assert offsets.shape == (20, 3) and t[1] == pytest.approx(0.008)


def test_unknown_registry_names_list_the_registered_ones():
    from pacro.control import RunConfig
    from pacro.exceptions import UnknownNameError
    from pacro.rig import get_preset

    with pytest.raises(UnknownNameError, match="pmpc, mpc, lqr"):
        RunConfig(controller="pid")
    with pytest.raises(UnknownNameError, match="lab"):
        get_preset("garage")


# -- one settings vocabulary ---------------------------------------------------------------------


def test_a_new_setting_is_one_field_and_its_docstring_entry():
    @dataclasses.dataclass(frozen=True)
    class Toy:
        """A toy.

        Attributes:
            gain: Loop gain of the toy, on two
                lines [-].
            rate_hz: Its rate [Hz].
            flag: Switch it on.
        """

        gain: float = 1.0
        rate_hz: float | None = dataclasses.field(default=None,
                                                  metadata=option(name="rate", low=0))
        flag: bool = True

    assert attribute_docs(Toy)["gain"] == "Loop gain of the toy, on two lines [-]."
    gain, rate, flag = settings_of(Toy, "toy")
    assert (gain.option, gain.type, gain.default, gain.optional) == ("gain", float, 1.0, False)
    assert (rate.option, rate.optional, rate.meta.low, rate.help) == ("rate", True, 0,
                                                                      "Its rate [Hz].")
    assert flag.type is bool


def test_every_setup_setting_has_help_and_maps_to_its_field():
    from pacro.cli._run_options import option_fields
    from pacro.rig import run_settings

    settings = run_settings()
    assert all(s.help for s in settings), [s.option for s in settings if not s.help]
    assert len({s.option for s in settings}) == len(settings)  # one option per field
    assert option_fields()["velocity_filter"] == ("sensing", "velocity_filter_hz")
    assert option_fields()["plant_armature"] == ("plant", "armature")


def test_a_sweep_reaches_every_setting_without_a_field_of_its_own():
    from pacro.exceptions import UnknownNameError
    from pacro.experiments import RunSpec

    spec = RunSpec(direction="x", distance=0.1, orientation=-1, markers=4,
                   settings=(("marker_dropout", 0.2), ("plant_armature", 0.1)))  # fmt: skip
    config = spec.run_config()
    assert config.sensing.marker_dropout == 0.2 and config.plant.armature == 0.1
    plain = RunSpec(direction="x", distance=0.1, orientation=-1)
    assert "settings" not in plain.key and spec.key != plain.key
    with pytest.raises(UnknownNameError, match="marker_dropout"):
        RunSpec(direction="x", distance=0.1, orientation=-1, settings=(("wobble", 1),))


def test_the_rig_preset_is_settings_overrides_and_options_given_beside_it_win():
    from pacro.control import RunConfig
    from pacro.rig import LAB

    config = LAB.apply(RunConfig(), keep=frozenset({("sensing", "marker_noise")}))
    assert config.sensing.markers == 4 and config.sensing.marker_noise == 0.0
    assert config.plant.uncertainty == "lab" and config.mpc.measured_delay
    assert config.mpc.delay_source == "drawn"
    result = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--marker-noise",
                                       "0.002", "--show-settings"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert '"marker_noise": 0.002' in result.output and '"markers": 4' in result.output


# -- the closed loop: what the controller reads ---------------------------------------------------


class _Recorder:
    """Records what it reads; returns the torque that holds the arm against gravity at rest."""

    def __init__(self, u):
        self.u, self.seen = u, []
        from pacro.control import SolveStats

        self.stats = SolveStats()

    def reset(self, x0):
        self.seen = []

    def step(self, x, t):
        self.seen.append(np.array(x))
        return self.u


def _gravity_torque(params, q0):
    import pinocchio as pin

    from pacro.models import load_pinocchio

    model = load_pinocchio(params)
    return pin.computeGeneralizedGravity(model, model.createData(), q0)[:4].copy()


@pytest.mark.parametrize("rig", [False, True], ids=["exact", "rig"])
def test_the_controller_reads_the_truth_only_when_the_sensing_is_exact(rig):
    from pacro.control import RunConfig, build_models, simulate
    from pacro.models import get_configuration
    from pacro.rig import LAB

    config = LAB.apply(RunConfig()) if rig else RunConfig()
    params, _, pin_model, mj_model = build_models(config)
    q0 = np.array(get_configuration("rotated").q)
    controller = _Recorder(_gravity_torque(params, q0))
    record = simulate(mj_model, controller, q0, np.zeros((100, 3)), 100, plant=config.plant,
                      sensing=config.sensing, disturbances=config.disturbances,
                      pin_model=pin_model)  # fmt: skip
    seen = np.array(controller.seen)
    truth = np.column_stack([record.q, record.v])[: len(seen)]
    assert len(seen) == 100 and not record.fell
    if rig:
        assert np.all(np.abs(seen - truth).max(axis=1)[1:] > 0)  # never the truth itself
        assert np.abs(seen[:, :6] - truth[:, :6]).max() < 0.02  # but close to it [rad]
        np.testing.assert_array_equal(record.estimate, seen)
    else:
        np.testing.assert_array_equal(seen, truth)
        assert record.estimate is None


def test_the_closed_loop_ends_on_a_fall_and_refuses_to_step_on():
    from pacro.control import RunConfig, build_models
    from pacro.exceptions import ParameterError
    from pacro.models import get_configuration
    from pacro.rig import ClosedLoop

    _, _, _, mj_model = build_models(RunConfig())
    loop = ClosedLoop(mj_model, steps=5000, fall_angle_deg=5.0)
    q0 = np.array(get_configuration("rotated").q)
    q0[4] = 0.3  # the pole starts 17 deg off: it falls past 5 deg at once
    assert loop.reset(q0) is None and loop.fell and "fell" in loop.reason
    with pytest.raises(ParameterError, match="reset"):
        loop.step(np.zeros(4))
    q0[4] = 0.0
    assert loop.reset(q0) is not None and not loop.ended
    assert loop.step(np.full(4, np.nan)) is None and "non-finite" in loop.reason


def test_the_environment_under_the_rig_is_pacro_run_setpoint_bit_for_bit(tmp_path):
    from pacro.envs import MpcPolicy, WamPendulumEnv, run_episode
    from pacro.tasks import SetpointTask

    result = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--duration", "0.3",
                                       "--out", str(tmp_path), "--no-plots"])  # fmt: skip
    assert result.exit_code in (0, 1), result.output  # a fall is a result
    env = WamPendulumEnv(SetpointTask("x", 0.1, -1), duration=0.3, rig="lab")
    episode = run_episode(env, MpcPolicy(env))
    with np.load(tmp_path / "run.npz") as run:
        assert episode.tip.shape == run["tip"].shape
        np.testing.assert_array_equal(episode.tip, run["tip"])
        np.testing.assert_array_equal(episode.tau, run["tau"])  # sent, after compensation
        assert not np.array_equal(episode.action, run["tau"])  # the policy's, before it


def test_the_environment_observes_what_the_rig_reads():
    from pacro.envs import WamPendulumEnv

    exact, rig = WamPendulumEnv(duration=0.1), WamPendulumEnv(duration=0.1, rig="lab")
    for env in (exact, rig):
        env.reset(seed=0)
        u = _gravity_torque(env.params, env.q0)
        for _ in range(5):
            obs, *_ = env.step(u)
        if env is exact:
            np.testing.assert_array_equal(obs[:12], env.state())
        else:
            assert not np.array_equal(obs[:12], env.state())
            assert np.abs(obs[:6] - env.state()[:6]).max() < 0.01
    assert rig.config.sensing.markers == 4 and rig.loop.observer is not None


# -- the LQR ---------------------------------------------------------------------------------------


def test_the_lqr_follows_its_plan_with_its_gains_between_nodes():
    from pacro.control import LqrController

    nx, n = 12, 3
    xs = np.arange((n + 1) * nx, dtype=float).reshape(n + 1, nx) / 100
    us = np.array([[1.0, 2.0, 3.0, 4.0, 0.0, 0.0]] * n) * np.arange(1, n + 1)[:, None]
    K = np.zeros((n, 6, nx))
    K[:, 0, 0] = 10.0  # J1 corrects the first joint's error
    plan = SimpleNamespace(xs=xs, us=us, K=K)
    lqr = LqrController(plan, node_dt=0.01, torque_limits=np.full(4, 100.0))
    lqr.reset(xs[0])
    np.testing.assert_allclose(lqr.step(xs[1], 0.01), us[1, :4])  # on the plan: its torque
    off = xs[1].copy()
    off[0] += 0.1
    np.testing.assert_allclose(lqr.step(off, 0.01), us[1, :4] - [1.0, 0, 0, 0])  # -K dx
    mid = 0.5 * (xs[1] + xs[2])  # halfway through node 1: about the interpolated state
    np.testing.assert_allclose(lqr.step(mid, 0.015), us[1, :4])
    np.testing.assert_allclose(lqr.step(xs[-1], 1.0), us[-1, :4])  # after the plan: its last
    tight = LqrController(plan, node_dt=0.01, torque_limits=np.array([1.5, 1.5, 1.5, 1.5]))
    np.testing.assert_allclose(tight.step(xs[2], 0.02), [1.5, 1.5, 1.5, 1.5])
    assert lqr.stats.times == []  # no online solves


# -- defects a new user hit ------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["empty", "npy", "text"])
def test_a_file_that_is_not_a_log_is_a_one_line_error(tmp_path, kind):
    bad = tmp_path / "bad.npz"
    if kind == "empty":
        bad.write_bytes(b"")
    elif kind == "npy":
        bad = tmp_path / "bad.npy"
        np.save(bad, np.zeros(3))
    else:
        bad.write_text("t,q\n0,1\n")
    out = tmp_path / "out"
    for args in (["log", "import", str(bad), "--out", str(out)], ["validate-log", str(bad)],
                 ["identify", str(bad), "--out", str(tmp_path / "p.json")],
                 ["run-setpoint", "--start-from", str(bad)]):  # fmt: skip
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 2, (args, result.output)
        line = result.output.strip()
        assert "\n" not in line and str(bad) in line and ".npz archive" in line, line
        assert "pickle" not in line and "Traceback" not in line
    assert not out.exists() and not (tmp_path / "p.json").exists()


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_written_files_respect_the_umask(tmp_path, umask):
    from pacro._io import write_atomic

    old = os.umask(umask)
    try:
        write_atomic(tmp_path / "f.txt", "x")
    finally:
        os.umask(old)
    assert (tmp_path / "f.txt").stat().st_mode & 0o777 == 0o666 & ~umask


def test_the_run_page_names_the_strategy_and_the_rig(tmp_path):
    result = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--duration", "0.1",
                                       "--out", str(tmp_path), "--no-plots"])  # fmt: skip
    assert result.exit_code == 0, result.output
    page = (tmp_path / "index.html").read_text()
    assert "pmpc (fast)" in page and "pmpc ()" not in page
    for row in ("<th>sensing</th>", "4 markers at 120 Hz, 2 ms late", "<th>estimator</th>",
                "ekf, friction modelled: identified", "uncertainty=lab",
                "<th>plant drawn</th>", "from lab, seed 0: damping",
                "actuation 1 steps, computation drawn from pmpc/setpoint"):
        assert row in page, row


def test_a_shipped_logs_page_has_no_machine_path_and_no_horizon(tmp_path):
    result = CliRunner().invoke(main, ["log", "import", "--example", "hold", "--out",
                                       str(tmp_path), "--no-plots"])  # fmt: skip
    assert result.exit_code == 0, result.output
    page = (tmp_path / "index.html").read_text()
    title = page.split("<title>")[1].split("</title>")[0]
    assert "achieved_trajectory_vid1.npz" in title and "/" not in title
    assert "H = None" not in page and "f = None" not in page
    assert "outcome" in result.output


def test_pages_name_the_sweep_folder_relative_to_the_repository(tmp_path):
    from pacro.experiments import ResultStore
    from pacro.experiments.store import portable_command

    repo = tmp_path / "repo"
    (repo / ".git").mkdir(parents=True)
    folder = repo / "benchmarks" / "results" / "x"
    store = ResultStore(folder)
    folder.mkdir(parents=True)
    store.add_command(f"pacro sweep rig --out {folder}")
    store.add_command("pacro sweep rig --out benchmarks/results/x")
    assert store.commands() == ["pacro sweep rig --out benchmarks/results/x"]
    outside = tmp_path / "elsewhere"
    assert portable_command(f"pacro sweep rig --out {outside}", folder).endswith(str(outside))
