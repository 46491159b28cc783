"""The fast strategy's smooth weights: the joint-acceleration cost and its references."""

from dataclasses import replace

import crocoddyl
import numpy as np
import pytest
from wam_factory import rotated_factory  # noqa: I001  (tests/ is on sys.path)

from pacro.control import (
    CircleTask,
    CostWeights,
    MpcSettings,
    RunConfig,
    SetpointTask,
    prepare,
    run,
)
from pacro.exceptions import ParameterError


def _factory(weights: CostWeights):
    return rotated_factory(weights=weights)


@pytest.mark.parametrize("value", [-1e-3, float("nan"), float("inf")])
def test_acceleration_weight_is_validated(value):
    with pytest.raises(ParameterError, match="acceleration"):
        CostWeights(acceleration=value)


def test_acceleration_cost_on_every_running_node_only():
    factory = _factory(CostWeights.smooth_tracking())
    problem, handles = factory.build(5, 0.008)
    for node in problem.runningModels:
        assert "acceleration" in node.differential.costs.costs.todict()
    assert "acceleration" not in problem.terminalModel.differential.costs.costs.todict()
    assert len(handles.acceleration) == 5
    assert _factory(CostWeights.tracking()).build(5, 0.008)[1].acceleration == []


def test_acceleration_cost_derivatives_match_finite_differences():
    """The node's cost gradient with only the acceleration term, against Crocoddyl's NumDiff."""
    zero = {name: 0.0 for name in CostWeights.__dataclass_fields__}
    factory = _factory(CostWeights(**{**zero, "acceleration": 1.0}))
    problem, handles = factory.build(1, 0.008)
    handles.acceleration[0].reference = np.array([0.5, -1.0, 2.0, 0.0, 3.0, -2.0])
    node = problem.runningModels[0]
    numdiff = crocoddyl.ActionModelNumDiff(node, True)
    rng = np.random.default_rng(0)
    x = factory.x0 + np.concatenate([0.1 * rng.standard_normal(6), rng.standard_normal(6)])
    u = factory.u_ref + rng.standard_normal(factory.nu)
    u[4:] = 0.0  # hinge inputs are penalised by 1e8: keep the cost finite in scale
    data, nd_data = node.createData(), numdiff.createData()
    node.calc(data, x, u)
    node.calcDiff(data, x, u)
    numdiff.calc(nd_data, x, u)
    numdiff.calcDiff(nd_data, x, u)
    assert data.cost > 1.0  # the residual is not trivially zero
    scale = np.abs(data.Lx).max() + np.abs(data.Lu).max()
    np.testing.assert_allclose(data.Lx, nd_data.Lx, atol=1e-4 * scale)
    np.testing.assert_allclose(data.Lu, nd_data.Lu, atol=1e-4 * scale)


def test_strategies_pick_their_weights():
    """The baseline keeps the report's weights; fast gets the smooth presets on paths."""
    path = CircleTask(omega=1)
    cases = [("mpc", "fast", SetpointTask(), CostWeights.setpoint()),
             ("mpc", "baseline", SetpointTask(), CostWeights.setpoint()),
             ("mpc", "fast", path, CostWeights.smooth_tracking()),
             ("mpc", "baseline", path, CostWeights.tracking())]  # fmt: skip
    for controller, strategy, task, expected in cases:
        config = RunConfig(controller=controller, duration=0.05,
                           mpc=MpcSettings(horizon=5, strategy=strategy))  # fmt: skip
        assert prepare(task, config).controller.factory.settings.weights == expected
    explicit = RunConfig(controller="mpc", duration=0.05, weights=CostWeights.tracking())
    assert prepare(path, explicit).controller.factory.settings.weights.acceleration == 0


@pytest.mark.parametrize(
    ("horizon", "factor", "strategy"),
    [(20, 4, "fast"), (5, 1, "fast"), (20, 4, "baseline"), (5, 1, "baseline")],
)  # fmt: skip
def test_smooth_presets_follow_the_strategy_at_any_horizon(horizon, factor, strategy):
    mpc = MpcSettings(horizon=horizon, factor=factor, strategy=strategy)
    p = prepare(CircleTask(omega=1), RunConfig(controller="mpc", duration=0.05, mpc=mpc))
    expected = CostWeights.smooth_tracking() if strategy == "fast" else CostWeights.tracking()
    assert p.controller.factory.settings.weights == expected


def test_pmpc_acceleration_references_are_the_plans_node_accelerations():
    config = RunConfig(duration=0.3, mpc=MpcSettings(horizon=10, factor=2))
    p = prepare(SetpointTask(), config)
    c = p.controller
    x = np.concatenate([p.q0, np.zeros(6)])
    c.reset(x)
    for k in range(6):
        c.step(x, k * 0.002)  # the solve at step 4 sets the references from t = 0.008 s
    v = p.plan.states[:, 6:]
    for k, residual in enumerate(c.handles.acceleration):
        expected = (v[4 + 2 * (k + 1)] - v[4 + 2 * k]) / 0.004
        np.testing.assert_allclose(residual.reference, expected, atol=1e-9)
    assert any(np.abs(r.reference).max() > 1e-3 for r in c.handles.acceleration)
    # Plain MPC has no plan: its references stay zero.
    m = prepare(CircleTask(omega=1), replace(config, controller="mpc")).controller
    m.reset(x)
    m.step(x, 0.0)
    assert all(np.all(r.reference == 0) for r in m.handles.acceleration)


def test_smooth_weights_stop_the_chatter_on_a_circle():
    """The default circle: the report's tracking weights make the torques jump at the solves
    (J2: 7.7 N m per step on average); with the smooth preset no joint's mean step reaches
    1 N m (0.47 on J2; the issue's 0.5 target is the benchmark's, not this test's)."""
    task = CircleTask()
    smooth = run(task, RunConfig())
    report = CostWeights.tracking()
    rough = run(task, RunConfig(weights=report, preplan_weights=report))
    assert not smooth.fell and not rough.fell
    assert max(smooth.metrics.torque_rate_nm) < 1.0
    assert max(rough.metrics.torque_rate_nm) > 5 * max(smooth.metrics.torque_rate_nm)
