"""Control: barriers, actuation, trajectories, metrics, closed loop and the run commands."""

import json

import crocoddyl
import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import (
    ActivationModelLogBarrier,
    ActuationModelSelection,
    CircleTask,
    FigureEightTask,
    LogBarrier,
    MpcSettings,
    RunConfig,
    SetpointTask,
    barrier_value,
    circle,
    figure_eight,
    load_trajectory,
    pendulum_angle_deg,
    resolve,
    run,
    save_run,
    setpoint,
    spiral,
    tracking_errors,
)
from pacro.control.strategy import MAX_FAST_ITERATIONS
from pacro.exceptions import BarrierDomainError, ParameterError, TrajectoryFileError
from pacro.models import load_pinocchio, preset_params
from pacro.runs.metrics import solve_metrics

RNG = np.random.default_rng(1234)
LO = (-2.6, -2.0, -np.inf, -0.9)
HI = (2.6, np.inf, 2.8, 3.1)


def _fd(barrier, r, h=1e-6):
    grad, hess = np.zeros(r.size), np.zeros(r.size)
    for i in range(r.size):
        e = np.zeros(r.size)
        e[i] = h
        fp, gp, _ = barrier_value(barrier, r + e)
        fm, gm, _ = barrier_value(barrier, r - e)
        grad[i] = (fp - fm) / (2 * h)
        hess[i] = (gp[i] - gm[i]) / (2 * h)
    return grad, hess


def _points(region: str, n: int = 20, weights=(1.0, 1.0, 1.0, 1.0)) -> list[np.ndarray]:
    """Points r whose weighted values w * r lie inside, near or outside the bounds."""
    lo, hi = np.array([-2.6, -2.0, -3.0, -0.9]), np.array([2.6, 2.5, 2.8, 3.1])
    out = []
    for _ in range(n):
        r = RNG.uniform(lo + 0.2, hi - 0.2)
        if region == "near":  # within 1e-2 of an active bound
            i = RNG.integers(0, 4)
            r[i] = HI[i] - RNG.uniform(1e-3, 1e-2) if np.isfinite(HI[i]) else LO[i] + 5e-3
        elif region == "outside":
            i = RNG.integers(0, 4)
            r[i] = HI[i] + RNG.uniform(0.0, 0.3) if np.isfinite(HI[i]) else LO[i] - 0.2
        out.append(r / np.asarray(weights))
    return out


@pytest.mark.parametrize("region", ["inside", "near"])
@pytest.mark.parametrize("delta", [None, 0.05])
def test_log_barrier_derivatives_match_finite_differences(region, delta):
    weights = (1.0, 2.0, 0.5, 1.0)
    barrier = LogBarrier(LO, HI, beta=3.0, weights=weights, delta=delta)
    for r in _points(region, weights=weights):
        value, grad, hess = barrier_value(barrier, r)
        fd_grad, fd_hess = _fd(barrier, r, h=1e-7)
        scale = max(1.0, np.abs(grad).max())
        assert np.allclose(grad, fd_grad, rtol=1e-5, atol=1e-6 * scale), (r, grad, fd_grad)
        assert np.allclose(hess, fd_hess, rtol=1e-4, atol=1e-5 * max(1.0, hess.max()))


def test_relaxed_barrier_outside_is_finite_and_matches_fd():
    barrier = LogBarrier(LO, HI, beta=3.0, delta=0.05)
    for r in _points("outside"):
        value, grad, hess = barrier_value(barrier, r)
        assert np.isfinite(value) and np.all(np.isfinite(grad))
        fd_grad, fd_hess = _fd(barrier, r)
        assert np.allclose(grad, fd_grad, rtol=1e-5, atol=1e-5)
        assert np.allclose(hess, fd_hess, rtol=1e-4, atol=1e-4)


def test_relaxed_barrier_equals_strict_inside_and_is_c2_at_switch():
    strict, relaxed = LogBarrier((-1.0,), (1.0,)), LogBarrier((-1.0,), (1.0,), delta=0.1)
    r = np.array([0.3])
    assert barrier_value(strict, r)[0] == pytest.approx(barrier_value(relaxed, r)[0])
    below, above = np.array([0.9 - 1e-9]), np.array([0.9 + 1e-9])  # upper slack = 0.1
    for a, b in zip(barrier_value(relaxed, below), barrier_value(relaxed, above), strict=True):
        assert np.allclose(a, b, rtol=1e-6)


