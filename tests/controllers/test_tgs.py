import math

import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.observation import LaserScan, Observation

CELL = 0.488


def ring(x, y, radius):
    """A scan whose every beam hits at ``radius`` (m): every heading is closed."""
    angles = np.radians(np.arange(360.0))
    return LaserScan(origin=(x, y, 0.0), angles=angles, ranges=np.full(360, radius), hit=np.ones(360, bool),
                     max_range=10.0)


def obs(x, y, z, yaw=0.0, scan=None):
    return Observation(time=0.0, step=0, pose=(x, y, yaw), scan=scan, rss=np.array([z], float))


def fresh(seed=0, **params):
    c = make_controller("tgs", params)
    c.reset(TaskInfo(), np.random.default_rng(seed))
    return c


def test_follows_the_gradient_into_new_places():
    c = fresh()
    d0 = c.decide(obs(0.25, 0.25, -50.0, yaw=0.0))
    assert d0.mode == "explore" and d0.heading == pytest.approx(0.0)  # no gradient yet: keep the yaw
    d1 = c.decide(obs(0.25 + CELL, 0.25, -48.0))
    assert d1.mode == "explore" and d1.heading == pytest.approx(0.0)  # uphill along +x, new place


def test_prefers_an_unvisited_place_to_going_back_downhill_or_uphill_into_visited_ones():
    for seed in range(10):
        c = fresh(seed)
        c.decide(obs(0.25, 0.25, -48.0, yaw=0.0))
        d = c.decide(obs(0.25 + CELL, 0.25, -50.0))  # RSS fell: the gradient points back into the start place
        assert d.mode == "explore"
        assert abs(abs(d.heading) - 3 * math.pi / 4) < 1e-9  # the nearest turn from the gradient to a new place
        target = np.array([0.25 + CELL, 0.25]) + CELL * np.array([math.cos(d.heading), math.sin(d.heading)])
        assert c.place(target) not in c.places


def test_a_dead_end_backtracks_along_the_thread_to_the_best_place_with_a_way_out():
    c = fresh()
    path = [(0.25 + i * CELL, 0.25) for i in range(3)]
    for i, (x, y) in enumerate(path):
        d = c.decide(obs(x, y, -50.0 + i))
    assert d.mode == "explore" and c.frontier == {c.place(p) for p in path}
    # Walled in at the far end: no way out, so it heads for the best frontier place, the previous one.
    d = c.decide(obs(*path[2], -48.0, scan=ring(*path[2], 0.4)))
    assert d.mode == "backtrack"
    assert d.target == pytest.approx(path[1]) and d.heading == pytest.approx(math.pi)
    assert d.step_length == pytest.approx(CELL)
    d = c.decide(obs(*path[1], -49.0, scan=ring(*path[1], 0.4)))
    assert d.mode == "backtrack" and d.target == pytest.approx(path[0])
    d = c.decide(obs(*path[0], -50.0, scan=ring(*path[0], 0.4)))
    assert d.mode == "restart" and set(c.places) == {c.place(path[0])}


def test_goes_back_along_the_thread_when_a_place_it_left_is_clearly_better():
    c = fresh(switch_db=3.0)
    zs = [-40.0, -42.0, -47.0]  # the third place is 7 dB below the first, which still has ways out
    path = [(0.25 + i * CELL, 0.25) for i in range(3)]
    decisions = [c.decide(obs(x, y, z)) for (x, y), z in zip(path, zs)]
    assert [d.mode for d in decisions] == ["explore", "explore", "backtrack"]
    assert decisions[2].target == pytest.approx(path[1])  # the thread leads back through the place in between
    patient = fresh(switch_db=30.0)
    assert [patient.decide(obs(x, y, z)).mode for (x, y), z in zip(path, zs)] == ["explore"] * 3


def test_open_headings_are_taken_from_the_laser():
    c = fresh()
    x, y = 0.25, 0.25
    # A wall 0.5 m ahead along +x: one step plus the robot's radius does not fit, so +x is closed.
    ys = np.linspace(-2, 2, 81)
    angles = np.arctan2(ys - 0.0, 0.5)
    scan = LaserScan(origin=(x, y, 0.0), angles=angles, ranges=np.hypot(0.5, ys), hit=np.ones(81, bool),
                     max_range=10.0)
    d = c.decide(obs(x, y, -50.0, yaw=0.0, scan=scan))
    assert d.mode == "explore" and abs(d.heading) >= math.pi / 2 - 1e-9


def test_a_place_read_twice_keeps_the_power_mean_of_its_visits():
    c = fresh()
    c.decide(obs(0.10, 0.10, -40.0, scan=ring(0.10, 0.10, 3.0)))
    c.decide(obs(0.30, 0.20, -60.0, scan=ring(0.30, 0.20, 3.0)))  # the same place, CELL on a side
    assert len(c.places) == 1
    assert c.places[(0, 0)].rss == pytest.approx(10 * math.log10((1e-4 + 1e-6) / 2))
