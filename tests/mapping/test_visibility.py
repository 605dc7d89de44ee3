"""Line of sight against L_k (paper eq. 6, Fig. 4): a target behind a mapped wall is hidden."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from ffs_bullet.mapping import LineMap, crossing_counts, segment_crossings, synthetic_scan, visible
from ffs_bullet.mapping.geometry import boundary_edges


def crosses(p, q, lines):
    """Brute force: does segment p-q properly cross any of ``lines``? (orientation tests)"""
    def orient(a, b, c):
        return np.sign((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
                       - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))
    a, b = lines[:, :2], lines[:, 2:]
    return bool(np.any((orient(p, q, a) != orient(p, q, b)) & (orient(a, b, p) != orient(a, b, q))))


def test_matches_brute_force_on_random_lines():
    rng = np.random.default_rng(0)
    for _ in range(20):
        p = rng.uniform(-5, 5, 2)
        lines = rng.uniform(-6, 6, (40, 4))
        targets = rng.uniform(-8, 8, (300, 2))
        got = visible(p, targets, lines)
        want = np.array([not crosses(p, t, lines) for t in targets])
        assert np.array_equal(got, want)


def test_max_distance_drops_far_targets_and_ignores_far_lines():
    p = np.zeros(2)
    lines = np.array([[5.0, -1.0, 5.0, 1.0], [1.0, -1.0, 1.0, 1.0]])
    targets = np.array([[0.5, 0.0], [2.0, 0.0], [6.0, 0.0], [0.0, 3.5]])
    assert visible(p, targets, lines).tolist() == [True, False, False, True]
    assert visible(p, targets, lines, max_distance=4.0).tolist() == [True, False, False, True]
    assert visible(p, targets, lines[:1], max_distance=3.0).tolist() == [True, True, False, False]


def test_degenerate_inputs():
    p = np.array([1.0, 1.0])
    assert visible(p, np.empty((0, 2)), np.array([[0, 0, 2, 0]])).shape == (0,)
    assert visible(p, np.array([[5.0, 5.0], [1.0, 1.0]]), np.empty((0, 4))).all()
    assert visible(p, np.array([[1.0, 1.0]]), np.array([[0, 1, 2, 1]])).tolist() == [True]  # the robot's own spot


def test_fig4_a_target_behind_a_seen_wall_is_not_visible(room):
    """Robot in the room: a source beyond the bottom or top wall is hidden even when it is close;
    one seen through the doorway, or inside the room, is visible."""
    m = LineMap()
    m.update(synthetic_scan(room, (2.5, 2.5, 0.0), sigma=0.01, rng=np.random.default_rng(1)))
    p = np.array([2.5, 2.5])
    targets = np.array([[2.5, -0.5], [4.5, 4.4], [2.5, 5.0], [1.0, 1.0], [5.5, 3.5], [-0.15, 2.0], [-0.6, 2.0]])
    assert m.visible_from(p, targets).tolist() == [False, False, True, True, True, True, False]
    assert m.visible_from(p, targets, max_distance=2.2).tolist() == [False, False, False, True, False, False, False]


def test_line_of_sight_never_passes_through_a_real_wall(steinman6):
    """After a run down steinman6's corridor, cells of S_k that the map calls visible from the
    robot are never behind a wall of the true floor plan."""
    faces = boundary_edges(steinman6.wall_area)[0]
    rng = np.random.default_rng(2)
    m = LineMap()
    xs = np.arange(1.0, 28.0, 0.5)
    for x in xs:
        m.update(synthetic_scan(faces, (x, 1.1, 0.0), sigma=0.01, rng=rng))
    centres, _ = m.detected_cells(0.3)
    walls = steinman6.wall_area
    shapely.prepare(walls)
    for x in xs[::6]:
        p = np.array([x, 1.1])
        seen = centres[m.visible_from(p, centres, max_distance=12.0)]
        assert len(seen) > 50
        paths = shapely.linestrings(np.stack([np.broadcast_to(p, seen.shape), seen], axis=1))
        through = shapely.length(shapely.intersection(paths, walls))
        assert through.max() < 0.1, seen[np.argmax(through)]
    hidden = ~m.visible_from(np.array([5.0, 1.1]), centres)
    assert hidden.sum() > 100  # e.g. the branch beyond x = 10 is out of sight from x = 5


@pytest.mark.parametrize("n", [1, 7])
def test_visible_from_validates(room, n):
    m = LineMap()
    m.update(synthetic_scan(room, (2.5, 2.5, 0.0)))
    with pytest.raises(Exception, match="max_distance"):
        m.visible_from((2.5, 2.5), np.zeros((n, 2)), max_distance=-1.0)


def crossings_brute(a, b, lines):
    """Brute force: how many of ``lines`` each segment a[i]-b[i] properly crosses (orientation tests)."""
    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))
    p, q = a[:, None, :], b[:, None, :]
    c, d = lines[None, :, :2], lines[None, :, 2:]
    return ((orient(p, q, c) != orient(p, q, d)) & (orient(c, d, p) != orient(c, d, q))).sum(axis=1)


def test_segment_crossings_match_brute_force():
    rng = np.random.default_rng(3)
    for _ in range(10):
        lines = rng.uniform(-6, 6, (30, 4))
        a, b = rng.uniform(-8, 8, (500, 2)), rng.uniform(-8, 8, (500, 2))
        assert np.array_equal(segment_crossings(a, b, lines), crossings_brute(a, b, lines))


def test_the_two_faces_of_a_wall_count_once():
    """A wall mapped as two faces 0.2 m apart is one wall to go through; two walls 2 m apart are two."""
    faces = np.array([[1.0, -5, 1.0, 5], [1.2, -5, 1.2, 5], [3.2, -5, 3.2, 5]])
    a = np.zeros((3, 2))
    b = np.array([[2.0, 0.0], [4.0, 1.0], [0.5, 0.0]])
    assert segment_crossings(a, b, faces).tolist() == [2, 3, 0]
    assert segment_crossings(a, b, faces, merge=0.4).tolist() == [1, 2, 0]
    assert crossing_counts(np.zeros(2), b, faces, merge=0.4).tolist() == [1, 2, 0]


def test_binned_crossing_counts_agree_away_from_line_ends():
    """The sector method gives the exact count for every target farther than a sector from the
    bearing of every line end and than a sector's width (at its range) from every line."""
    rng = np.random.default_rng(4)
    sector = np.radians(0.25)
    compared = 0
    for _ in range(10):
        p = rng.uniform(-5, 5, 2)
        lines = rng.uniform(-6, 6, (30, 4))
        targets = rng.uniform(-8, 8, (2000, 2))
        got = crossing_counts(p, targets, lines, sector=sector)
        want = crossings_brute(np.broadcast_to(p, targets.shape), targets, lines)
        rel = targets - p
        ends = np.concatenate([lines[:, :2], lines[:, 2:]]) - p
        gap = np.abs(np.angle(np.exp(1j * (np.arctan2(rel[:, 1], rel[:, 0])[:, None]
                                          - np.arctan2(ends[:, 1], ends[:, 0])[None]))))
        r = np.hypot(rel[:, 0], rel[:, 1])
        a, e = lines[:, :2], lines[:, 2:] - lines[:, :2]
        t = np.clip(np.einsum("nmk,mk->nm", targets[:, None] - a[None], e) / np.einsum("mk,mk->m", e, e), 0, 1)
        off = np.hypot(*(targets[:, None] - a[None] - t[..., None] * e[None]).transpose(2, 0, 1)).min(axis=1)
        clear = (gap.min(axis=1) > sector) & (off > 2 * sector * r)
        assert np.array_equal(got[clear], want[clear])
        compared += clear.sum()
    assert compared > 15000
