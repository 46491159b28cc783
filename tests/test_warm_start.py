"""How online solves are warm-started: the shifted previous solution or a rollout of it."""

import numpy as np
import pytest

from pacro.control import MpcSettings, RunConfig, SetpointTask, prepare, run
from pacro.control.mpc import WARM_STARTS
from pacro.exceptions import UnknownNameError


def test_warm_start_defaults_and_validation():
    assert WARM_STARTS == ("shift", "rollout")
    assert MpcSettings().warm_start_mode == "shift"
    assert MpcSettings(strategy="baseline").warm_start_mode == "shift"  # the report's way
    assert MpcSettings(warm_start="rollout").warm_start_mode == "rollout"
    assert MpcSettings(strategy="baseline", warm_start="rollout").warm_start_mode == "rollout"
    with pytest.raises(UnknownNameError, match="warm_start.*rollout"):
        MpcSettings(warm_start="roll")


def _controller(warm_start: str):
    config = RunConfig(configuration="standard", controller="mpc", duration=0.2,
                       mpc=MpcSettings(horizon=10, factor=4, warm_start=warm_start))  # fmt: skip
    p = prepare(SetpointTask("y", 0.15, -1), config)
    x0 = np.concatenate([p.q0, np.zeros(p.pin_model.nv)])
    p.controller.reset(x0)
    return p.controller, x0


def test_rollout_starts_at_the_measured_state_without_gaps():
    # Away from the predicted state, the shifted start has a gap at its first node; the
    # rollout's states follow the model from the measured state through the shifted controls.
    controller, x0 = _controller("rollout")
    x = x0.copy()
    x[4] += 0.05  # the pendulum tilted 3 deg more than predicted
    x[10] -= 0.5
    us = controller._us[1:] + [controller._us[-1]]
    controller.problem.x0 = x
    xs = controller.problem.rollout(us)
    model, data = controller.problem.runningModels[0], controller.problem.runningDatas[0]
    model.calc(data, xs[0], us[0])
    assert np.allclose(xs[0], x) and np.allclose(data.xnext, xs[1])
    controller._solve(x, 0, 1, True)
    assert controller.solver.isFeasible  # one iteration from a feasible start stays feasible
    shifted, _ = _controller("shift")
    shifted._solve(x, 0, 1, True)
    assert not shifted.solver.isFeasible  # one iteration closes part of the gap only


class _DivergingProblem:
    """A problem whose rollout diverges; everything else is the real one's."""

    def __init__(self, problem):
        object.__setattr__(self, "_problem", problem)

    def rollout(self, us):
        xs = self._problem.rollout(us)
        xs[-1] = np.full_like(xs[-1], np.inf)
        return xs

    def __getattr__(self, name):
        return getattr(self._problem, name)

    def __setattr__(self, name, value):
        setattr(self._problem, name, value)


def test_a_diverging_rollout_falls_back_to_the_shift():
    controller, x0 = _controller("rollout")
    reference, _ = _controller("shift")
    controller.problem = _DivergingProblem(controller.problem)
    x = x0.copy()
    x[4] += 0.05
    controller._solve(x, 0, 3, True)
    reference._solve(x, 0, 3, True)
    assert np.isfinite(controller._u0).all()
    assert np.array_equal(controller._u0, reference._u0)  # the same solve as the shift's


def test_rollout_balances_a_far_setpoint_the_shift_drops():
    # Standard configuration, H 10 f 4 (13 iterations), 15 cm along -y: the one run of
    # experiment 1's MPC grid where the shifted start fell and the baseline balanced. After
    # the step the plant leaves the prediction by metres per second; the shifted start's gap
    # takes the solves' iterations and they return controls of infeasible trajectories.
    # (Over the whole grid the rollout falls more often: it is not the default.)
    task = SetpointTask("y", 0.15, -1)
    # (With the gains applied between solves, as plain MPC did on setpoints then.)
    configs = {w: RunConfig(configuration="standard", controller="mpc", duration=0.5,
                            mpc=MpcSettings(horizon=10, factor=4, warm_start=w,
                                            feedback=True))
               for w in WARM_STARTS}  # fmt: skip
    shifted, rolled = run(task, configs["shift"]), run(task, configs["rollout"])
    assert shifted.fell and not rolled.fell
