"""Openings stay open: extraction does not bridge a passable gap, and free space the laser saw
through a line cuts the line there."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from ffs_bullet.mapping import LineMap, MappingConfig, synthetic_scan
from ffs_bullet.mapping.fusion import LineStore
from ffs_bullet.mapping.geometry import boundary_edges, fit_moments, prefix_moments
from ffs_bullet.observation import LaserScan
from ffs_bullet.world import load_world

# office.yaml: the corridor's north wall faces y = 1.94; its doorways, 0.78 m between the jambs'
# faces, are at x 3.56..4.34 and 8.56..9.34, the offices behind them reach y = 5.88.
OFFICE_DOORS = (3.95, 8.95)


@pytest.fixture(scope="module")
def office_faces():
    return boundary_edges(load_world("office").wall_area)[0]


def lines_across(m: LineMap, x: float, y: float, tol: float = 0.05) -> np.ndarray:
    """Lines of L_k that pass within ``tol`` (m) of the point (x, y)."""
    if not len(m.lines):
        return m.lines
    d = shapely.distance(shapely.Point(x, y), shapely.linestrings(m.lines.reshape(-1, 2, 2)))
    return m.lines[d < tol]


def drive(m: LineMap, faces, path, seed: int):
    """Scan from each (x, y) of ``path`` with a random heading, 1 cm range noise; yield each x."""
    rng = np.random.default_rng(seed)
    for x, y in path:
        m.update(synthetic_scan(faces, (x, y, rng.uniform(-math.pi, math.pi)), sigma=0.01, rng=rng))
        yield x


@pytest.mark.parametrize("seed", [1, 2])
def test_driving_down_the_office_corridor_leaves_the_doorways_open(office_faces, seed):
    """The robot drives west along the corridor from x = 12.5 to 3, 0.45 m to 0.75 m off the south
    wall, seeing the north wall's doorways first at grazing incidence from far away (where the
    breakpoint rule allows gaps of a metre between hits; before passable_gap one line ended up
    across both). No line of L_k ever crosses a doorway; in the end S_k reaches into both
    offices and each is in sight from its doorway."""
    m = LineMap()
    for x in drive(m, office_faces, [(x, 0.7 + 0.15 * math.sin(x)) for x in np.arange(12.5, 2.9, -0.5)], seed):
        for door in OFFICE_DOORS:
            assert not len(lines_across(m, door, 1.94)), (x, door)
    for door in OFFICE_DOORS:
        assert m.detected.contains(shapely.Point(door, 3.0))
        assert m.visible_from((door, 1.5), np.array([[door, 3.5], [door - 0.2, 5.0]])).all()
    centres, _ = m.detected_cells(0.2)
    assert len(centres[(centres[:, 1] > 2.5) & (np.abs(centres[:, 0] - 3.95) < 1.0)]) > 10


# A corridor (y 0..2) with a 1 m doorway in its top wall at x 8..9 into a room (x 6..11, y 2..5),
# and the door that closes it.
DOOR_CORRIDOR = np.array([
    [0, 0, 20, 0], [20, 0, 20, 2], [20, 2, 9, 2], [8, 2, 0, 2], [0, 2, 0, 0],
    [6, 2, 6, 5], [6, 5, 11, 5], [11, 5, 11, 2],
], dtype=float)
DOOR = np.array([[8.0, 2.0, 9.0, 2.0]])


def test_a_wall_line_across_a_door_that_opens_is_cut_there():
    """While the door is closed the top wall is one line through it; once the door is open, the
    scans that see into the room cut the line there, leave the wall either side, let S_k into
    the room and the room come into sight."""
    m = LineMap()
    closed = np.vstack([DOOR_CORRIDOR, DOOR])
    list(drive(m, closed, [(x, 1.0) for x in (4.0, 8.5, 13.0)], seed=1))
    top = lines_across(m, 8.5, 2.0)
    assert len(top) == 1 and abs(top[0, 2] - top[0, 0]) > 12
    assert not m.visible_from((8.5, 1.0), np.array([[8.5, 3.5]]))[0]
    list(drive(m, DOOR_CORRIDOR, [(x, 1.0) for x in (7.0, 8.5)], seed=2))
    for x in np.arange(8.1, 8.95, 0.1):
        assert not len(lines_across(m, x, 2.0)), x
    for x in (1.0, 5.0, 7.9, 9.1, 12.0, 15.0):
        assert len(lines_across(m, x, 2.0)) == 1, x
    assert m.detected.contains(shapely.Point(8.5, 3.5))
    assert m.visible_from((8.5, 1.0), np.array([[8.5, 3.5], [7.0, 4.5]])).all()


def test_a_cut_line_keeps_its_fit_and_its_support_by_length():
    """Cutting [4, 5] out of a 10 m line of 200 points leaves two parts on the same line, in its
    direction and with its residual, holding 80 and 100 points; a part shorter than
    ``min_length`` is dropped and uncut lines keep their moments exactly."""
    rng = np.random.default_rng(0)
    x = np.linspace(0.0, 10.0, 200)
    pts = np.column_stack([x, 1.0 + 0.1 * x + rng.normal(0.0, 0.005, 200)])
    other = np.column_stack([np.full(50, 20.0), np.linspace(0.0, 3.0, 50)])
    store = LineStore(MappingConfig())
    for p in (pts, other):
        moments = prefix_moments(p)[-1][None]
        c, u, _ = fit_moments(moments)
        ends = c + u * ((p[[0, -1]] - c) @ u[0])[:, None]  # the end points projected on the fitted line
        store.add(moments, ends.reshape(1, 4))
    centre, direction, residual = fit_moments(store.moments[:1])
    kept = store.moments[1].copy()
    length = np.hypot(*(store.ends[0, 2:] - store.ends[0, :2]))
    store.cut(np.array([0]), np.array([0.4 * length]), np.array([0.5 * length]))
    assert len(store) == 3 and np.array_equal(store.moments[2], kept)
    c, d, r = fit_moments(store.moments[:2])
    assert np.abs(d @ np.array([-direction[0, 1], direction[0, 0]])).max() < 1e-9  # parallel
    assert np.abs((c - centre) @ np.array([-direction[0, 1], direction[0, 0]])).max() < 1e-9  # on the line
    assert r == pytest.approx([residual[0]] * 2, rel=1e-6)
    assert store.moments[:2, 0] == pytest.approx([80.0, 100.0])
    assert np.hypot(*(store.ends[:2, 2:] - store.ends[:2, :2]).T) == pytest.approx([0.4 * length, 0.5 * length])
    store.cut(np.array([0]), np.array([0.1]), np.array([3.0]))
    assert len(store) == 3 and store.moments[0, 0] == pytest.approx(80.0 * (0.4 * length - 3.0) / (0.4 * length))


CLOSED_BOX = np.array([[0, 0, 6, 0], [6, 0, 6, 3], [6, 3, 0, 3], [0, 3, 0, 0]], dtype=float)


def with_hole(scan: LaserScan, beams: np.ndarray, far: float) -> LaserScan:
    """``scan`` with ``beams`` returning a hit at ``far`` (m), as if the wall had a hole there."""
    ranges = scan.ranges.copy()
    ranges[beams] = far
    return LaserScan(origin=scan.origin, angles=scan.angles, ranges=ranges, hit=scan.hit, max_range=scan.max_range)


@pytest.mark.parametrize("beams, cut", [
    ([90], False),  # a lone far return
    ([90, 91], False),  # two beams 1.7 cm apart on a wall 1 m away: a crack narrower than merge_gap
    (list(range(86, 95)), True),  # nine beams: a 14 cm hole
])
def test_what_cuts_a_line(beams, cut):
    """From (3, 2) the top wall is 1 m away straight up (beam 90 points along +y after the
    half-turn of synthetic_scan's first beam); beams there ending 5 m beyond it cut it only
    when two or more neighbours do and the stretch they clear is wider than merge_gap."""
    scan = synthetic_scan(CLOSED_BOX, (3.0, 2.0, math.pi), sigma=0.01, rng=np.random.default_rng(1))
    assert np.all(np.abs(scan.hit_points()[beams, 1] - 3.0) < 0.05)
    m = LineMap()
    m.update(scan)
    assert len(lines_across(m, 3.0, 3.0)) == 1
    m.update(with_hole(scan, np.array(beams), 6.0))
    assert (len(lines_across(m, 3.0, 3.0)) == 0) == cut
    assert len(lines_across(m, 1.0, 3.0)) == 1 and len(lines_across(m, 5.0, 3.0)) == 1


@pytest.mark.parametrize("shift", [(0.0, 0.07), (0.0, -0.07), (0.07, 0.0), (-0.07, 0.0)])
def test_a_pose_error_of_7_cm_cuts_no_wall(shift, monkeypatch):
    """A scan taken with its believed pose 7 cm off puts the hits on two walls 7 cm beyond
    their lines: within see_through_distance, so no line is cut (the scan's own segments, too
    far off to merge, are new lines)."""
    cuts = []
    cut = LineStore.cut
    monkeypatch.setattr(LineStore, "cut", lambda self, *args: cuts.append(args) or cut(self, *args))
    m = LineMap()
    rng = np.random.default_rng(2)
    for pose in ((1.5, 1.0, 0.3), (4.5, 2.0, -2.0)):
        m.update(synthetic_scan(CLOSED_BOX, pose, sigma=0.01, rng=rng))
    scan = synthetic_scan(CLOSED_BOX, (3.0, 1.5, 1.0), sigma=0.01, rng=rng)
    x, y, yaw = scan.origin
    m.update(LaserScan(origin=(x + shift[0], y + shift[1], yaw), angles=scan.angles, ranges=scan.ranges,
                       hit=scan.hit, max_range=scan.max_range))
    assert not cuts
    m.update(LaserScan(origin=(x + 3 * shift[0], y + 3 * shift[1], yaw), angles=scan.angles, ranges=scan.ranges,
                       hit=scan.hit, max_range=scan.max_range))
    assert cuts  # 21 cm off is beyond see_through_distance


def test_walls_seen_at_grazing_incidence_are_neither_chopped_nor_lost(office_faces):
    """Driving the office corridor there and back 0.13 m to 0.33 m off the south wall's face,
    the north wall and the far south wall are seen at grazing incidence, their hits often
    farther apart than passable_gap. L_k does not fill with short pieces (at most 36 lines; the
    drive ends with 31), and a stretch of wall once covered by a line stays covered: no false
    cut, no wall flickering in and out of L_k."""
    path = [(x, 0.35 + 0.1 * math.sin(x)) for x in np.arange(0.6, 23.5, 0.5)]
    m = LineMap()
    probes = np.array([(x, y) for y in (0.125, 1.94) for x in np.arange(0.5, 23.5, 0.25)
                       if y < 1 or all(abs(x - d) > 0.7 for d in (3.95, 8.95, 13.95, 18.95))])
    covered = np.zeros(len(probes), dtype=bool)
    for _ in drive(m, office_faces, path + path[::-1], seed=3):
        assert len(m.lines) <= 36
        now = shapely.distance(shapely.points(probes), shapely.multilinestrings(m.lines.reshape(-1, 2, 2))) < 0.05
        assert not np.any(covered & ~now), probes[covered & ~now]
        covered |= now
    assert covered.mean() > 0.95
