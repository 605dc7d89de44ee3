"""B_k holds only frontiers: where the laser's view ended in the open (beams without return,
depth steps the breakpoint rule does not join), never along a surface the laser saw, whether
or not a line was fitted to its hits."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from ffs_bullet.mapping import LineMap, synthetic_scan


def as_lines(segments: np.ndarray):
    """(k, 4) segments as one shapely MultiLineString."""
    return shapely.multilinestrings([shapely.linestrings(s.reshape(2, 2)) for s in segments])


def b_length_in(m: LineMap, region) -> float:
    """Length (m) of B_k inside a shapely ``region``."""
    return float(shapely.intersection(as_lines(m.compensation), region).length)


def b_length_near(m: LineMap, geometry, distance: float) -> float:
    """Length (m) of B_k within ``distance`` (m) of a shapely ``geometry``."""
    return b_length_in(m, shapely.buffer(geometry, distance))


def wall(x0, y0, x1, y1):
    return shapely.LineString([(x0, y0), (x1, y1)])


def line_covers(m: LineMap, x: float, y: float) -> bool:
    """Whether a line of L_k passes within 5 cm of the point (x, y)."""
    return bool(len(m.lines)) and shapely.distance(shapely.Point(x, y), as_lines(m.lines)) < 0.05


@pytest.mark.parametrize("y, seed", [(1.0, 3), (1.0, 4), (0.2, 5), (1.8, 6)])
def test_a_wall_seen_far_and_at_grazing_incidence_is_no_frontier(corridor_faces, y, seed):
    """In the 2 m corridor from x = 3 the side walls are hit out to the 10 m range at ever
    shallower incidence (1.2 degrees at the end when the robot is 0.2 m from a wall): their far
    hits are too sparse for a line, yet B_k lies only beyond the farthest hits, where the beams
    that saw nothing to the range begin."""
    scan = synthetic_scan(corridor_faces, (3.0, y, 0.0), sigma=0.01, rng=np.random.default_rng(seed))
    m = LineMap()
    m.update(scan)
    hits = scan.hit_points()
    far = {wall_y: hits[np.abs(hits[:, 1] - wall_y) < 0.05, 0].max() for wall_y in (0.0, 2.0)}
    near_wall = 0.0 if y < 1.0 else 2.0
    assert not any(line_covers(m, x, near_wall) for x in np.arange(far[near_wall] - 1.0, far[near_wall], 0.1))
    for wall_y, x_far in far.items():
        assert b_length_near(m, wall(3.0, wall_y, x_far - 0.4, wall_y), 0.3) < 0.05
    assert np.minimum(m.compensation[:, 0], m.compensation[:, 2]).min() > min(far.values()) - 0.1


def test_driving_down_a_corridor_leaves_no_frontier_along_its_walls(corridor_faces):
    """0.2 m to 0.6 m from the bottom wall, the robot hits it out to 5 m ahead at least."""
    rng = np.random.default_rng(7)
    m = LineMap()
    for x in np.arange(1.0, 7.0, 0.5):
        m.update(synthetic_scan(corridor_faces, (x, 0.4 + 0.2 * np.sin(x), rng.uniform(-3, 3)), sigma=0.01, rng=rng))
        for wall_y in (0.0, 2.0):
            assert b_length_near(m, wall(0.0, wall_y, x + 4.7, wall_y), 0.3) < 0.05
        assert b_length_near(m, wall(x + 9.9, 0.0, x + 9.9, 2.0), 0.2) > 1.5  # the frontier ahead


# A corridor (y 0..2) with a 1 m doorway in its top wall at x 8..9 into a room (x 6..11, y 2..5).
DOOR_CORRIDOR = np.array([
    [0, 0, 20, 0], [20, 0, 20, 2], [20, 2, 9, 2], [8, 2, 0, 2], [0, 2, 0, 0],
    [6, 2, 6, 5], [6, 5, 11, 5], [11, 5, 11, 2],
], dtype=float)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_doorway_seen_at_grazing_incidence_is_a_frontier(seed):
    """From (2, 1) the doorway's jambs are seen at 9.5 and 8.1 degrees: the beam through the
    doorway hits the room's far wall, a depth step off the corridor wall's straight line."""
    m = LineMap()
    m.update(synthetic_scan(DOOR_CORRIDOR, (2.0, 1.0, 0.0), sigma=0.01, rng=np.random.default_rng(seed)))
    assert b_length_in(m, shapely.box(7.9, 1.9, 9.1, 5.0)) > 0.5  # across the doorway
    assert b_length_near(m, shapely.Point(8.0, 2.0), 0.15) > 0  # B starts at the near jamb
    assert b_length_near(m, wall(2.0, 2.0, 7.2, 2.0), 0.3) < 0.05  # not along the wall before it


# An L: the corridor y 0..2 (x 0..8) turns north into x 6..8 (y 2..10).
ELL = np.array([[0, 0, 8, 0], [8, 0, 8, 10], [8, 10, 6, 10], [6, 10, 6, 2], [6, 2, 0, 2], [0, 2, 0, 0]], dtype=float)


@pytest.mark.parametrize("seed", [1, 2])
def test_a_corner_occluding_a_side_corridor_is_a_frontier(seed):
    """From (1, 1) the corner (6, 2) hides the west of the side corridor: B runs from the corner
    along the beam that grazes it to the east wall, not along the walls the laser saw."""
    m = LineMap()
    m.update(synthetic_scan(ELL, (1.0, 1.0, 0.0), sigma=0.01, rng=np.random.default_rng(seed)))
    assert b_length_near(m, wall(6.0, 2.0, 8.0, 2.4), 0.1) > 1.5
    assert b_length_near(m, shapely.Point(6.0, 2.0), 0.15) > 0
    assert b_length_near(m, wall(1.0, 0.0, 7.5, 0.0), 0.3) < 0.05
    assert b_length_near(m, wall(1.0, 2.0, 5.0, 2.0), 0.3) < 0.05


# A corridor x 0..2 running south from y = 12; at y 0..2 a side corridor opens west behind its west wall.
TEE = np.array([[2, 0, 2, 12], [2, 12, 0, 12], [0, 12, 0, 2], [0, 2, -10, 2], [-10, 2, -10, 0], [-10, 0, 2, 0]],
               dtype=float)


@pytest.mark.parametrize("x, y", [(0.2, 10.5), (0.3, 11.5), (0.5, 11.0), (1.0, 11.0)])
def test_a_wall_ending_far_ahead_at_grazing_incidence_leaves_a_frontier_at_its_end(x, y):
    """Looking down the corridor, the west wall is hit ever more sparsely and ends 9 m ahead: the
    beams past its end see nothing to the range, so the side corridor behind it stays a frontier
    (even though a wall going on would have been out of range too)."""
    m = LineMap()
    m.update(synthetic_scan(TEE, (x, y, 0.3), sigma=0.01, rng=np.random.default_rng(1)))
    assert b_length_in(m, shapely.box(-0.5, 0.0, 0.6, 3.0)) > 0.5


def test_a_wall_ending_in_the_open_is_a_frontier_at_its_end():
    """A lone wall y = 1 (x -3..3) seen from (0, 0.5): the beams past its ends see nothing to the
    range, so B starts at both ends, and not along the wall."""
    m = LineMap()
    m.update(synthetic_scan(np.array([[-3.0, 1.0, 3.0, 1.0]]), (0.0, 0.5, 0.0), sigma=0.01,
                            rng=np.random.default_rng(1)))
    for end in ((3.0, 1.0), (-3.0, 1.0)):
        assert b_length_near(m, shapely.Point(*end), 0.1) > 0
    assert b_length_near(m, wall(-2.5, 1.0, 2.5, 1.0), 0.2) < 0.05


def test_b_is_the_same_asked_after_every_scan_or_only_at_the_end(corridor_faces):
    """The surface raster is brought up to date on demand; views that would be forgotten before
    B_k is next asked for are marked by the update itself."""
    rng = np.random.default_rng(8)
    scans = [synthetic_scan(corridor_faces, (x, rng.uniform(0.3, 1.7), rng.uniform(-3, 3)), sigma=0.01, rng=rng)
             for x in np.linspace(1.0, 9.0, 20)]
    every, once = LineMap(), LineMap()
    for s in scans:
        every.update(s)
        _ = every.compensation  # computed after every scan, not only at the end
        once.update(s)
    assert np.array_equal(every.compensation, once.compensation)
    along_wall = np.column_stack([np.linspace(0.0, 19.0, 400), np.full(400, 1.98)])
    assert np.array_equal(every.on_seen_surface(along_wall), once.on_seen_surface(along_wall))
