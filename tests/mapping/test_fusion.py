"""Fusion: the same wall seen again refits one line; the map stays bounded over long sequences."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from ffs_bullet.mapping import LineMap, MappingConfig, synthetic_scan
from ffs_bullet.mapping.fusion import LineStore
from ffs_bullet.mapping.geometry import cross, prefix_moments, segment_lengths


def wall_points(x0, x1, y, n=50):
    return np.column_stack([np.linspace(x0, x1, n), np.full(n, y)])


def wall_segment(x0, x1, y, n=50):
    """Moments and end points of ``n`` points along y = ``y`` from x0 to x1."""
    return prefix_moments(wall_points(x0, x1, y, n))[-1][None], np.array([[x0, y, x1, y]])


def lines_on(lines, y, tol=0.05):
    return lines[(np.abs(lines[:, 1] - y) < tol) & (np.abs(lines[:, 3] - y) < tol)]


def test_overlapping_collinear_segments_become_one_refitted_line():
    """The merged line is the total-least-squares fit of all 100 points, spanning both."""
    store = LineStore(MappingConfig())
    store.add(*wall_segment(0.0, 3.0, 1.00))
    ids = store.add(*wall_segment(2.0, 5.0, 1.02))
    assert len(store) == 1 and ids.tolist() == [0]
    pts = np.vstack([wall_points(0.0, 3.0, 1.00), wall_points(2.0, 5.0, 1.02)])
    centre = pts.mean(axis=0)
    direction = np.linalg.svd(pts - centre)[2][0]
    ends = store.ends[0].reshape(2, 2)
    assert np.abs(cross(direction, ends - centre)).max() < 1e-9  # on the fitted line
    expected = np.sort((np.array([[0.0, 1.0], [5.0, 1.02]]) - centre) @ direction)
    assert np.sort((ends - centre) @ direction) == pytest.approx(expected, abs=1e-6)
    assert store.moments[0, 0] == 100


@pytest.mark.parametrize("second, merged", [
    ((3.05, 5.0, 1.0), True),  # a 5 cm gap: one wall
    ((3.5, 5.0, 1.0), False),  # a 0.5 m gap: a doorway between two walls
    ((0.5, 2.5, 1.3), False),  # parallel, 0.3 m behind: a door recess
])
def test_what_merges(second, merged):
    store = LineStore(MappingConfig())
    store.add(*wall_segment(0.0, 3.0, 1.0))
    store.add(*wall_segment(*second))
    assert len(store) == (1 if merged else 2)


def test_a_segment_bridging_two_lines_joins_them():
    store = LineStore(MappingConfig())
    store.add(*wall_segment(0.0, 2.0, 0.0))
    store.add(*wall_segment(3.0, 5.0, 0.0))
    assert len(store) == 2
    store.add(*wall_segment(1.5, 3.5, 0.0))
    assert len(store) == 1


def test_perpendicular_walls_stay_apart():
    store = LineStore(MappingConfig())
    store.add(*wall_segment(0.0, 2.0, 0.0))
    x = np.zeros(20)
    y = np.linspace(0.0, 2.0, 20)
    store.add(prefix_moments(np.column_stack([x, y]))[-1][None], np.array([[0, 0, 0, 2.0]]))
    assert len(store) == 2


def test_same_wall_seen_from_two_poses_is_one_line(room):
    m = LineMap()
    m.update(synthetic_scan(room, (1.5, 1.0, 0.0), sigma=0.01, rng=np.random.default_rng(1)))
    m.update(synthetic_scan(room, (4.5, 3.0, 1.0), sigma=0.01, rng=np.random.default_rng(2)))
    bottom = lines_on(m.lines, 0.0)
    assert len(bottom) == 1
    assert segment_lengths(bottom)[0] == pytest.approx(6.0, abs=0.1)
    assert len(m.lines) <= len(room)


def test_line_count_stays_bounded_over_a_long_sequence(room):
    """200 scans from random poses (with pose jitter of 1 cm / 0.2 degree): the map stops
    growing, each wall is one line, and the fused lines keep their accuracy."""
    rng = np.random.default_rng(3)
    m = LineMap()
    counts, vertices = [], []
    for _ in range(200):
        pose = (rng.uniform(0.5, 5.5), rng.uniform(0.5, 3.5), rng.uniform(-math.pi, math.pi))
        scan = synthetic_scan(room, pose, sigma=0.01, rng=rng)
        believed = (pose[0] + rng.normal(0, 0.01), pose[1] + rng.normal(0, 0.01), pose[2] + rng.normal(0, 0.0035))
        m.update(type(scan)(origin=believed, angles=scan.angles, ranges=scan.ranges, hit=scan.hit,
                            max_range=scan.max_range))
        counts.append(len(m.lines))
        vertices.append(shapely.get_num_coordinates(m.detected))
    assert max(counts[100:]) <= len(room) + 2
    assert max(vertices[100:]) <= 1.3 * max(vertices[:100]) + 64  # S_k does not grow with the scan count
    assert counts[-1] <= min(counts[99], len(room))
    assert len(lines_on(m.lines, 0.0)) == 1 and len(lines_on(m.lines, 4.0)) == 2  # the doorway stays open
    assert m.line_support.sum() > 100 * 200


def test_max_lines_keeps_the_best_supported():
    store = LineStore(MappingConfig(max_lines=2))
    store.add(*wall_segment(0.0, 2.0, 0.0, n=10))
    store.add(*wall_segment(0.0, 2.0, 1.0, n=30))
    ids = store.add(*wall_segment(0.0, 2.0, 2.0, n=20))
    assert len(store) == 2
    assert sorted(store.moments[:, 0].tolist()) == [20, 30]
    assert ids.tolist() == [1]


def drive_back_and_forth(plan, scans):
    """Line counts and S_k's vertex counts after each of ``scans`` scans taken driving the
    corridors of ``plan`` (steinman6) back and forth, 88 poses a way, with pose noise 0.1 m."""
    from ffs_bullet.mapping.geometry import boundary_edges

    faces = boundary_edges(plan.wall_area)[0]
    path = [(x, 1.1) for x in np.arange(1.0, 29.5, 0.5)] + [(29.7, y) for y in np.arange(1.5, 17.0, 0.5)]
    rng = np.random.default_rng(7)
    m = LineMap()
    lines, vertices = [], []
    for k in range(scans):
        x, y = path[k % len(path)] if (k // len(path)) % 2 == 0 else path[-1 - k % len(path)]
        pose = (x + rng.normal(0, 0.1), y + rng.normal(0, 0.1), rng.uniform(-math.pi, math.pi))
        m.update(synthetic_scan(faces, pose, sigma=0.01, rng=rng))
        lines.append(len(m.lines))
        vertices.append(shapely.get_num_coordinates(m.detected))
    return lines, vertices


def test_map_size_levels_off_after_one_round_trip(steinman6):
    """400 scans: once the robot has been there and back (176 scans), more scans of the same walls
    add no lines and S_k's vertices stay bounded (the slow test below runs 3,000)."""
    lines, vertices = drive_back_and_forth(steinman6, 400)
    assert max(lines[176:]) <= lines[175] + 3
    assert max(vertices[176:]) <= 1.3 * max(vertices[:176]) + 64


@pytest.mark.slow
def test_map_size_stays_bounded_over_thousands_of_scans(steinman6):
    """3,000 scans driving steinman6's corridors back and forth: lines and S_k's vertices level off."""
    lines, vertices = drive_back_and_forth(steinman6, 3000)
    assert max(lines[500:]) <= lines[499] + 3
    assert max(vertices[500:]) <= 1.3 * max(vertices[:500]) + 64
