"""What a searcher remembers: readings averaged as powers, eq. 7 where the robot is."""

import math

import numpy as np
import pytest

from ffs_bullet.controllers.memory import RssMemory
from ffs_bullet.observation import Observation, mean_dbm


def obs(x, y, rss, trail=((), ())):
    positions, readings = trail
    return Observation(time=0.0, step=0, pose=(x, y, 0.0), scan=None, rss=np.asarray(rss, float),
                       trail_positions=np.asarray(positions, float).reshape(-1, 2),
                       trail_rss=np.asarray(readings, float).reshape(len(positions), -1) if len(positions)
                       else np.empty((0, 0)))


def test_mean_dbm_averages_powers_and_skips_dropouts():
    # 1e-4 mW and 1e-6 mW: the mean power 5.05e-5 mW is -42.97 dBm (a dB mean would say -50)
    assert mean_dbm([-40.0, -60.0]) == pytest.approx(10 * math.log10((1e-4 + 1e-6) / 2))
    assert mean_dbm([-40.0, np.nan, -60.0, np.inf]) == pytest.approx(10 * math.log10((1e-4 + 1e-6) / 2))
    assert mean_dbm([-73.0] * 10) == -73.0
    assert math.isnan(mean_dbm([np.nan, np.nan])) and math.isnan(mean_dbm([]))
    assert mean_dbm([-200.0, -201.0]) == pytest.approx(-200.0 + 10 * math.log10((1 + 10 ** -0.1) / 2))


def test_memory_keeps_the_power_mean_of_each_position_and_of_its_trail():
    m = RssMemory(capacity=1)  # grows as needed
    z = m.observe(obs(1.0, 0.0, [-40.0, -60.0, np.nan], trail=([[0.0, 0.0]], [[-50.0, -50.0, -50.0]])))
    assert z == pytest.approx(10 * math.log10((1e-4 + 1e-6) / 2))
    assert m.positions.tolist() == [[0.0, 0.0], [1.0, 0.0]] and m.readings[0] == -50.0
    assert m.observe(obs(2.0, 0.0, [np.nan, np.nan])) is None and m.count == 2  # nothing to remember


def test_gradient_is_eq7_at_the_robot_and_zero_when_its_readings_dropped_out():
    m = RssMemory()
    m.observe(obs(0.5, 0.0, [-54.0]))
    m.observe(obs(0.0, -0.5, [-52.0]))
    m.observe(obs(3.0, 0.0, [-40.0]))
    m.observe(obs(0.0, 0.0, [-50.0]))
    # at (0, 0): (4)(-0.5, 0)/0.25 + (2)(0, 0.5)/0.25 = (-8, 4); the point 3 m away is beyond eta2
    assert m.gradient(1.0) == pytest.approx([-8.0, 4.0])
    assert m.gradient(1.0, among=np.array([0])) == pytest.approx([-8.0, 0.0])
    # the robot moves on to (0.2, 0) and reads nothing: no gradient there, not the one at (0, 0)
    m.observe(obs(0.2, 0.0, [np.nan]))
    assert m.gradient(1.0).tolist() == [0.0, 0.0]
    assert RssMemory().gradient(1.0).tolist() == [0.0, 0.0]
