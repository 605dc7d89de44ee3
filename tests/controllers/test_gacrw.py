import math

import numpy as np
import pytest
from helpers import truncated_variance

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.motion.kinematics import wrap_angle
from ffs_bullet.observation import Observation


def obs(x, y, z, yaw=0.0, step=0):
    return Observation(time=0.0, step=step, pose=(x, y, yaw), scan=None, rss=np.atleast_1d(np.asarray(z, float)))


def fresh(seed=0, **params):
    c = make_controller("gacrw", params)
    c.reset(TaskInfo(), np.random.default_rng(seed))
    return c


def test_follows_the_gradient_while_it_agrees_with_the_previous_motion():
    c = fresh()
    c.decide(obs(0.0, 0.0, -50.0))
    c.decide(obs(0.5, 0.0, -49.0))
    d = c.decide(obs(0.5, 0.5, -47.0))
    # eq. 7 at (0.5, 0.5): 2 (0, 0.5) / 0.25 = (0, 4) from (0.5, 0), plus 3 (0.5, 0.5) / 0.5 = (3, 3) from (0, 0)
    assert d.mode == "gradient"
    assert d.heading == pytest.approx(math.atan2(7.0, 3.0))
    assert d.info["gradient"] == pytest.approx([3.0, 7.0])
    assert d.step_length == pytest.approx(0.488)


def test_turns_by_the_truncated_gaussian_when_the_gradient_opposes_the_motion():
    sigma = 0.8
    turns = []
    for seed in range(1500):
        c = fresh(seed, sigma=sigma)
        c.decide(obs(0.0, 0.0, -50.0, yaw=0.3))
        d = c.decide(obs(0.5, 0.0, -52.0))  # moved +x, RSS fell: the gradient points back
        assert d.mode == "random-turn"
        turns.append(wrap_angle(d.heading))
    turns = np.array(turns)
    assert abs(turns.mean()) < 0.06
    assert turns.std() == pytest.approx(math.sqrt(truncated_variance(sigma)), rel=0.06)


def test_first_step_and_dropped_readings_turn_from_the_heading_or_yaw():
    c = fresh(sigma=0.1)
    d = c.decide(obs(1.0, 1.0, -50.0, yaw=2.0))
    assert d.mode == "random-turn" and abs(wrap_angle(d.heading - 2.0)) < 0.5
    d2 = c.decide(obs(1.0, 1.0, [np.nan, np.nan], yaw=0.0))  # did not move, no reading
    assert d2.mode == "random-turn" and abs(wrap_angle(d2.heading - d.heading)) < 0.5


def test_parameters_are_validated_and_declared_for_the_tuner():
    from ffs_bullet.controllers.params import spec
    from ffs_bullet.errors import InputError

    meta = spec(make_controller("gacrw").Params)
    assert meta["sigma"]["default"] == pytest.approx(math.pi / 2)
    assert meta["sigma"]["low"] < math.pi / 2 < meta["sigma"]["high"]
    with pytest.raises(InputError, match="sigma"):
        make_controller("gacrw", {"sigma": -1})
