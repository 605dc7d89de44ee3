"""The Gymnasium environment: its contract, its determinism, its errors and its resources."""

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import pybullet  # noqa: E402

import ffs_bullet.envs  # noqa: E402, F401  (registers the environment)
from ffs_bullet.envs import ENV_ID, RadioSearchEnv  # noqa: E402
from ffs_bullet.errors import InputError  # noqa: E402
from ffs_bullet.experiments.trial import Budget, TrialSettings  # noqa: E402


def episode(env, seed, actions=None, options=None, action=None):
    """Run an episode with ``action`` or the seeded action sampler; the observations, rewards,
    last info and (terminated, truncated)."""
    obs, info = env.reset(seed=seed, options=options)
    env.action_space.seed(seed)
    observations, rewards = [obs], []
    for _ in range(actions or 10**6):
        obs, reward, term, trunc, info = env.step(env.action_space.sample() if action is None else action)
        observations.append(obs)
        rewards.append(reward)
        if term or trunc:
            break
    return observations, rewards, info, (term, trunc)


def test_the_environment_passes_gymnasiums_checker():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID, world="corridor", source="B", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.close()


def test_the_same_seed_gives_the_same_episode_and_another_seed_another():
    a, b = RadioSearchEnv(world="corridor"), RadioSearchEnv(world="corridor")
    oa, ra, _, _ = episode(a, 11, actions=6)
    ob, rb, _, _ = episode(b, 11, actions=6)
    oc, _, _, _ = episode(b, 12, actions=6)
    assert ra == rb and len(oa) == len(ob) == 7
    for x, y in zip(oa, ob):
        for key in x:
            assert np.array_equal(x[key], y[key]), key
    assert not np.array_equal(oa[0]["pose"], oc[0]["pose"])
    assert sum(ra) < 0 and any(o["driven"][0] > 0.1 for o in oa)
    a.close()
    b.close()


def test_a_reset_without_seed_starts_the_next_trial_of_the_seed():
    from ffs_bullet.experiments.starts import choose_start, trial_streams
    from ffs_bullet.experiments.trial import TrialSpec
    from ffs_bullet.world import load_world

    env = RadioSearchEnv(world="corridor", source="A")
    _, first = env.reset(seed=4)
    _, second = env.reset()
    plan = load_world("corridor")
    for trial, info in enumerate((first, second)):
        spec = TrialSpec(world="corridor", source="A", seed=4, trial=trial)
        expected = choose_start(plan, plan.source("A"), spec, trial_streams(4, trial, "A")["start"])
        assert info["trial"] == trial and info["start"] == list(expected)
    env.close()


def test_the_return_is_the_success_bonus_less_the_cost_indicator():
    env = RadioSearchEnv(world="corridor", source="A", success_bonus=7.0)
    _, rewards, info, (term, trunc) = episode(env, 2, options={"start": [21.0, 1.0]}, action=[0.0, 0.976])
    result = info["result"]
    assert term and not trunc and result["success"] and result["cost_indicator"] > 1.0
    assert sum(rewards) == pytest.approx(7.0 - result["cost_indicator"], abs=1e-9)
    tight = RadioSearchEnv(world="corridor", source="A", settings=TrialSettings(budget=Budget(min_travel=3.0,
                                                                                             travel_factor=0.1)))
    _, rewards, info, (term, trunc) = episode(tight, 2, options={"start": [3.0, 1.0]})
    result = info["result"]
    assert trunc and not term and result["reason"] == "travel_budget"
    assert sum(rewards) == pytest.approx(-result["cost_indicator"], abs=1e-9)
    assert result["cost_indicator"] > 0.1
    env.close()
    tight.close()


def test_the_last_info_holds_the_result_with_the_keys_of_run_json():
    from ffs_bullet.experiments.trial import TrialResult

    env = RadioSearchEnv(world="corridor", source="A", settings=TrialSettings(budget=Budget(min_travel=2.0,
                                                                                           travel_factor=0.1)))
    _, _, info, _ = episode(env, 1)
    keys = {"success", "reason", "path_length_m", "initial_distance_m", "final_distance_m", "cost_indicator",
            "sim_time_s", "wall_time_s", "steps", "collisions", "final_pose", "trajectory_file"}
    assert keys <= set(info["result"]) == set(TrialResult.__dataclass_fields__)
    assert info["result"]["controller"] == "agent" and info["decisions"] == info["result"]["steps"]
    env.close()


