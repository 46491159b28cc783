"""The fast strategy's iteration budget, torque margin and torque held between solves."""

from dataclasses import replace

import numpy as np
import pytest
from wam_factory import LIMITS
from wam_factory import rotated_factory as _factory  # noqa: I001  (tests/ is on sys.path)

from pacro.control import (
    MpcSettings,
    ProblemSettings,
    RunConfig,
    SetpointTask,
    prepare,
    resolve,
    run,
    simulate,
)
from pacro.exceptions import ParameterError


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"torque_margin": 1.0}, "torque_margin"), ({"torque_margin": -0.1}, "torque_margin"),
     ({"torque_margin": float("nan")}, "torque_margin")],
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


def test_budget_caps_the_iterations_and_solves_stop_at_convergence():
    task = SetpointTask("x", 0.1, -1)
    config = RunConfig(controller="mpc", duration=0.3, mpc=MpcSettings(horizon=10, factor=2))
    p = prepare(task, config)
    s = p.config
    simulate(p.mj_model, p.controller, p.q0, p.target.p, 150, s.fall_angle_deg, s.plant,
             s.sensing, s.disturbances)  # fmt: skip
    its, cap = p.controller.stats.iterations, s.mpc.solver.max_iterations
    assert cap == 6 and len(its) == 75
    # Right after the setpoint step the solves use the whole budget ...
    assert its[:3].count(cap) >= 1
    # ... and, converged, the warm-started solves stop early, below the cap.
    assert np.mean(its[-20:]) < 2


def test_fast_runs_are_reproducible():
    config = RunConfig(controller="mpc", duration=0.2, mpc=MpcSettings(horizon=10, factor=2))
    a, b = run(SetpointTask(), config), run(SetpointTask(), config)
    np.testing.assert_array_equal(a.record.tau, b.record.tau)
    assert a.metrics.iterations_mean == b.metrics.iterations_mean


def test_plain_mpc_on_a_setpoint_holds_each_solves_torque():
    fast = MpcSettings(horizon=10, factor=4)

    def feedback(controller, kind, **request):
        return resolve(replace(fast, **request), controller, kind).mpc.feedback

    assert not feedback("mpc", "setpoint")
    assert feedback("mpc", "path") and feedback("pmpc", "setpoint") and feedback("pmpc", "path")
    assert feedback("mpc", "setpoint", feedback=True)  # given wins
    assert not feedback("pmpc", "path", strategy="baseline")
    for name in ("feedback", "warm_regularization"):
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


def test_holding_the_torque_balances_a_far_setpoint_the_clipped_gains_drop():
    # Standard configuration, H 10 f 4, 15 cm along -y: with the correction clipped at J1's
    # limit and the other joints given theirs whole, J3 reaches 25 rad/s within 8 ms and the
    # pendulum falls 0.13 s after the step (the run of experiment 1 where fast fell and the
    # baseline balanced). Held between solves, it balances. Found on the arm model before its
    # inertials were mapped into pacro's frames (with them both balance): pinned to that model.
    task = SetpointTask("y", 0.15, -1)
    variants = {"held": {}, "clipped": {"feedback": True}}
    fell = {name: run(task, RunConfig(configuration="standard", controller="mpc", duration=0.5,
                                      mpc=MpcSettings(horizon=10, factor=4, **kw)),
                      spec_frames_unmapped=True).fell
            for name, kw in variants.items()}  # fmt: skip
    assert fell == {"held": False, "clipped": True}
