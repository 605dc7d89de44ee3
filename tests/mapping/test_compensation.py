"""B_k closes S_k: every part of S_k's boundary is on a line of L_k, on a seen surface or on B_k."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from ffs_bullet.mapping import LineMap, MappingConfig, synthetic_scan
from ffs_bullet.mapping.cells import cut_segments
from ffs_bullet.mapping.geometry import segment_lengths

CLOSED_BOX = np.array([[0, 0, 5, 0], [5, 0, 5, 3], [5, 3, 0, 3], [0, 3, 0, 0]], dtype=float)


def distance_to_segments(points, segments):
    """Distance (m) from each point to the nearest of ``segments`` (k, 4)."""
    if not len(segments):
        return np.full(len(points), np.inf)
    a, b = segments[None, :, :2], segments[None, :, 2:]
    d = b - a
    t = np.clip(np.sum((points[:, None, :] - a) * d, axis=2) / np.maximum(np.sum(d * d, axis=2), 1e-12), 0, 1)
    q = a + d * t[..., None]
    return np.hypot(*(points[:, None, :] - q).transpose(2, 0, 1)).min(axis=1)


def boundary_samples(area, step=0.02):
    pts = []
    for ring in shapely.get_rings(shapely.get_parts(area)):
        n = max(int(ring.length / step), 4)
        pts.append(shapely.get_coordinates(shapely.line_interpolate_point(ring, np.linspace(0, ring.length, n))))
    return np.vstack(pts)


def seen_between_hits(points, scans, faces) -> np.ndarray:
    """Whether each of ``points`` lies, for some scan, between two neighbouring beams that both
    hit one true wall face (or two faces meeting at a corner), no nearer to the laser than the
    nearer hit and no farther than the farther one: surface the laser saw, wherever S_k's
    boundary runs between those hits. From the scans and the true walls alone."""
    ends = np.vstack([faces[:, :2], faces[:, 2:]])
    n = len(faces)
    touching = np.hypot(*(ends[:, None] - ends[None]).transpose(2, 0, 1)) < 1e-9
    adjacent = touching[:n, :n] | touching[:n, n:] | touching[n:, :n] | touching[n:, n:]
    out = np.zeros(len(points), dtype=bool)
    for scan in scans:
        order = np.argsort(np.mod(scan.world_angles, 2 * np.pi))
        bearing, ranges, hit = np.mod(scan.world_angles, 2 * np.pi)[order], scan.ranges[order], scan.hit[order]
        ends_xy = scan.points[order]
        d = np.stack([distance_to_segments(ends_xy, faces[k:k + 1]) for k in range(n)], axis=1)
        face, on = d.argmin(axis=1), hit & (d.min(axis=1) < 0.05)
        nxt = np.roll(np.arange(len(order)), -1)
        pair = on & on[nxt] & adjacent[face, face[nxt]]
        rel = points - np.asarray(scan.origin[:2])
        theta = np.mod(np.arctan2(rel[:, 1], rel[:, 0]), 2 * np.pi)
        r = np.hypot(rel[:, 0], rel[:, 1])
        i = (np.searchsorted(bearing, theta, side="right") - 1) % len(order)
        for j in ((i - 1) % len(order), i, nxt[i]):  # a point on a beam belongs to the pairs either side
            since = np.mod(theta - bearing[j] + 1e-7, 2 * np.pi) - 1e-7
            inside = since <= np.mod(bearing[nxt[j]] - bearing[j], 2 * np.pi) + 1e-7
            lo, hi = np.minimum(ranges[j], ranges[nxt[j]]), np.maximum(ranges[j], ranges[nxt[j]])
            out |= pair[j] & inside & (r >= lo - SURFACE_TOLERANCE) & (r <= hi + SURFACE_TOLERANCE)
    return out


def unexplained(m: LineMap, faces: np.ndarray, scans) -> float:
    """Largest distance to B_k from S_k's boundary where the laser saw no surface: away from the
    true wall ``faces`` and not between hits on them (:func:`seen_between_hits`). The true walls
    and the scans, not the map's own record of what it saw, tell which boundary needs closing."""
    pts = boundary_samples(m.detected)
    pts = pts[(distance_to_segments(pts, faces) >= SURFACE_TOLERANCE) & ~seen_between_hits(pts, scans, faces)]
    return float(distance_to_segments(pts, m.compensation).max()) if len(pts) else 0.0


# Boundary within this (m) of a true wall face, or of the hits on it, is the laser's view of the
# wall (scan noise sigma 0.01 m).
SURFACE_TOLERANCE = 0.03
# dropped slivers are chains shorter than min_compensation_length between explained parts
BOUND = MappingConfig().explain_distance + MappingConfig().min_compensation_length / 2 + 1e-6