def test_report_formula_one_sided():
    # phi = -(1/beta) sum ln(b - w x)
    barrier = LogBarrier((-np.inf, -np.inf), (1.0, 2.0), beta=2.0, weights=(1.0, 3.0))
    x = np.array([0.2, 0.1])
    value, grad, hess = barrier_value(barrier, x)
    s = np.array([1.0 - 0.2, 2.0 - 0.3])
    assert value == pytest.approx(-0.5 * np.log(s).sum())
    assert np.allclose(grad, 0.5 * np.array([1.0, 3.0]) / s)
    assert np.allclose(hess, 0.5 * np.array([1.0, 9.0]) / s**2)


def test_strict_barrier_outside_raises():
    barrier = LogBarrier(LO, HI)
    with pytest.raises(BarrierDomainError) as info:
        barrier_value(barrier, np.array([2.7, 0.0, 0.0, 0.0]))
    assert info.value.index == 0 and info.value.bound == 2.6
    with pytest.raises(BarrierDomainError):
        barrier_value(barrier, np.array([0.0, 0.0, 0.0, -0.9]))  # on the bound


@pytest.mark.parametrize("kwargs", [dict(beta=0.0), dict(delta=-1.0), dict(weights=(1.0,))])
def test_barrier_parameters_are_validated(kwargs):
    with pytest.raises(ParameterError):
        LogBarrier(LO, HI, **kwargs)


def test_crocoddyl_activation_matches_numpy():
    barrier = LogBarrier(LO, HI, beta=5.0, delta=0.05)
    model = ActivationModelLogBarrier(barrier)
    data = model.createData()
    r = np.array([0.5, 1.9, -1.0, 3.05])
    model.calc(data, r)
    model.calcDiff(data, r)
    value, grad, hess = barrier_value(barrier, r)
    assert data.a_value == pytest.approx(value)
    assert np.allclose(data.Ar, grad) and np.allclose(np.diag(data.Arr), hess)


def test_selection_actuation():
    state = crocoddyl.StateMultibody(load_pinocchio(preset_params("default", "rotated")))
    act = ActuationModelSelection(state, 4)
    data = act.createData()
    act.calc(data, state.zero(), np.array([1.0, 2.0, 3.0, 4.0]))
    act.calcDiff(data, state.zero(), np.array([1.0, 2.0, 3.0, 4.0]))
    assert np.array_equal(data.tau, [1, 2, 3, 4, 0, 0])
    assert np.array_equal(data.dtau_du, np.vstack([np.eye(4), np.zeros((2, 4))]))


def test_crocoddyl_frame_residual_ocp_solves():
    """Canary for the crocoddyl/pinocchio ABI (pin 4.1.0 segfaults here with crocoddyl 3.2.1)."""
    model = load_pinocchio(preset_params("default", "rotated"))
    state = crocoddyl.StateMultibody(model)
    act = crocoddyl.ActuationModelFull(state)
    costs = crocoddyl.CostModelSum(state, act.nu)
    res = crocoddyl.ResidualModelFrameTranslation(
        state, model.getFrameId("pendulum_tip"), np.array([0.1, 0.7, 1.5]), act.nu
    )
    costs.addCost("tip", crocoddyl.CostModelResidual(state, res), 1.0)
    costs.addCost(
        "u", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, act.nu)), 1e-4
    )
    dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, act, costs)
    node = crocoddyl.IntegratedActionModelEuler(dam, 0.01)
    problem = crocoddyl.ShootingProblem(state.zero(), [node] * 10, node)
    xs, us = [state.zero()] * 11, [np.zeros(act.nu)] * 10
    initial = problem.calc(xs, us)
    solver = crocoddyl.SolverFDDP(problem)
    solver.solve(xs, us, 50)
    assert np.isfinite(solver.cost) and solver.iter > 0
    assert solver.cost < 0.1 * initial


# -- trajectories ------------------------------------------------------------------------------
P0 = np.array([0.0, 0.79, 1.55])