def test_the_observation_is_what_the_robot_sensed():
    env = RadioSearchEnv(world="steinman6", source="B")
    obs, _ = env.reset(seed=3)
    obs, *_ = env.step(np.array([0.3, 0.488]))
    sensed = env.session.observation
    assert env.observation_space.contains(obs)
    assert np.array_equal(obs["laser"], sensed.scan.ranges.astype(np.float32)) and obs["laser"].shape == (360,)
    finite = sensed.rss[np.isfinite(sensed.rss)]
    assert obs["rss_count"][0] == len(finite) == 10
    assert obs["rss_mean"][0] == pytest.approx(np.mean(finite), abs=1e-4)
    k = len(sensed.trail_positions)
    assert obs["trail_count"][0] == k and k >= 1
    assert np.allclose(obs["trail"][:k, :2], sensed.trail_positions, atol=1e-5)
    assert np.allclose(obs["trail"][:k, 2], np.nanmean(sensed.trail_rss, axis=1), atol=1e-4)
    assert (obs["trail"][k:] == 0).all()
    assert np.allclose(obs["pose"], sensed.pose, atol=1e-5)
    n = len(env.trajectory()["x"])
    obs, *_ = env.step(np.array([-2.0, 0.3]))
    ticks = env.trajectory()
    path = np.hypot(np.diff(ticks["x"][n - 1:]), np.diff(ticks["y"][n - 1:])).sum()
    assert obs["driven"][0] == pytest.approx(path, abs=1e-6) and 0.2 < path < 0.4
    env.close()


@pytest.mark.parametrize("action, field", [
    ([math.nan, 0.4], r"action\[0\] \(heading\)"),
    ([4.0, 0.4], r"action\[0\] \(heading\)"),
    ([0.0, -0.1], r"action\[1\] \(step_length\)"),
    ([0.0, math.inf], r"action\[1\] \(step_length\)"),
    ([0.0, 2.0], r"action\[1\] \(step_length\): expected a step length in \[0, 0.976\] m"),
    ([0.0, 0.976 + 1e-4], r"action\[1\] \(step_length\)"),
    ([0.0], r"action: expected two numbers"),
    ("left", r"action: expected two numbers"),
])
def test_bad_actions_are_refused_naming_the_field_and_the_episode_goes_on(action, field):
    env = gym.make(ENV_ID, world="corridor", source="A")
    env.reset(seed=0)
    with pytest.raises(InputError, match=field):
        env.step(action)
    obs, reward, term, trunc, _ = env.step(np.array([0.0, 0.3]))
    assert reward < 0 and not (term or trunc) and obs["driven"][0] > 0.2
    env.close()


@pytest.mark.parametrize("options, field", [
    ({"world": "stienman6"}, r"options\['world'\]: unknown world 'stienman6' \(did you mean 'steinman6'\?\)"),
    ({"source": "Z"}, r"options\['source'\]: unknown source 'Z'"),
    ({"start": [0.0, 1.0]}, r"options\['start'\]: start \[0.0, 1.0\] is inside a wall"),
    ({"start": [1.0]}, r"options\['start'\]: expected a pair of numbers"),
    ({"start": [math.nan, 1.0]}, r"options\['start'\]\[0\]: expected a finite number"),
    ({"start": [26.0, 1.2]}, r"options\['start'\]: start \[26.0, 1.2\] is 0.20 m from source 'A'"),
    ({"wrld": "corridor"}, r"options\['wrld'\]: unknown option \(did you mean 'world'\?\)"),
])
def test_bad_options_are_refused_naming_the_field(options, field):
    env = RadioSearchEnv(world="corridor", source="A")
    with pytest.raises(InputError, match=field):
        env.reset(seed=0, options=options)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    env.close()