def test_a_doorway_gets_compensation_lines(room):
    m = LineMap()
    scan = synthetic_scan(room, (2.5, 2.0, 0.3), sigma=0.01, rng=np.random.default_rng(1))
    m.update(scan)
    assert m.detected.area > 30  # the fan through the doorway reaches the 10 m range
    assert unexplained(m, room, [scan]) <= BOUND
    b = m.compensation
    jambs = np.array([[2.0, 4.0], [3.0, 4.0]])
    assert distance_to_segments(jambs, b).max() < 0.05  # B starts at both door jambs
    far = np.hypot(b[:, 2] - 2.5, b[:, 3] - 2.0)
    assert far.max() > 9.9  # and closes the fan at the laser's range
    wall_points = np.array([[1.0, 0.0], [4.0, 0.0], [6.0, 2.0], [0.0, 0.7]])
    assert distance_to_segments(wall_points, b).min() > 0.3  # walls are L_k, not B_k


def test_a_fully_seen_closed_room_needs_no_compensation():
    m = LineMap()
    scan = synthetic_scan(CLOSED_BOX, (2.0, 1.2, 0.0), sigma=0.01, rng=np.random.default_rng(2))
    m.update(scan)
    assert len(m.lines) == 4
    assert segment_lengths(m.compensation).sum() < 0.05
    assert unexplained(m, CLOSED_BOX, [scan]) <= BOUND


def test_beyond_range_opening_is_closed_at_the_range(corridor_faces):
    """In a corridor longer than the range, B crosses it at 10 m and nowhere comes near the
    robot; the side walls near the robot are lines (far along them, hits at grazing incidence
    are too sparse for lines, and the boundary there is a seen surface, not B)."""
    origin = np.array([3.0, 1.0])
    m = LineMap()
    scan = synthetic_scan(corridor_faces, (*origin, 0.0), sigma=0.01, rng=np.random.default_rng(3))
    m.update(scan)
    assert unexplained(m, corridor_faces, [scan]) <= BOUND
    b = m.compensation
    ends = np.vstack([b[:, :2], b[:, 2:]])
    assert np.hypot(*(ends - origin).T).min() > 5.0
    y = np.linspace(0.2, 1.8, 9)
    arc = np.column_stack([origin[0] + np.sqrt(100 - (y - origin[1]) ** 2), y])
    assert distance_to_segments(arc, b).max() < 0.05
    for wall_y in (0.0, 2.0):
        assert len(m.lines[(np.abs(m.lines[:, 1] - wall_y) < 0.03) & (np.abs(m.lines[:, 3] - wall_y) < 0.03)]) == 1


def test_compensation_closes_the_area_after_many_scans(room):
    rng = np.random.default_rng(4)
    m, scans = LineMap(), []
    for x, y, yaw in [(1.0, 1.0, 0.0), (3.0, 2.0, 1.0), (5.0, 3.0, 2.0), (2.5, 3.6, -1.0), (0.5, 3.0, 0.5)]:
        scans.append(synthetic_scan(room, (x, y, yaw), sigma=0.01, rng=rng))
        m.update(scans[-1])
        assert unexplained(m, room, scans) <= BOUND


def test_compensation_cells_cut_b_into_short_pieces(room):
    m = LineMap()
    m.update(synthetic_scan(room, (2.5, 2.0, 0.3), sigma=0.01, rng=np.random.default_rng(1)))
    centres, lengths = m.compensation_cells(0.2)
    assert lengths.max() <= 0.2 + 1e-9
    assert lengths.sum() == pytest.approx(segment_lengths(m.compensation).sum())
    assert distance_to_segments(centres, m.compensation).max() < 1e-9


def test_cut_segments_by_hand():
    centres, lengths, segment = cut_segments(np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.1]]), 0.4)
    assert np.allclose(lengths, [1 / 3, 1 / 3, 1 / 3, 0.1]) and segment.tolist() == [0, 0, 0, 1]
    assert np.allclose(centres, [[1 / 6, 0], [0.5, 0], [5 / 6, 0], [0, 0.05]])


def test_uncovered_pieces_of_edges_against_brute_force():
    """_complement: the parts of [0, 1] on each edge outside its covered intervals, ordered by edge
    and start, whether or not the intervals come sorted; checked against a dense sampling."""
    from ffs_bullet.mapping.compensation import _complement

    rng = np.random.default_rng(3)
    for trial in range(40):
        n_edges = int(rng.integers(1, 8))
        k = int(rng.integers(0, 12))
        edge = np.sort(rng.integers(0, n_edges, k))
        lo = rng.uniform(-0.2, 1.0, k).round(2)  # rounded: equal starts and touching intervals occur
        hi = np.minimum(lo + rng.uniform(0.01, 0.6, k).round(2), 1.0)
        lo = np.maximum(lo, 0.0)
        if trial % 2:  # intervals already by start within each edge
            order = np.lexsort((lo, edge))
            edge, lo, hi = edge[order], lo[order], hi[order]
        pe, t0, t1 = _complement(n_edges, edge, lo, hi)
        assert np.all((np.diff(pe) > 0) | ((np.diff(pe) == 0) & (np.diff(t0) >= 0)))
        s = (np.arange(2000) + 0.5) / 2000
        for e in range(n_edges):
            covered = ((s[:, None] >= lo[edge == e]) & (s[:, None] <= hi[edge == e])).any(axis=1)
            mine = (pe == e)
            uncovered = ((s[:, None] > t0[mine]) & (s[:, None] < t1[mine])).any(axis=1)
            assert np.array_equal(uncovered, ~covered), (trial, e)
