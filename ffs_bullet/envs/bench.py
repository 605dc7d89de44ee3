"""Speed of the environment: steps per second of environments in worker processes."""

from __future__ import annotations

import time

import gymnasium

from . import ENV_ID


def env_steps_per_second(world: str, workers: int, steps: int, seed: int = 0) -> float:
    """Environment steps per second (summed over the workers) of ``workers`` environments in
    ``world``, each in its own process (Gymnasium's async vector environment), taking seeded
    random actions for about ``steps`` steps in all; processes start and reset outside the timing."""
    envs = gymnasium.make_vec(ENV_ID, num_envs=workers, vectorization_mode="async", world=world)
    try:
        envs.reset(seed=seed)
        envs.action_space.seed(seed)
        envs.step(envs.action_space.sample())
        rounds = max(1, steps // workers)
        t0 = time.perf_counter()
        for _ in range(rounds):
            envs.step(envs.action_space.sample())
        return rounds * workers / (time.perf_counter() - t0)
    finally:
        envs.close()