@pytest.mark.parametrize("kwargs, field", [
    ({"world": "nowhere"}, r"^world: unknown world 'nowhere'"),
    ({"world": []}, r"^world: expected a name or a non-empty list"),
    ({"source": "Q"}, r"source: unknown source 'Q'"),
    ({"max_step_length": 0.0}, r"^max_step_length: expected a value > 0"),
    ({"render_mode": "human"}, r"^render_mode: expected None or 'rgb_array'"),
    ({"map_pixels": 3}, r"^map_pixels: expected a value >= 8"),
])
def test_bad_keywords_are_refused_when_the_environment_is_made(kwargs, field):
    with pytest.raises(InputError, match=field):
        RadioSearchEnv(**{"world": "corridor", **kwargs})
    if "render_mode" not in kwargs:  # make() handles render modes itself
        with pytest.raises(InputError, match=field):
            gym.make(ENV_ID, **{"world": "corridor", **kwargs})


def test_actions_off_a_bound_by_a_rescaling_wrappers_rounding_are_taken_as_the_bound():
    env = RadioSearchEnv(world="corridor", source="A")
    assert env.check_action([math.pi + 1e-12, 0.976 + 1e-12]) == (math.pi, 0.976)  # 1e-4 beyond is refused
    assert env.check_action(np.float32([-math.pi, 0.5]))[0] == -math.pi
    scaled = gym.wrappers.RescaleAction(env, -1.0, 1.0)
    scaled.reset(seed=0)
    scaled.step(np.float32([1.0, 1.0]))  # rescales to 0.9760000000000001 m
    env.close()


def test_an_ended_episode_needs_a_reset_and_the_agent_may_end_one_itself():
    env = RadioSearchEnv(world="corridor", source="A")
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0.0, 0.3]))
    env.reset(seed=1)
    env.step(np.array([0.0, 0.3]))
    env.unwrapped.end_episode("gave_up", {"why": "test"})
    with pytest.raises(RuntimeError, match="no episode"):
        env.end_episode("again")
    obs, reward, term, trunc, info = env.step(np.array([0.0, 0.3]))
    result = info["result"]
    assert term and not trunc and result["reason"] == "gave_up" and result["steps"] == 2
    assert result["info"]["why"] == "test" and not result["success"]
    assert obs["driven"][0] == 0.0
    assert reward == pytest.approx(-result["final_distance_m"] / result["initial_distance_m"])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.array([0.0, 0.3]))
    env.close()


def connected_clients() -> int:
    return sum(pybullet.getConnectionInfo(physicsClientId=i)["isConnected"] for i in range(64))


def test_closing_frees_the_physics_client():
    before = connected_clients()
    env = gym.make(ENV_ID, world="corridor", source="A")
    env.reset(seed=0)
    client = env.unwrapped.session.scene.client._client
    assert pybullet.getConnectionInfo(physicsClientId=client)["isConnected"] == 1
    assert connected_clients() == before + 1
    for seed in (1, 2):
        env.reset(seed=seed)  # a new episode frees the old one's client
    assert connected_clients() == before + 1
    env.close()
    assert connected_clients() == before and env.unwrapped.session is None
    env.close()  # twice is fine


def test_rgb_array_frames_show_the_robot_moving_and_recording_wrappers_collect_them():
    from gymnasium.wrappers import RenderCollection

    env = RenderCollection(gym.make(ENV_ID, world="corridor", source="A", render_mode="rgb_array"))
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.array([0.0, 0.488]))
    frames = env.render()
    assert len(frames) == 4
    first, last = frames[0], frames[-1]
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3 and first.shape[1] == 640
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 5  # walls, free space, robot, source
    assert not np.array_equal(first, last)
    env.close()


def test_the_entry_point_in_the_package_metadata_registers_the_environment():
    from importlib.metadata import entry_points

    (ep,) = [e for e in entry_points(group="gymnasium.envs") if e.name == "ffs_bullet"]
    assert ep.load() is ffs_bullet.envs.register_envs
    del gym.envs.registry[ENV_ID]
    ep.load()()
    assert gym.spec(ENV_ID).entry_point == "ffs_bullet.envs.radio_search:RadioSearchEnv"
