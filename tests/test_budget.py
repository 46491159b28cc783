"""The fast strategy's deadline budget: the solve-time model and the iteration caps it sets."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pacro.control import MpcSettings, RunConfig, SetpointTask, SolveCost, resolve, run
from pacro.control.strategy import MAX_FAST_ITERATIONS, REGULARIZATION_DECAY
from pacro.exceptions import ParameterError


def _solver(controller: str = "mpc", kind: str = "setpoint", **request):
    """The solver settings the request resolves to."""
    return resolve(MpcSettings(**request), controller, kind).mpc.solver

COST = SolveCost(fixed_s=1e-4, first_per_node_s=4e-5, iteration_s=1e-5, iteration_per_node_s=4e-5)


@pytest.mark.parametrize("name", ["fixed_s", "first_per_node_s", "iteration_s",
                                  "iteration_per_node_s"])  # fmt: skip
@pytest.mark.parametrize("value", [-1e-6, float("nan"), float("inf"), "1e-4", None, True])
def test_solve_cost_is_validated(name, value):
    with pytest.raises(ParameterError, match=name):
        SolveCost(**{name: value})


def test_an_iteration_must_cost_time():
    with pytest.raises(ParameterError, match="iteration_s"):
        SolveCost(iteration_s=0.0, iteration_per_node_s=0.0)


def test_solve_time_is_linear_in_nodes_and_iterations():
    assert COST.time(10, 1) == pytest.approx(1e-4 + 10 * 4e-5)
    assert COST.time(10, 3) - COST.time(10, 2) == pytest.approx(1e-5 + 10 * 4e-5)


@given(horizon=st.integers(1, 60), seconds=st.floats(1e-5, 0.1), cap=st.integers(1, 100))
def test_budget_is_the_most_iterations_that_fit(horizon, seconds, cap):
    n = COST.budget(horizon, seconds, cap)
    assert 1 <= n <= cap
    assert n == 1 or COST.time(horizon, n) <= seconds * (1 + 1e-12)
    assert n == cap or COST.time(horizon, n + 1) > seconds


@given(horizon=st.integers(1, 60), seconds=st.floats(1e-4, 0.05))
def test_budget_grows_with_time_and_shrinks_with_nodes(horizon, seconds):
    assert COST.budget(horizon, 2 * seconds, 1000) >= COST.budget(horizon, seconds, 1000)
    assert COST.budget(horizon + 5, seconds, 1000) <= COST.budget(horizon, seconds, 1000)


def test_settings_budget_by_horizon_and_factor():
    caps = {(h, f): _solver(horizon=h, factor=f).max_iterations
            for h in (5, 10, 20) for f in (1, 2, 4)}  # fmt: skip
    for h in (5, 10, 20):
        assert caps[h, 1] <= caps[h, 2] <= caps[h, 4] <= MAX_FAST_ITERATIONS
    for f in (1, 2, 4):
        assert caps[5, f] >= caps[10, f] >= caps[20, f] >= 1
    cheap = SolveCost(fixed_s=0.0, first_per_node_s=0.0, iteration_s=1e-9,
                      iteration_per_node_s=0.0)  # fmt: skip
    assert _solver(horizon=20, factor=1, solve_cost=cheap).max_iterations == MAX_FAST_ITERATIONS
    assert _solver(horizon=20, factor=1, deadline_budget=False).max_iterations == (
        MAX_FAST_ITERATIONS)
    assert _solver(strategy="baseline", horizon=20, factor=1).max_iterations == 100
    with pytest.raises(ParameterError, match="solve_cost"):
        MpcSettings(solve_cost={"fixed_s": 0.0})


def test_controller_never_exceeds_the_budget():
    # H 20 at f 1 (2 ms): the model allows one iteration; a setpoint's first solves want more.
    mpc = MpcSettings(horizon=20, factor=1)
    assert _solver(horizon=20, factor=1).max_iterations == 1
    result = run(SetpointTask("x", 0.15, 1), RunConfig(controller="mpc", duration=0.1, mpc=mpc))
    assert result.metrics.iterations_mean == 1.0
    unbudgeted = MpcSettings(horizon=20, factor=1, deadline_budget=False)
    free = run(SetpointTask("x", 0.15, 1),
               RunConfig(controller="mpc", duration=0.1, mpc=unbudgeted))  # fmt: skip
    assert free.metrics.iterations_mean > 1.0


def test_warm_regularization_makes_the_budget_balance_a_setpoint_step():
    # H 10 at f 1 allows 3 iterations. From Crocoddyl's minimum regularisation the first
    # solves after the step spend them on rejected line searches, and the pendulum falls
    # within 0.1 s; starting from the previous solve's regularisation they make progress.
    task = SetpointTask("y", 0.05, -1)
    mpc = MpcSettings(horizon=10, factor=1)
    solver = _solver(horizon=10, factor=1)
    assert solver.max_iterations == 3 and solver.warm_regularization
    warm = run(task, RunConfig(configuration="human-like", controller="mpc", duration=0.3,
                               mpc=mpc))  # fmt: skip
    cold = run(task, RunConfig(configuration="human-like", controller="mpc", duration=0.3,
                               mpc=MpcSettings(horizon=10, factor=1,
                                               warm_regularization=False)))  # fmt: skip
    assert not warm.fell and cold.fell
    assert not _solver(strategy="baseline").warm_regularization



def test_regularization_decay_needs_a_second_iteration():
    assert _solver(horizon=20, factor=1).max_iterations == 1
    assert _solver(horizon=20, factor=1).regularization_decay == 1.0
    assert _solver(horizon=5, factor=4).regularization_decay == REGULARIZATION_DECAY
    assert _solver(horizon=20, factor=1, regularization_decay=3).regularization_decay == 3.0
    assert _solver(horizon=5, factor=4, regularization_decay=1).regularization_decay == 1.0
    assert _solver(horizon=5, factor=4, strategy="baseline").regularization_decay == 1.0


@pytest.mark.parametrize("value", [0.5, 0, float("nan"), float("inf"), "10", True])
def test_regularization_decay_is_validated(value):
    with pytest.raises(ParameterError, match="regularization_decay"):
        MpcSettings(regularization_decay=value)


def test_regularization_decay_balances_a_far_setpoint():
    # Standard configuration, H 10 f 4 (13 iterations), 15 cm along -x: a regularisation kept
    # whole after the hard first solves stalls the next ones at their cap and the pendulum
    # falls within 0.7 s; divided by ten per solve, the solves converge and it balances.
    # (Measured with the gains applied between solves, as plain MPC did on setpoints then, on
    # the arm model before its inertials were mapped into pacro's frames: with the mapped
    # inertials both balance this run, so the finding is pinned to the model it was made on.)
    task, old = SetpointTask("x", 0.15, -1), {"spec_frames_unmapped": True}
    kept = run(task, RunConfig(configuration="standard", controller="mpc", duration=1.0,
                               mpc=MpcSettings(horizon=10, factor=4, feedback=True,
                                               regularization_decay=1)), **old)  # fmt: skip
    mpc = MpcSettings(horizon=10, factor=4, feedback=True)
    decayed = run(task, RunConfig(configuration="standard", controller="mpc", duration=1.0,
                                  mpc=mpc), **old)  # fmt: skip
    assert kept.fell and not decayed.fell


def test_pmpc_keeps_the_warm_regularisation_whole():
    assert _solver("mpc", "setpoint", horizon=10).regularization_decay == REGULARIZATION_DECAY
    assert _solver("mpc", "path", horizon=10).regularization_decay == REGULARIZATION_DECAY
    assert _solver("pmpc", "setpoint", horizon=10).regularization_decay == 1.0
    assert _solver("pmpc", "path", horizon=10, regularization_decay=5).regularization_decay == 5
    # without warm regularisation there is nothing to decay
    assert _solver(warm_regularization=False, regularization_decay=5).regularization_decay == 1
