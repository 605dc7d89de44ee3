"""The belief searcher's planner: geodesic distances on the grid, capture mass, and the
information a reading at a place is expected to bring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffs_bullet.controllers.bayes.grid import Window
from ffs_bullet.controllers.bayes.likelihood import Evidence, LinkModel, Sight
from ffs_bullet.controllers.bayes.planner import capture_mass, distance_field, entropy, information, path_to


def test_distances_go_around_a_wall_through_its_gap():
    w = Window(1.0, 0, 0, 9, 9)
    passable = np.ones(w.count, dtype=bool).reshape(9, 9)
    passable[4, :] = False  # a wall along i = 4 ...
    passable[4, 7] = True  # ... with a gap at j = 7
    passable = passable.ravel()
    start = int(w.flat(np.array([2]), np.array([1]))[0])
    dist, pred = distance_field(w, passable, np.ones(w.count), np.array([start]), np.array([0.0]))
    goal = int(w.flat(np.array([6]), np.array([1]))[0])
    # (2, 1) -> (3, 7) -> (4, 7) -> (5, 7) -> (6, 1): no diagonal cuts the gap's corners, so it is
    # entered and left straight; each side takes one diagonal and five straight moves
    want = 2 * (5 + math.sqrt(2)) + 2.0
    assert dist[goal] == pytest.approx(want, abs=1e-5)
    cells = path_to(pred, goal)
    i, j = cells // 9, cells % 9
    assert cells[0] == start and cells[-1] == goal and (4, 7) in set(zip(i.tolist(), j.tolist()))
    assert (np.maximum(np.abs(np.diff(i)), np.abs(np.diff(j))) == 1).all()  # neighbours all the way
    steps = np.hypot(np.diff(i), np.diff(j))
    assert steps.sum() == pytest.approx(dist[goal], abs=1e-5)
    far = distance_field(w, passable, np.ones(w.count), np.array([start]), np.array([0.0]), limit=3.0)[0]
    assert np.isinf(far[goal]) and far[start] == pytest.approx(1e-6)


def test_capture_mass_counts_the_cells_within_the_radius():
    w = Window(0.5, 0, 0, 5, 5)
    p = np.zeros(w.count)
    p[w.flat(np.array([2]), np.array([2]))] = 1.0
    got = capture_mass(w, p, 0.6).reshape(5, 5)
    near = np.hypot(*np.meshgrid(np.arange(5) - 2, np.arange(5) - 2, indexing="ij")) * 0.5 <= 0.6
    assert np.array_equal(got > 0.5, near) and got.sum() == pytest.approx(near.sum())
    assert entropy(np.full(8, 1 / 8)) == pytest.approx(math.log(8))


def test_information_is_highest_where_the_reading_tells_the_hypotheses_apart():
    """Two equally likely cells 10 m apart on a line: a reading midway says nothing about which
    holds the source (both predict the same), a reading next to one of them tells them apart."""
    model = LinkModel(p0_dbm=-40.0, d0=1.0, exponents=(2.0,), wall_losses=(5.0,), height=0.5,
                      sigma_shadow=3.0, corr_length=2.0, sigma_fading=2.0, dof=30.0)
    w = Window(1.0, 0, 0, 11, 1)
    ev = Evidence(model)
    ev.window = w
    cells = np.array([0, 10])
    joint = np.array([[0.5, 0.5]])
    sight = Sight(lines=np.empty((0, 4)), seen=np.ones(w.count, dtype=bool))
    targets = np.array([[5.5, 0.5], [1.5, 0.5]])
    mi = information(ev, joint, cells, targets, sight, np.array([1.0, 1.0]))
    assert mi[0] == pytest.approx(0.0, abs=1e-3)
    assert 0.5 < mi[1] <= math.log(2) + 1e-6
    one = information(ev, np.array([[1.0]]), cells[:1], targets, sight, np.array([1.0, 1.0]))
    assert one == pytest.approx([0.0, 0.0], abs=1e-3)  # nothing to learn about a known source


def test_each_target_is_conditioned_on_its_own_nearest_observation():
    """Targets near different earlier observations get the information each would get alone
    (its own parent's error, not another's), and the conditioning changes what a reading teaches."""
    model = LinkModel(p0_dbm=-40.0, d0=1.0, exponents=(2.0, 3.0), wall_losses=(5.0, 5.0), height=0.5,
                      sigma_shadow=4.0, corr_length=3.0, sigma_fading=2.0, dof=4.0)
    w = Window(0.5, 0, 0, 40, 10)
    lines = np.array([[8.0, 0.0, 8.0, 3.0]])
    sight = Sight(lines=lines, seen=w.centres[:, 0] < 12.0)
    ev = Evidence(model)
    for x, z in ((2.0, -55.0), (10.0, -63.0), (16.0, -58.0)):
        ev.add(np.array([x, 2.0]), z, 1.0, w, sight)
    cells = np.array([25, 150, 230, 300, 380])
    rng = np.random.default_rng(5)
    joint = rng.random((2, len(cells)))
    joint /= joint.sum()
    targets = np.array([[2.5, 2.5], [10.5, 1.5], [15.0, 2.0], [3.0, 1.0]])  # parents 0, 1, 2, 0
    var_own = np.array([1.0, 2.0, 1.5, 0.5])
    together = information(ev, joint, cells, targets, sight, var_own)
    alone = [information(ev, joint, cells, targets[i:i + 1], sight, var_own[i:i + 1])[0] for i in range(4)]
    assert together == pytest.approx(alone, rel=1e-12, abs=1e-12)
    fresh = Evidence(model)
    fresh.window = w
    unconditioned = information(fresh, joint, cells, targets, sight, var_own)
    assert not np.allclose(together, unconditioned, rtol=1e-3, atol=0)
