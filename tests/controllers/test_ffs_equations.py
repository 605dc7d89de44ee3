"""FFS's equations against values computed by hand on small inputs."""

import math

import numpy as np
import pytest

from ffs_bullet.controllers.ffs.equations import (attraction, distance_lower_bound, force_direction, motion_target,
                                                  transfer_weight)
from ffs_bullet.controllers.memory import mean_power, rss_gradient


def test_eq3_distance_lower_bound():
    # P0 = -40 dBm at 1 m, P* = -60 dBm, eps_hat = -0.65: d_hat = sqrt(0.35 * 10^(20/10)) = sqrt(35) m.
    assert distance_lower_bound(-60.0, -40.0, 1.0, -0.65) == pytest.approx(math.sqrt(35.0))
    # with eps_hat = 0 it is the free-space distance: 10 m at 20 dB below P0 (d0 = 2 m -> 20 m).
    assert distance_lower_bound(-60.0, -40.0, 2.0, 0.0) == pytest.approx(20.0)
    assert distance_lower_bound(float("nan"), -40.0, 1.0, -0.65) == 0.0


def test_eq4_mean_power_within_eta1():
    xs = np.array([[0.0, 0.0], [0.5, 0.0], [2.0, 0.0]])
    zs = np.array([-50.0, -54.0, -70.0])
    # powers 1e-5 mW and 10^-5.4 mW average to 6.99e-6 mW: -51.56 dBm (a dBm average would say -52)
    assert mean_power(np.array([0.1, 0.0]), xs, zs, 1.0) == pytest.approx(10 * math.log10((1e-5 + 10 ** -5.4) / 2))
    assert math.isnan(mean_power(np.array([9.0, 9.0]), xs, zs, 1.0))


def test_eq7_gradient():
    xs = np.array([[0.5, 0.0], [0.0, -0.5], [3.0, 0.0]])
    zs = np.array([-54.0, -52.0, -40.0])
    # (4)(-0.5, 0)/0.25 + (2)(0, 0.5)/0.25 = (-8, 4); the point 3 m away is beyond eta2.
    assert rss_gradient(np.zeros(2), -50.0, xs, zs, 1.0) == pytest.approx([-8.0, 4.0])


def test_eq9_transfer_weight():
    u = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    assert transfer_weight(np.array([1.0, 0.0]), u, 0.5) == pytest.approx([1.0, math.sqrt(0.5), 0.5])
    assert transfer_weight(np.zeros(2), u, 0.25) == pytest.approx([0.5, 0.5, 0.5])


def test_eqs8_10_attraction():
    origin = np.zeros(2)
    one = attraction(np.array([[2.0, 0.0]]), 0.04, origin, np.array([1.0, 0.0]), 10.0, 0.5, 0.2)
    assert one == pytest.approx([0.1, 0.0])  # 1 * 10 * 0.04 / 2^2
    two = attraction(np.array([[0.0, 2.0], [0.0, -2.0]]), 0.04, origin, np.array([0.0, 1.0]), 10.0, 0.5, 0.2)
    assert two == pytest.approx([0.0, 0.1 - 0.05])  # up-gradient cell weighs 1, down-gradient 0.5
    near = attraction(np.array([[0.01, 0.0]]), np.array([1.0]), origin, np.zeros(2), 1.0, 1.0, 0.5)
    assert near == pytest.approx([4.0, 0.0])  # r bounded below by 0.5 m


def test_eq14_force_direction():
    assert force_direction(np.array([3.0, 0.0]), np.array([0.0, 4.0])) == pytest.approx([0.6, 0.8])
    assert force_direction(np.array([1.0, 0.0]), np.array([-1.0, 0.0])) == pytest.approx([0.0, 0.0])


def test_eq15_motion_target():
    g = np.array([1.0, 0.0])
    cells = np.array([[1.0, 0.0], [0.0, 0.5], [-0.2, 0.0]])
    # scores: 1/1 = 1; 0.1^0.5 / 0.5 = 0.632; 0.1 / 0.2 = 0.5
    assert motion_target(cells, np.zeros(2), g, 0.1, 0.1) == 0
    cells = np.array([[1.0, 0.0], [0.0, 0.2]])
    assert motion_target(cells, np.zeros(2), g, 0.1, 0.1) == 1  # 0.316 / 0.2 = 1.58 > 1
    assert motion_target(np.array([[0.05, 0.0]]), np.zeros(2), g, 0.1, 0.1) == -1  # own cell is no target


def test_motion_target_distance_floor():
    g = np.array([1.0, 0.0])
    cells = np.array([[0.5, 0.0], [0.0, 3.0]])
    assert motion_target(cells, np.zeros(2), g, 0.1, 0.1) == 0  # nearest wins without a floor
    # below a 5 m floor both count as 5 m away: the direction along G decides, and both favour +x
    assert motion_target(cells, np.zeros(2), g, 0.1, 0.1, floor=5.0) == 0
    assert motion_target(cells, np.zeros(2), np.array([0.0, 1.0]), 0.1, 0.1, floor=5.0) == 1
