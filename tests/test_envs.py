"""Gymnasium environment: API conformance, MPC parity with pacro run, seeding, termination."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from pacro.control import CircleTask, RunConfig, SetpointTask, run  # noqa: E402
from pacro.envs import ENV_ID, MpcPolicy, WamPendulumEnv, run_episode  # noqa: E402
from pacro.exceptions import ParameterError  # noqa: E402


def test_env_passes_gymnasiums_checker_through_make():
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(ENV_ID, duration=0.1)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=3)
    assert obs.shape == (15,) and env.action_space.shape == (4,)
    assert np.allclose(env.action_space.high, [150, 125, 40, 60])
    assert set(info) >= {"t", "tip", "target", "tilt_deg"}


def test_mpc_policy_through_the_env_matches_pacro_run():
    task = SetpointTask("x", 0.1, -1)
    env = WamPendulumEnv(task, duration=1.0)
    episode = run_episode(env, MpcPolicy(env))
    alone = run(task, RunConfig(duration=1.0)).metrics
    assert not episode.terminated
    assert episode.position_error_m == pytest.approx(alone.position_error_m, rel=0.01)
    assert episode.angle_error_deg == pytest.approx(alone.angle_error_deg, rel=0.01)
    assert episode.tip.shape == (500, 3) and np.all(episode.reward <= 0)


def test_seeded_resets_are_reproducible_and_noise_perturbs():
    env = WamPendulumEnv(init_noise=0.01, duration=0.1)
    a, _ = env.reset(seed=7)
    b, _ = env.reset(seed=7)
    c, _ = env.reset(seed=8)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    quiet = WamPendulumEnv(duration=0.1)
    q0 = quiet.reset(seed=1)[0][:6]
    assert np.array_equal(q0, quiet.q0)


def test_no_torque_falls_and_ends_the_episode_and_the_task_end_truncates():
    env = WamPendulumEnv(CircleTask(), duration=6.0)
    env.reset(seed=0)
    for _ in range(3000):
        _, reward, terminated, truncated, info = env.step(np.zeros(4))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["reason"] in ("pendulum fell",
                                                              "simulation unstable")
    short = WamPendulumEnv(duration=0.02)
    short.reset(seed=0)
    done = [short.step(np.zeros(4))[3] for _ in range(10)]
    assert done == [False] * 9 + [True]  # 10 steps of 2 ms, then truncated


def test_bad_env_arguments_raise_parameter_errors():
    with pytest.raises(ParameterError, match="frame_skip"):
        WamPendulumEnv(frame_skip=0)
    with pytest.raises(ParameterError, match="render_mode"):
        WamPendulumEnv(render_mode="human")