def test_setpoint():
    traj = setpoint(P0, "y", 0.15, 1)
    assert traj.kind == "setpoint" and traj.t.size == 3001 and traj.dt == pytest.approx(0.002)
    assert np.allclose(traj.p, P0 + [0, 0.15, 0])


def test_circle_defaults():
    traj = circle(P0)
    assert np.allclose(traj.p[0], P0)  # starts at the initial tip ...
    center = P0 + [0.0, 0.0, 0.1]
    assert np.allclose(np.linalg.norm(traj.p - center, axis=1), 0.1)
    assert np.all(traj.p[:, 2] >= P0[2] - 1e-12)  # ... which is the lowest point
    assert np.allclose(traj.p[:, 1], P0[1])  # xz-plane
    angle = np.unwrap(np.arctan2(traj.p[:, 0] - center[0], -(traj.p[:, 2] - center[2])))
    assert (angle[-1] - angle[0]) / (2 * np.pi) == pytest.approx(4.0)
    reverse = circle(P0, omega=-4)
    assert reverse.p[10, 0] < P0[0] < traj.p[10, 0]


def test_circle_other_planes_permute_axes():
    traj = circle(P0, plane="xy")
    assert np.allclose(traj.p[:, 2], P0[2])
    assert np.all(traj.p[:, 1] >= P0[1] - 1e-12)


def test_spiral_defaults():
    traj = spiral(P0)
    assert np.allclose(traj.p[0], P0)
    z = traj.p[:, 2] - P0[2]
    assert z.max() == pytest.approx(0.12) and np.argmax(z) == 1500 and z[-1] == pytest.approx(0)
    assert np.allclose(np.diff(z[:1500]), 0.12 / 1500)  # linear rise
    center = P0 + [0.0, -0.1, 0.0]
    assert np.allclose(np.linalg.norm((traj.p - center)[:, :2], axis=1), 0.1)


def test_figure_eight_and_ramp():
    traj = figure_eight(P0, ramp_time=1.0)
    assert np.allclose(traj.p[0], P0)
    speed = np.linalg.norm(np.diff(traj.p, axis=0), axis=1) / traj.dt
    assert speed[0] < 1e-3 < speed[600]


def test_cropped_holds_last_point():
    traj = circle(P0).cropped(1500)
    assert np.all(traj.p[1500:] == traj.p[1500])


@pytest.mark.parametrize("bad", [dict(radius=-0.1), dict(omega=0), dict(plane="xx")])
def test_bad_trajectory_parameters(bad):
    with pytest.raises(Exception) as info:
        circle(P0, **bad)
    assert "valid choices" in str(info.value) or "must be" in str(info.value)


