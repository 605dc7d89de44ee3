"""Environments in worker processes: Gymnasium's async vector environment."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import ffs_bullet.envs  # noqa: E402, F401
from ffs_bullet.envs import ENV_ID, RadioSearchEnv  # noqa: E402


def test_async_environments_run_in_processes_and_each_equals_its_own_single_environment():
    envs = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="async", world="corridor", source="A")
    actions = np.array([[0.0, 0.488], [3.0, 0.3]])
    try:
        assert isinstance(envs, gym.vector.AsyncVectorEnv)
        obs, _ = envs.reset(seed=3)  # the second environment gets seed 4
        steps = [envs.step(actions) for _ in range(3)]
    finally:
        envs.close()
    assert obs["laser"].shape == (2, 360) and obs["pose"].shape == (2, 3)
    for i in range(2):
        single = RadioSearchEnv(world="corridor", source="A")
        first, _ = single.reset(seed=3 + i)
        assert np.array_equal(obs["pose"][i], first["pose"])
        for vec_obs, vec_reward, *_ in steps:
            o, r, *_ = single.step(actions[i])
            assert r == vec_reward[i] and np.array_equal(o["laser"], vec_obs["laser"][i])
        single.close()


def test_the_bench_measures_environment_steps_per_second_and_can_skip_them():
    from ffs_bullet.cli.bench import env_steps_per_second
    from ffs_bullet.envs.bench import env_steps_per_second as measure

    rate = measure("corridor", 2, 4)
    assert np.isfinite(rate) and rate > 0
    assert env_steps_per_second("corridor", 0) == {}
