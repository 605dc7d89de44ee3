"""The belief searcher's lookahead: clusters of belief, the expected path of a search tour over
them, and the cover tour of a concentrated belief, against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from ffs_bullet.controllers.bayes.grid import Window
from ffs_bullet.controllers.bayes.planner import capture_mass, fields_from
from ffs_bullet.controllers.bayes.tour import clusters, cover_tour, expected_tour, mass_cells


def test_the_tour_takes_the_near_cluster_first_unless_the_far_one_holds_much_more():
    # the robot's candidates 4 m and 6 m from a near cluster, 26 m and 24 m from a far one 30 m on
    start = np.array([[4.0, 26.0], [6.0, 24.0]])
    between = np.array([[0.0, 30.0], [30.0, 0.0]])
    # equal mass: both go near first; 0.5 * 4 + 0.5 * 34 = 19 and 0.5 * 6 + 0.5 * 36 = 21
    assert expected_tour(start, between, np.array([0.5, 0.5])) == pytest.approx([19.0, 21.0])
    # 0.9 far: from the second, 0.9 / 24 > 0.1 / 6, far first: 0.9 * 24 + 0.1 * 54 = 27;
    # from the first, 0.1 / 4 < 0.9 / 26, far first as well: 0.9 * 26 + 0.1 * 56 = 29
    assert expected_tour(start, between, np.array([0.1, 0.9])) == pytest.approx([29.0, 27.0])
    # a cluster out of reach is left out, and the mass renormalised over the rest
    blocked = expected_tour(np.array([[4.0, np.inf]]), between, np.array([0.5, 0.5]))
    assert blocked == pytest.approx([4.0])


def test_in_a_corridor_with_belief_at_both_ends_the_near_end_goes_first():
    """A corridor of 31 cells of 1 m; the robot at x = 10.5 m, belief at x = 4.5-6.5 m (near) and
    28.5-30.5 m (far). The candidates one cell either side are weighed by the expected remaining
    path: 1 + 0.5 * 4 + 0.5 * 28 = 17 to the west, 1 + 0.5 * 6 + 0.5 * 30 = 19 to the east;
    with 0.8 of the mass far, the east wins, 1 + 0.8 * 18 + 0.2 * 42 = 23.8 against
    1 + 0.2 * 4 + 0.8 * 28 = 24.2."""
    w = Window(1.0, 0, 0, 31, 1)
    passable = np.ones(w.count, dtype=bool)
    cost = np.ones(w.count)
    candidates, dist = np.array([9, 11]), np.array([1.0, 1.0])
    for near, want in ((0.5, [17.0, 19.0]), (0.2, [24.2, 23.8])):
        belief = np.zeros(w.count)
        belief[[4, 5, 6]] = near / 3
        belief[[28, 29, 30]] = (1 - near) / 3
        cells, mass = clusters(w, belief, passable, 1.0, 4)
        assert cells.tolist() == ([5, 29] if near >= 0.5 else [29, 5])
        assert mass.sum() == pytest.approx(1.0)
        fields = fields_from(w, passable, cost, cells)
        remaining = dist + expected_tour(fields[:, candidates].T, fields[:, cells], mass)
        assert remaining == pytest.approx(want)


def test_clusters_stop_below_the_floor_and_stay_on_eligible_cells():
    w = Window(1.0, 0, 0, 10, 1)
    belief = np.zeros(w.count)
    belief[2], belief[6], belief[9] = 0.6, 0.395, 0.005
    eligible = np.ones(w.count, dtype=bool)
    eligible[2] = False  # the best cell itself cannot be reached: its neighbour holds the cluster
    cells, mass = clusters(w, belief, eligible, 1.0, 5, floor=0.01)
    # the first of the cells whose disc of 1 m holds the most (1 and 3 tie on 0.6; 5-7 on 0.395);
    # what is left at x = 9.5 m is below the floor
    assert cells.tolist() == [1, 5] and mass == pytest.approx([0.6, 0.395])


def test_mass_cells_hold_the_share_with_the_fewest_cells():
    belief = np.array([0.1, 0.5, 0.05, 0.3, 0.05])
    assert mass_cells(belief, 0.75).tolist() == [1, 3]
    assert mass_cells(belief, 0.85).tolist() == [1, 3, 0]


def test_the_cover_tour_passes_within_the_radius_of_every_point():
    # points 0.5 m apart on a line, the robot to their left: stops at 0, 1.0 and 2.0 m
    points = np.column_stack([np.arange(5) * 0.5, np.zeros(5)])
    stops = cover_tour(points, points[:, 0] + 1.0, 0.6096)
    assert stops.tolist() == [0, 2, 4]
    # a 3 x 3 block of 0.4 m cells: every cell within the success radius of a stop
    block = np.array([(i * 0.4, j * 0.4) for i in range(3) for j in range(3)])
    stops = cover_tour(block, np.hypot(*(block - [2.0, 0.4]).T), 0.6096)
    assert stops[0] == 7  # the nearest cell to the robot at (2.0, 0.4): (0.8, 0.4)
    gaps = np.hypot(*(block[:, None, :] - block[stops][None, :, :]).transpose(2, 0, 1))
    assert (gaps.min(axis=1) <= 0.6096).all()


def test_clusters_match_recomputing_the_disc_mass_after_each_cut():
    """The disc mass updated where a disc was cut out equals it computed again from scratch
    (a brute-force reference), discs at the window's edges included."""
    w = Window(0.4, 3, -2, 23, 17)
    belief = np.random.default_rng(4).random(w.count) ** 6
    belief /= belief.sum()
    cells, mass = clusters(w, belief, np.ones(w.count, dtype=bool), 1.3, 9, floor=0.0)
    p, want = belief.copy(), []
    for _ in range(9):
        disc_mass = capture_mass(w, p, 1.3)
        k = int(np.argmax(disc_mass))
        want.append((k, disc_mass[k]))
        p[np.hypot(*(w.centres - w.centres[k]).T) <= 1.3] = 0.0
    assert cells.tolist() == [k for k, _ in want] and mass == pytest.approx([m for _, m in want])
