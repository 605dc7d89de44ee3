"""The belief searcher's grid: windows, what the robot's own map says about each cell, and the
unseen length of paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scipy import ndimage

from ffs_bullet.controllers.bayes.grid import (END_SLACK, Window, dilate, line_cells, map_layers, reachable_from,
                                               unknown_along, unknown_lengths, window_around)
from ffs_bullet.mapping import LineMap, synthetic_scan


def test_window_indexing_and_growth():
    w = window_around((0.0, 0.0, 2.0, 1.0), 0.5, 1.0)
    assert (w.i0, w.j0, w.ni, w.nj) == (-2, -2, 9, 7)
    assert w.covers((-1.0, -1.0, 2.4, 1.9)) and not w.covers((-1.1, 0.0, 1.0, 1.0))
    flat = w.cell_of(np.array([[0.1, 0.1], [-0.9, -0.9], [10.0, 0.0]]))
    assert flat[2] == -1
    assert np.allclose(w.centres[flat[:2]], [[0.25, 0.25], [-0.75, -0.75]])
    bigger = w.union(Window(0.5, 3, -4, 2, 2))
    assert (bigger.i0, bigger.j0, bigger.ni, bigger.nj) == (-2, -4, 9, 9)
    assert np.allclose(bigger.centres[bigger.cell_of(w.centres)], w.centres)


def four_connected(window, blocked, a, b) -> bool:
    """Whether the cells of points a and b are joined by a 4-connected run of free cells."""
    labels, _ = ndimage.label(~blocked.reshape(window.shape))
    la, lb = labels.ravel()[window.cell_of(np.array([a, b]))]
    return bool(la) and la == lb


def test_a_gap_of_two_cells_less_the_end_slack_between_line_ends_stays_open():
    rng = np.random.default_rng(5)
    w = Window(0.4, -20, -20, 40, 40)
    for _ in range(200):
        x, y = rng.uniform(-2.0, 2.0, 2)
        gap = (2 - 2 * END_SLACK) * w.size + rng.uniform(0.001, 0.02)
        wall = np.array([[-10.0, y, x, y], [x + gap, y, 10.0, y]])  # a wall across the window, with a doorway
        if rng.random() < 0.5:
            wall = wall[:, [1, 0, 3, 2]]  # the same along y
        blocked = line_cells(w, wall)
        middle = wall[0, 2:] + 0.5 * (wall[1, :2] - wall[0, 2:])
        normal = np.array([0.0, 0.6]) if wall[0, 1] == wall[0, 3] else np.array([0.6, 0.0])
        assert four_connected(w, blocked, middle - normal, middle + normal)


def test_a_doorway_just_under_two_cells_stays_open_when_its_ends_cross_cell_boundaries():
    # the ends 0.5 mm past the boundaries y = -6.4 and y = -5.6 of 0.4 m cells: drawn at full
    # length, each end marks the cell beyond its boundary, and the 0.799 m gap is shut
    w = Window(0.4, -40, -40, 80, 80)
    wall = np.array([[8.11, 20.0, 8.11, -5.6005], [8.11, -20.0, 8.11, -6.3995]])  # across the window
    assert four_connected(w, line_cells(w, wall), (7.5, -6.0), (8.7, -6.0))
    assert not four_connected(w, line_cells(w, np.array([[8.11, 20.0, 8.11, -20.0]])), (7.5, -6.0), (8.7, -6.0))


def test_lines_meeting_at_corners_and_tees_close_the_way():
    rng = np.random.default_rng(6)
    w = Window(0.4, -20, -20, 40, 40)
    for _ in range(200):
        x, y = rng.uniform(-2.0, 2.0, 2)
        sx, sy = rng.uniform(1.2, 3.0, 2)
        split = x + rng.uniform(0.3, sx - 0.3)
        box = np.array([[x, y, x + sx, y], [x + sx, y, x + sx, y + sy], [x + sx, y + sy, x, y + sy],
                        [x, y + sy, x, y], [split, y, split, y + sy]])  # four corners and two tees
        blocked = line_cells(w, box)
        left, right, outside = [(x + split) / 2, y + sy / 2], [(split + x + sx) / 2, y + sy / 2], [x - 1.0, y - 1.0]
        assert not four_connected(w, blocked, left, outside)
        assert not four_connected(w, blocked, right, outside)
        assert not four_connected(w, blocked, left, right)


def room_map(faces, poses):
    m = LineMap()
    for pose in poses:
        m.update(synthetic_scan(faces, pose))
    return m


# A 4 m x 3 m room with a 1 m doorway in its east wall (y 1..2) onto a corridor that runs north.
ROOM = np.array([[0, 0, 4, 0], [4, 0, 4, 1], [4, 2, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0],
                 [4, 1, 6, 1], [6, 1, 6, 8], [4, 2, 5, 2], [5, 2, 5, 8]], dtype=float)


def test_map_layers_of_a_closed_room():
    closed = np.array([[0, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float)
    m = room_map(closed, [(1.0, 1.5, 0.0), (3.0, 1.5, 0.0)])
    w = window_around(m.detected.bounds, 0.25, 2.0)
    layers = map_layers(w, m, np.array([2.0, 1.5]), clearance=0.22)
    c = w.centres
    # every cell a wall line runs through is blocked; none is known free
    on_wall = (np.abs(c[:, 1]) < 0.1) & (c[:, 0] > 0.3) & (c[:, 0] < 3.7)
    assert layers.blocked[on_wall].all() and not (layers.blocked & layers.known).any()
    # the room is known and reachable, nothing outside it is, and it has no frontier
    inside = (c[:, 0] > 0.3) & (c[:, 0] < 3.7) & (c[:, 1] > 0.3) & (c[:, 1] < 2.7)
    assert layers.known[inside].all() and layers.reachable[inside].all()
    outside = (c[:, 0] < -0.2) | (c[:, 0] > 4.2) | (c[:, 1] < -0.2) | (c[:, 1] > 3.2)
    assert not layers.reachable[outside].any() and not layers.frontier.any()
    # roomy cells keep the clearance from every line: a cell centred 0.125 m from a wall is not roomy
    assert not layers.roomy[w.cell_of(np.array([[2.1, 0.1]]))[0]]
    assert layers.roomy[w.cell_of(np.array([[2.1, 1.6]]))[0]]


def test_a_doorway_onto_unseen_space_is_a_frontier():
    m = room_map(ROOM, [(1.0, 1.5, 0.0), (2.0, 1.5, 0.0), (3.0, 1.5, 0.0)])
    w = window_around(m.detected.bounds, 0.25, 2.0)
    layers = map_layers(w, m, np.array([2.0, 1.5]), clearance=0.22)
    # the corridor beyond the doorway runs on out of sight: unseen cells along it are reachable
    # (and, through the open end, so is the space outside the room), and the frontier is there
    assert layers.reachable[w.cell_of(np.array([[5.5, 7.5], [-1.0, 1.5]]))].all()
    assert not layers.known[w.cell_of(np.array([[5.5, 7.5]]))[0]]
    front = w.centres[layers.frontier]
    assert len(front) and (front[:, 0] > 4.5).all()  # in the corridor, where what the doorway showed ends


def test_reachable_is_four_connected():
    w = Window(1.0, 0, 0, 3, 3)
    open_cells = np.ones(9, dtype=bool)
    open_cells[[1, 3]] = False  # (0, 1) and (1, 0) blocked: (0, 0) touches the rest only at a corner
    got = reachable_from(w, open_cells, np.array([0.5, 0.5]))
    assert got.tolist() == [True] + [False] * 8


def test_unknown_lengths_follow_the_unseen_part_of_each_path():
    w = Window(0.2, 0, 0, 100, 50)  # 20 m x 10 m
    c = w.centres
    seen = c[:, 0] < 8.0  # seen up to x = 8 m
    p = np.array([2.0, 5.0])
    targets = np.array([[6.0, 5.0], [12.0, 5.0], [14.0, 9.0], [30.0, 5.0]])
    rel = targets - p
    got = unknown_lengths(w, seen, p, np.arctan2(rel[:, 1], rel[:, 0]), np.hypot(rel[:, 0], rel[:, 1]))
    want = [0.0, 4.0, 6.0 * math.hypot(12, 4) / 12, 22.0]  # outside the window counts as unseen
    assert got == pytest.approx(want, abs=0.25)
    along = unknown_along(w, seen, np.repeat(p[None], 4, axis=0), targets, 0.2)
    assert along == pytest.approx(want, abs=0.25)


def test_frontier_distance_goes_around_walls():
    from ffs_bullet.controllers.bayes.belief import frontier_distance
    # 7 x 5 cells of 1 m; a wall (impassable column i = 3) from j = 0 to j = 3; the frontier is cell (0, 0)
    w = Window(1.0, 0, 0, 7, 5)
    passable = np.ones(w.count, dtype=bool)
    wall = w.flat(np.full(4, 3), np.arange(4))
    passable[wall] = False
    frontier = np.zeros(w.count, dtype=bool)
    frontier[w.flat(0, 0)] = True
    d = frontier_distance(w, frontier, passable, reach=100.0)
    # 4-connected steps: (0, 0) -> (2, 0) is 2; around the wall's end at j = 4 to (4, 0): 4 up, 4 across, 4 down
    assert d[w.flat(2, 0)] == 2.0
    assert d[w.flat(4, 0)] == 12.0
    assert d[w.flat(3, 4)] == 7.0
    assert d[w.flat(3, 0)] == 3.0  # a wall cell is reached one step after its free neighbour
    near = frontier_distance(w, frontier, passable, reach=5.0)
    assert np.isinf(near[w.flat(4, 0)]) and near[w.flat(2, 3)] == 5.0


def test_frontier_distance_is_the_breadth_first_distance_of_random_grids():
    from collections import deque

    from ffs_bullet.controllers.bayes.belief import frontier_distance

    def reference(ni, nj, frontier, passable, steps):
        # plain breadth-first search over (i, j): passable cells pass the search on, blocked ones only receive it
        out = np.full((ni, nj), np.inf)
        queue = deque()
        for i, j in zip(*np.nonzero(frontier.reshape(ni, nj))):
            out[i, j] = 0
            queue.append((i, j))
        while queue:
            i, j = queue.popleft()
            if out[i, j] >= steps or (out[i, j] > 0 and not passable.reshape(ni, nj)[i, j]):
                continue
            for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                if 0 <= a < ni and 0 <= b < nj and np.isinf(out[a, b]):
                    out[a, b] = out[i, j] + 1
                    queue.append((a, b))
        return out.ravel()

    rng = np.random.default_rng(3)
    for _ in range(40):
        ni, nj = (int(v) for v in rng.integers(1, 30, 2))
        w = Window(0.5, 0, 0, ni, nj)
        passable = rng.random(w.count) < rng.uniform(0.3, 0.95)
        frontier = passable & (rng.random(w.count) < 0.03)
        reach = float(rng.uniform(0.0, 12.0))
        want = reference(ni, nj, frontier, passable, int(reach / 0.5)) * 0.5
        assert np.array_equal(frontier_distance(w, frontier, passable, reach), want)


def _random_window(rng) -> Window:
    size = float(rng.choice([0.2, 0.4, 0.5]))
    return Window(size, int(rng.integers(-40, 40)), int(rng.integers(-40, 40)), int(rng.integers(1, 60)),
                  int(rng.integers(1, 60)))


def test_unknown_lengths_are_those_of_every_sector_ray_sampled_to_the_farthest_target():
    # the reference samples each sector's middle ray every cell out to the farthest target and
    # counts the unseen samples short of each target's range, point by point
    rng = np.random.default_rng(11)
    for _ in range(40):
        w = _random_window(rng)
        seen = rng.random(w.count) < rng.random()
        lo = np.array(w.origin) - 3.0
        p = rng.uniform(lo, lo + np.array(w.shape) * w.size + 6.0)
        targets = w.centres[rng.integers(0, w.count, int(rng.integers(1, 60)))]
        rel = targets - p
        bearing, distance = np.arctan2(rel[:, 1], rel[:, 0]), np.hypot(rel[:, 0], rel[:, 1])
        width = 2 * math.pi / 180
        want = []
        for b, d in zip(bearing, distance):
            ray = (math.floor((b % (2 * math.pi)) / width) + 0.5) * width
            along = (np.arange(math.floor(d / w.size - 0.5) + 1) + 0.5) * w.size
            at = w.cell_of(np.column_stack([p[0] + along * math.cos(ray), p[1] + along * math.sin(ray)]))
            want.append(((at < 0) | ~seen[np.maximum(at, 0)]).sum() * w.size)
        assert np.array_equal(unknown_lengths(w, seen, p, bearing, distance), want)


def test_unknown_along_counts_the_unseen_samples_of_each_segment():
    rng = np.random.default_rng(12)
    for _ in range(40):
        w = _random_window(rng)
        seen = rng.random(w.count) < rng.random()
        lo = np.array(w.origin) - 2.0
        hi = lo + np.array(w.shape) * w.size + 4.0
        a, b = rng.uniform(lo, hi, (30, 2)), rng.uniform(lo, hi, (30, 2))
        b[:3] = a[:3]  # zero length
        spacing = float(rng.choice([0.3, 0.8]))
        want = []
        for u, v in zip(a, b):
            length = math.dist(u, v)
            count = math.ceil(length / spacing) + 1
            at = w.cell_of(np.array([u + (s + 0.5) / count * (v - u) for s in range(count)]))
            want.append(sum(k < 0 or not seen[k] for k in at) / count * length)
        assert unknown_along(w, seen, a, b, spacing) == pytest.approx(want, rel=1e-12, abs=1e-12)


def test_dilate_is_scipys_binary_dilation_with_the_cross():
    rng = np.random.default_rng(13)
    for _ in range(50):
        mask = rng.random(tuple(int(v) for v in rng.integers(1, 30, 2))) < rng.uniform(0.0, 0.3)
        steps = int(rng.integers(1, 4))
        assert np.array_equal(dilate(mask, steps), ndimage.binary_dilation(mask, iterations=steps))


def test_posterior_is_the_normalised_product_of_prior_and_evidence():
    from ffs_bullet.controllers.bayes.belief import posterior

    rng = np.random.default_rng(14)
    for _ in range(40):
        count, k = int(rng.integers(1, 400)), int(rng.integers(1, 5))
        live = rng.permutation(rng.choice(count, int(rng.integers(1, count + 1)), replace=False))
        scores = rng.normal(0.0, 20.0, (k, len(live))).astype(np.float32)
        prior = np.where(rng.random(count) < rng.choice([0.3, 0.9]), -np.inf, rng.normal(0.0, 2.0, count))
        dense = np.full((k, count), -np.inf)
        dense[:, live] = scores.astype(float) + prior[live]
        if np.isneginf(dense).all():
            assert posterior(scores, live, prior) is None
            continue
        want = np.exp(dense - dense.max())
        assert posterior(scores, live, prior) == pytest.approx(want / want.sum(), rel=1e-12, abs=1e-300)