def test_load_trajectory_csv_and_npy(tmp_path):
    t = np.linspace(0, 1, 11)
    rows = np.column_stack([t, 0.1 * t, np.zeros_like(t), np.ones_like(t)])
    csv = tmp_path / "a.csv"
    csv.write_text("t,x,y,z\n" + "\n".join(",".join(map(str, r)) for r in rows))
    traj = load_trajectory(csv)
    assert traj.t.size == 501 and traj.dt == pytest.approx(0.002)
    assert np.allclose(traj.p[250], [0.05, 0.0, 1.0])
    np.save(tmp_path / "a.npy", rows)
    rel = load_trajectory(tmp_path / "a.npy", p0=P0)
    assert np.allclose(rel.p[0], P0 + [0, 0, 1])


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("t,x,y\n0,0,0\n1,0,0\n", "expected 4 columns t, x, y, z, got 3"),
        ("0,0,0,0\n1,nan,0,0\n2,0,0,0\n", "row 2: NaN or infinite value"),
        ("0,0,0,0\n1,0,0,0\n1,0,0,0\n", "row 3: time is not strictly increasing"),
        ("0,0,0,0\n1,a,0,0\n", "row 2: not a number"),
    ],
)
def test_load_trajectory_errors_name_the_row(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(TrajectoryFileError, match=message):
        load_trajectory(path)


# -- metrics -----------------------------------------------------------------------------------
def test_tracking_errors_windows():
    n = 1000
    target = np.zeros((n, 3))
    tip = np.zeros((n, 3))
    tip[:, 0] = np.where(np.arange(n) < n - 300, 1.0, 0.003)
    angle = np.where(np.arange(n) < n - 300, 10.0, -0.5)
    pos, ang, steps = tracking_errors(tip, target, angle, "setpoint")
    assert (pos, ang, steps) == (pytest.approx(0.003), pytest.approx(0.5), 300)
    pos, ang, steps = tracking_errors(tip, target, angle, "path")
    assert pos == pytest.approx((700 * 1.0 + 300 * 0.003) / 1000) and steps == 1000


def test_solve_metrics():
    m = solve_metrics([0.001, 0.002, 0.010], [1, 2, 3], simulated_s=0.026, deadline_s=0.008)
    assert m["solver_time_s"] == pytest.approx(0.013)
    assert m["real_time_factor"] == pytest.approx(2.0)
    assert m["deadline_misses"] == 1 and m["iterations_mean"] == 2.0


def test_pendulum_angle():
    pivot = np.zeros((3, 3))
    tip = np.array([[0, 0, 1.0], [1.0, 0, 1.0], [0, 1e-10, 1.0]])
    assert np.allclose(pendulum_angle_deg(pivot, tip), [0.0, 45.0, np.degrees(1e-10)])


# -- closed loop -------------------------------------------------------------------------------
SHORT = dict(duration=1.5)


@pytest.mark.parametrize("controller", ["mpc", "pmpc"])
def test_short_closed_loop_balances(controller):
    result = run(SetpointTask("x", 0.05, -1), RunConfig(controller=controller, **SHORT))
    assert not result.fell, result.reason
    assert result.metrics.position_error_m < 0.01
    assert result.metrics.angle_error_deg < 1.0
    assert np.abs(result.record.angle_deg).max() < 15.0
    assert result.metrics.solves == 188  # one solve every 4 steps
    # the applied torques respect the model's limits
    assert np.all(np.abs(result.record.tau) <= np.array(result.torque_limits) + 1e-9)


def test_baseline_strategy_short_run():
    config = RunConfig(controller="mpc", mpc=MpcSettings(strategy="baseline"), duration=0.5)
    result = run(SetpointTask("x", 0.05, -1), config)
    assert not result.fell
    assert result.config.mpc.problem.actuation == "full"
    assert result.metrics.iterations_mean > 1.0  # solves to convergence, not one iteration


def test_same_inputs_same_numbers():
    a = run(SetpointTask("z", 0.05, 1), RunConfig(controller="mpc", duration=0.4))
    b = run(SetpointTask("z", 0.05, 1), RunConfig(controller="mpc", duration=0.4))
    assert np.array_equal(a.record.q, b.record.q) and np.array_equal(a.record.tau, b.record.tau)


def test_fall_is_a_result_with_data(tmp_path):
    result = run(
        CircleTask(radius=0.1, omega=4),
        RunConfig(controller="mpc", duration=1.0, fall_angle_deg=0.5),
    )
    assert result.fell and "pendulum fell" in result.reason
    assert 0 < result.record.t.size < 500
    written = save_run(result, tmp_path, plots=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["fell"] is True and (tmp_path / "run.npz") in written
    with np.load(tmp_path / "run.npz") as data:
        assert data["t"].size == result.record.t.size


def test_cli_run_setpoint_writes_outputs(tmp_path):
    result = CliRunner().invoke(
        main,
        [
            "run-setpoint",
            "--controller",
            "mpc",
            "--distance",
            "0.05",
            "--duration",
            "1",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "position error (last 0.6 s)" in result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    for key in (
        "position_error_m",
        "angle_error_deg",
        "fell",
        "solver_time_s",
        "preplan_time_s",
        "real_time_factor",
        "settings",
        "task_settings",
    ):
        assert key in summary
    assert summary["settings"]["mpc"]["horizon"] == 20
    with np.load(tmp_path / "run.npz") as data:
        assert {"t", "q", "v", "tau", "tip", "tip_target", "angle_deg"} <= set(data.files)
        assert data["tau"].shape == (500, 4)
    for png in ("tip.png", "angle.png", "torques.png"):
        assert (tmp_path / png).stat().st_size > 1000


def test_cli_fall_exits_1_and_keeps_data(tmp_path):
    result = CliRunner().invoke(
        main,
        [
            "run-circle",
            "--controller",
            "mpc",
            "--duration",
            "1",
            "--fall-angle",
            "0.5",
            "--out",
            str(tmp_path),
            "--no-plots",
        ],
    )
    assert result.exit_code == 1
    assert "YES: pendulum fell" in result.output
    assert json.loads((tmp_path / "summary.json").read_text())["fell"] is True


def test_cli_run_trajectory(tmp_path):
    t = np.linspace(0, 1, 51)
    rows = np.column_stack([t, 0.03 * np.sin(2 * np.pi * t), np.zeros_like(t), np.zeros_like(t)])
    path = tmp_path / "traj.csv"
    path.write_text("\n".join(",".join(map(str, r)) for r in rows))
    result = CliRunner().invoke(
        main, ["run-trajectory", str(path), "--relative", "--controller", "mpc"]
    )
    assert result.exit_code == 0, result.output
    assert "position error (whole run)" in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run-setpoint", "--config", "upside-down"], "'upside-down' is not one of"),
        (["run-circle", "--omega", "0"], "omega = 0: must be a non-zero integer"),
        (["run-trajectory", "missing.csv"], "missing.csv: no such file"),
    ],
)
def test_cli_run_bad_input_exits_2(args, message, tmp_path):
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2
    assert message in result.output and "Traceback" not in result.output


def test_cli_trajectory_file_error_names_row(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("0,0,0,0\n0.5,0,0,0\n0.4,0,0,0\n")
    result = CliRunner().invoke(main, ["run-trajectory", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert result.output.strip() == f"error: {path}, row 3: time is not strictly increasing"
    assert not (tmp_path / "o").exists()


def test_speed_benchmark_rows_and_speedup(tmp_path):
    from pacro.experiments.speed import SPEED_KEYS, run_speed_benchmark, speed_cases

    cases = speed_cases([10], [4], tasks=["mpc-setpoint"], extra=(), duration=0.3)
    assert [(c.strategy, c.horizon, c.factor) for c in cases] == [
        ("fast", 10, 4),
        ("baseline", 10, 4),
    ]
    rows = run_speed_benchmark(cases)
    for row in rows:
        assert set(SPEED_KEYS) <= set(row)
    fast, base = rows
    assert fast["speedup_vs_baseline"] == pytest.approx(
        base["solver_time_s"] / fast["solver_time_s"]
    )
    assert base["speedup_vs_baseline"] == pytest.approx(1.0)
    assert base["iterations_mean"] > fast["iterations_mean"] >= 1.0


def test_cli_benchmark_speed_writes_results(tmp_path):
    result = CliRunner().invoke(
        main,
        [
            "benchmark",
            "speed",
            "--horizons",
            "5",
            "--factors",
            "4",
            "--no-extra",
            "--duration",
            "0.2",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    rows = json.loads((tmp_path / "speed.json").read_text())
    assert len(rows) == 4 and {r["task"] for r in rows} == {"pmpc-setpoint", "mpc-setpoint"}
    assert (tmp_path / "speed.md").read_text().startswith("<!-- produced by `pacro benchmark")


def test_mpc_settings_validation():
    from pacro.exceptions import UnknownNameError

    with pytest.raises(UnknownNameError, match="fast, baseline"):
        MpcSettings(strategy="turbo")
    with pytest.raises(ParameterError, match="horizon"):
        MpcSettings(horizon=0)

    def solved(**request):
        return resolve(MpcSettings(**request), "pmpc", "setpoint").mpc

    assert solved(strategy="baseline").iterations == 100
    assert solved(strategy="baseline").problem.actuation == "full"
    assert solved().node_factors == [4] * 20
    assert solved(tail_nodes=10).node_factors == [4] * 10 + [8] * 10
    assert solved(horizon=5, factor=1, deadline_budget=False).iterations == MAX_FAST_ITERATIONS
    # The deadline budget: fewer iterations where the control period is shorter.
    assert 1 <= solved(horizon=20, factor=1).iterations < solved().iterations
    assert solved(max_iterations=50).iterations == 50  # an explicit cap wins
    assert solved(max_iterations=50).solver.iterations_rule == "given"
    assert solved().problem.actuation == "penalized"
    assert solved().problem.torque_margin == pytest.approx(0.1)
    assert solved(strategy="baseline").problem.torque_margin == 0.0


def test_problems_are_single_threaded():
    from pacro.control import ProblemFactory, ProblemSettings
    from pacro.models import get_configuration

    model = load_pinocchio(preset_params("default", "rotated"))
    x0 = np.concatenate([get_configuration("rotated").q, np.zeros(6)])
    factory = ProblemFactory(model, x0, np.array([150.0, 125.0, 40.0, 60.0]), ProblemSettings())
    problem, _ = factory.build(5, 0.008)
    assert problem.nthreads == 1
    with pytest.raises(ParameterError, match="threads"):
        ProblemSettings(threads=0)


def test_penalized_hinge_inputs_stay_negligible():
    from pacro.control import CostWeights, MpcController, ProblemFactory, ProblemSettings
    from pacro.models import get_configuration

    model = load_pinocchio(preset_params("default", "rotated"))
    x0 = np.concatenate([get_configuration("rotated").q, np.zeros(6)])
    factory = ProblemFactory(
        model,
        x0,
        np.array([150.0, 125.0, 40.0, 60.0]),
        ProblemSettings(weights=CostWeights.tracking()),
    )
    target = circle(factory.tip_position(x0), duration=0.5)
    settings = resolve(MpcSettings(), "pmpc", "path").mpc
    controller = MpcController(factory, target, settings)
    controller.reset(x0)
    us = np.asarray(controller.solver.us)
    assert us.shape == (20, 6)
    # The planner's hinge inputs are never applied: they must stay far below the pendulum's
    # gravity torque at 1 deg of tilt (0.5 kg * 9.81 m/s^2 * 0.15 m * sin 1 deg ~ 1.3e-2 N m).
    assert np.abs(us[:, 4:]).max() < 1e-4
    assert np.abs(us[:, :4]).max() > 1.0  # while the arm inputs do the work


def test_run_refuses_unwritable_out_and_unreachable_targets_up_front(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = CliRunner().invoke(main, ["run-setpoint", "--out", str(blocker / "run")])
    assert result.exit_code == 2 and result.output.startswith("error: "), result.output
    assert "cannot write here" in result.output
    far = CliRunner().invoke(main, ["run-circle", "--radius", "1e9", "--out", str(tmp_path / "o")])
    assert far.exit_code == 2 and "target out of reach" in far.output, far.output
    assert len(far.output.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()  # the output check leaves no folder behind
    from pacro.exceptions import UnreachableTargetError

    with pytest.raises(UnreachableTargetError, match="reaches 1.259 m"):
        run(CircleTask(radius=0.8), RunConfig(duration=0.2))


def test_torque_smoothness_metrics():
    from pacro.runs.metrics import torque_metrics

    tau = np.array([[0.0, 40.0], [1.0, 40.0], [3.0, -40.0], [3.0, 10.0]])
    rate, saturation = torque_metrics(tau, np.array([150.0, 40.0]))
    assert rate == pytest.approx((1.0, (0 + 80 + 50) / 3))
    assert saturation == pytest.approx((0.0, 0.75))
    result = run(SetpointTask("x", 0.1, -1), RunConfig(duration=0.2))
    summary = result.summary()
    assert len(summary["torque_rate_nm"]) == 4 and len(summary["torque_saturation"]) == 4
    expected = np.abs(np.diff(result.record.tau, axis=0)).mean(axis=0)
    assert np.allclose(summary["torque_rate_nm"], expected)


@pytest.mark.parametrize("task", [CircleTask(0.1, 1, "xz"), FigureEightTask(0.1, 1, "xz")])
def test_a_path_ends_without_a_torque_burst(task):
    # The horizon sees the path go on beyond the run's end; held there, PMPC asked for a stop
    # within one horizon (J2 at 96 % of its limit in the last 0.2 s of this circle).
    r = run(task, RunConfig(controller="pmpc", duration=2.0))
    t, limits = r.record.t, np.array(r.torque_limits)
    last = t >= t[-1] - 0.5
    assert not r.fell
    assert (np.abs(r.record.tau[last]) / limits).max() < 0.5
    assert r.preplan.tip.t[-1] > t[-1]  # the plan goes on beyond the run
