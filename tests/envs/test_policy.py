"""Controllers as policies of the environment drive what ``ffs-bullet run`` drives, bit for bit."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import ffs_bullet.envs  # noqa: E402, F401
from ffs_bullet.envs import ENV_ID, RadioSearchEnv, controller_policy  # noqa: E402
from ffs_bullet.errors import InputError  # noqa: E402
from ffs_bullet.experiments.recording import TICK_FIELDS, TrajectoryLog  # noqa: E402
from ffs_bullet.experiments.trial import Budget, TrialSettings, TrialSpec, run_trial  # noqa: E402

COMPARED = TICK_FIELDS + ("decision_t", "decision_x", "decision_y", "decision_heading", "decision_step")


def run_logged(spec, settings=TrialSettings()):
    log = TrajectoryLog()
    return run_trial(spec, settings, log=log), log.arrays()


def drive(env, policy, obs, info):
    """Step ``env`` with ``policy`` to the end of the episode; the last info."""
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(policy(obs, info))
        done = term or trunc
    return info


def assert_same_trial(env, info, expected, ticks):
    result = info["result"]
    for key in ("success", "reason", "path_length_m", "final_pose", "steps", "start", "initial_distance_m",
                "cost_indicator", "collisions", "sim_time_s"):
        assert result[key] == getattr(expected, key), key
    arrays = env.unwrapped.trajectory()
    for key in COMPARED:
        assert np.array_equal(arrays[key], ticks[key]), key


@pytest.mark.parametrize("controller", ["ffs", "oracle"])
def test_a_controller_made_after_reset_drives_the_trial_of_run_bit_for_bit(controller):
    expected, ticks = run_logged(TrialSpec(world="steinman6", source="B", controller=controller, seed=5))
    env = gym.make(ENV_ID, world="steinman6", source="B")
    obs, info = env.reset(seed=5)
    policy = controller_policy(controller, env)
    info = drive(env, policy, obs, info)
    assert info["result"]["success"] and expected.steps > 20
    assert_same_trial(env, info, expected, ticks)
    env.close()


def test_the_policy_follows_new_episodes_with_their_own_controller_stream():
    """GACRW turns at random from the controller stream: two episodes in a row must each draw
    from their own trial's stream, as two runs with --trial 0 and --trial 1 do."""
    settings = TrialSettings(budget=Budget(travel_factor=1.0, min_travel=6.0))
    env = RadioSearchEnv(world="office", source="A", settings=settings)
    policy = controller_policy("gacrw", env)
    for trial in (0, 1):
        obs, info = env.reset(seed=8) if trial == 0 else env.reset()
        expected, ticks = run_logged(TrialSpec(world="office", source="A", controller="gacrw", seed=8, trial=trial),
                                     settings)
        info = drive(env, policy, obs, info)
        assert expected.steps > 8
        assert_same_trial(env, info, expected, ticks)
    env.close()


def test_a_controller_that_ends_the_trial_ends_the_episode_as_run_ends_it():
    params = {"loop_visits": 2, "loop_radius": 1.0, "loop_window": 6}
    expected, ticks = run_logged(TrialSpec(world="steinman6", source="A", controller="ffs", seed=2,
                                           params=tuple(sorted(params.items()))))
    assert expected.reason == "looping"
    env = RadioSearchEnv(world="steinman6", source="A")
    obs, info = env.reset(seed=2)
    info = drive(env, controller_policy("ffs", env, params), obs, info)
    assert_same_trial(env, info, expected, ticks)
    assert info["result"]["info"]["looping_at"] == expected.info["looping_at"]
    env.close()


def test_the_policy_refuses_a_step_longer_than_the_environment_allows():
    env = RadioSearchEnv(world="corridor", source="A", max_step_length=0.3)
    obs, info = env.reset(seed=0)
    policy = controller_policy("chemotaxis", env)
    with pytest.raises(InputError, match=r"max_step_length: controller 'chemotaxis' asks for a 0.488 m step"):
        policy(obs, info)
    env.close()


def test_the_policy_needs_an_episode_and_a_radio_search_environment():
    env = RadioSearchEnv(world="corridor")
    policy = controller_policy("ffs", env)
    with pytest.raises(RuntimeError, match="reset"):
        policy(None, {})
    with pytest.raises(InputError, match="expected a RadioSearchEnv"):
        controller_policy("ffs", gym.make("CartPole-v1"))
    with pytest.raises(InputError, match="unknown controller 'fss'"):
        controller_policy("fss", env)
    env.close()
