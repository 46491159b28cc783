"""The fast strategy's iteration budget, deadline guard, torque margin and move suppression."""

from dataclasses import replace

import numpy as np
import pytest
from wam_factory import LIMITS
from wam_factory import rotated_factory as _factory  # noqa: I001  (tests/ is on sys.path)

from pacro.control import MpcSettings, ProblemSettings, RunConfig, SetpointTask, prepare, run
from pacro.exceptions import ParameterError


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"torque_margin": 1.0}, "torque_margin"), ({"torque_margin": -0.1}, "torque_margin"),
     ({"torque_rate": float("nan")}, "torque_rate"), ({"torque_rate": -1.0}, "torque_rate")],
)  # fmt: skip
def test_problem_settings_reject_bad_values(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        ProblemSettings(**kwargs)


@pytest.mark.parametrize("share", [0.0, 1.5, float("nan")])
def test_deadline_share_must_be_a_share(share):
    with pytest.raises(ParameterError, match="deadline_share"):
        MpcSettings(deadline_share=share)


def test_plans_keep_the_margin_and_actuators_get_the_full_limit():
    factory = _factory(torque_margin=0.1)
    np.testing.assert_allclose(factory.u_ub[:4], 0.9 * LIMITS)
    np.testing.assert_allclose(factory.torque_limits, LIMITS)
    problem, _ = factory.build(3, 0.008)
    for node in problem.runningModels:
        np.testing.assert_allclose(node.u_ub[:4], 0.9 * LIMITS)
    # The MPC's output (feedforward + feedback) is clipped at the actuators' limit, not the plan's.
    p = prepare(SetpointTask(), RunConfig(controller="mpc", duration=0.05))
    c = p.controller
    assert c.factory.settings.torque_margin == pytest.approx(0.1)
    np.testing.assert_allclose(c._limits, p.params.torque_limits)


def test_rate_cost_only_on_the_first_node_and_follows_the_applied_torque():
    factory = _factory(torque_rate=5.0)
    problem, handles = factory.build(4, 0.008)
    costs = [set(m.differential.costs.costs.todict()) for m in problem.runningModels]
    assert "torque_rate" in costs[0] and all("torque_rate" not in c for c in costs[1:])
    assert handles.rate is not None and _factory().build(4, 0.008)[1].rate is None
    # In closed loop the first node's reference is the torque applied at the step before.
    mpc = MpcSettings(horizon=10, factor=2, feedback=True,
                      problem=ProblemSettings(torque_rate=5.0))  # fmt: skip
    p = prepare(SetpointTask(), RunConfig(controller="mpc", mpc=mpc, duration=0.05))
    c = p.controller
    x = np.concatenate([p.q0, np.zeros(6)])
    c.reset(x)
    np.testing.assert_allclose(c.handles.rate.reference[:4], c.factory.u_ref[:4])
    c.step(x, 0.0)
    x1 = x.copy()
    x1[6:] = 0.05  # off the nominal state: the feedback changes the torque between solves
    applied = c.step(x1, 0.002).copy()
    assert not np.allclose(applied, c.factory.u_ref[:4])
    c.step(x, 0.004)  # a solve: its reference is the torque applied one step earlier
    np.testing.assert_allclose(c.handles.rate.reference[:4], applied)


def test_the_rate_cost_penalises_torque_changes():
    """Same solve, one with a heavy move-suppression weight: its first torque stays nearer
    the reference torque."""
    free, heavy = _factory(), _factory(torque_rate=1e3)
    x0 = free.x0
    target = free.tip_position(x0) + np.array([0.1, 0.0, 0.0])
    import crocoddyl

    deltas = []
    for factory in (free, heavy):
        problem, handles = factory.build(10, 0.008)
        for r in handles.tip:
            r.reference = target
        if handles.rate is not None:
            handles.rate.reference = factory.u_ref
        solver = crocoddyl.SolverBoxFDDP(problem)
        solver.solve([x0] * 11, [factory.u_ref] * 10, 50, False)
        deltas.append(np.abs(solver.us[0][:4] - factory.u_ref[:4]).sum())
    assert deltas[1] < 0.5 * deltas[0]


def test_budget_stops_at_convergence_and_guard_cuts_to_the_deadline():
    task = SetpointTask("x", 0.1, -1)
    base = RunConfig(controller="mpc", duration=0.3, mpc=MpcSettings(horizon=10, factor=2))
    p = prepare(task, base)
    x = np.concatenate([p.q0, np.zeros(6)])
    c = p.controller
    c.reset(x)
    for k in range(20):
        c.step(x, k * 0.002)
    its = c.stats.iterations
    assert max(its) <= c.settings.iterations and min(its) >= 1 and c.stats.cuts == 0
    # A guard with an impossible share cuts every solve that needs a second iteration (the
    # deadline budget off: it would allow only one iteration to begin with).
    guarded = replace(base, mpc=replace(base.mpc, deadline_guard=True, deadline_share=1e-6,
                                        deadline_budget=False))
    g = prepare(task, guarded).controller
    g.reset(x)
    for k in range(20):
        g.step(x, k * 0.002)
    assert max(g.stats.iterations) == 1 and g.stats.cuts > 0


def test_fast_runs_are_reproducible_without_the_guard():
    config = RunConfig(controller="mpc", duration=0.2, mpc=MpcSettings(horizon=10, factor=2))
    a, b = run(SetpointTask(), config), run(SetpointTask(), config)
    np.testing.assert_array_equal(a.record.tau, b.record.tau)
    assert a.metrics.iterations_mean == b.metrics.iterations_mean


def test_plain_mpc_on_a_setpoint_holds_each_solves_torque():
    fast = MpcSettings(horizon=10, factor=4)
    assert fast.use_feedback  # paths and PMPC apply the gains between solves
    assert not fast.for_run("mpc", False).use_feedback
    assert fast.for_run("mpc", True).use_feedback and fast.for_run("pmpc", False).use_feedback
    assert MpcSettings(feedback=True).for_run("mpc", False).use_feedback  # given wins
    assert not MpcSettings(strategy="baseline").for_run("pmpc", True).use_feedback
    assert not fast.use_feedback_scaling
    assert not MpcSettings(feedback=False, feedback_scaling=True).use_feedback_scaling
    for name in ("feedback", "feedback_scaling", "warm_regularization"):
        with pytest.raises(ParameterError, match=name):
            MpcSettings(**{name: "yes"})
    p = prepare(SetpointTask(), RunConfig(controller="mpc", mpc=fast, duration=0.05))
    c = p.controller
    x = np.concatenate([p.q0, np.zeros(6)])
    c.reset(x)
    solved = c.step(x, 0.0).copy()
    x1 = x.copy()
    x1[6:] = 0.05  # off the nominal state: held, the torque does not change until the next solve
    np.testing.assert_array_equal(c.step(x1, 0.002), solved)


def test_the_scaled_correction_keeps_its_direction_within_the_limits():
    p = prepare(SetpointTask(), RunConfig(controller="mpc", duration=0.05))
    c = p.controller
    lim = c._limits
    c._u0[:4] = 0.5 * lim
    fb = np.array([1.0, -0.5, 0.25, 0.0]) * lim  # J1 would reach 1.5 x its limit
    u = np.concatenate([c._u0[:4] + fb, c._u0[4:]])
    c._scale_correction(u)
    np.testing.assert_allclose(u[:4], c._u0[:4] + 0.5 * fb)  # J1 just at its limit
    assert u[0] == pytest.approx(lim[0]) and np.all(np.abs(u[:4]) <= lim + 1e-12)
    inside = np.concatenate([c._u0[:4] + 0.1 * fb, c._u0[4:]])
    kept = inside.copy()
    c._scale_correction(inside)
    np.testing.assert_array_equal(inside, kept)  # within the limits: untouched


def test_holding_the_torque_balances_a_far_setpoint_the_clipped_gains_drop():
    # Standard configuration, H 10 f 4, 15 cm along -y: with the correction clipped at J1's
    # limit and the other joints given theirs whole, J3 reaches 25 rad/s within 8 ms and the
    # pendulum falls 0.13 s after the step (the run of experiment 1 where fast fell and the
    # baseline balanced). Held between solves, or scaled into the limits, it balances.
    task = SetpointTask("y", 0.15, -1)
    variants = {"held": {}, "clipped": {"feedback": True},
                "scaled": {"feedback": True, "feedback_scaling": True}}
    fell = {name: run(task, RunConfig(configuration="standard", controller="mpc", duration=0.5,
                                      mpc=MpcSettings(horizon=10, factor=4, **kw))).fell
            for name, kw in variants.items()}  # fmt: skip
    assert fell == {"held": False, "clipped": True, "scaled": False}
