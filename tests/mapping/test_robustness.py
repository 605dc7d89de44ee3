"""Degenerate and faulty scans: no crash, valid geometry, nothing invented."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import shapely

from ffs_bullet.errors import InputError
from ffs_bullet.mapping import LineMap, synthetic_scan
from ffs_bullet.mapping.beams import clean_beams, fill_dropouts
from ffs_bullet.observation import LaserScan

ANGLES = -math.pi + 2 * math.pi / 360 * np.arange(360)


def scan(ranges, hit, angles=ANGLES, origin=(1.0, 2.0, 0.3)):
    return LaserScan(origin=origin, angles=np.asarray(angles, float), ranges=np.asarray(ranges, float),
                     hit=np.asarray(hit, bool), max_range=10.0)


def check(m: LineMap):
    """The map's pieces are well-formed, and its line of sight agrees with shapely's: a target is
    visible exactly when the segment to it crosses no line of L_k."""
    assert m.detected.is_valid and m.detected.geom_type in ("Polygon", "MultiPolygon")
    assert m.lines.shape[1:] == (4,) and np.isfinite(m.lines).all()
    assert m.compensation.shape[1:] == (4,) and np.isfinite(m.compensation).all()
    centres, ids = m.detected_cells(0.2)
    assert len(centres) == len(ids)
    c, lengths = m.compensation_cells(0.2)
    assert len(c) == len(lengths)
    p = np.array([1.0, 2.0])
    targets = np.array([[0.0, 0.0], [3.0, 3.0], [1.0, 5.5], [-3.0, 2.0], [5.0, 2.1]])
    walls = shapely.multilinestrings([[line[:2], line[2:]] for line in m.lines]) if len(m.lines) else None
    expected = [walls is None or not shapely.LineString([p, t]).intersects(walls) for t in targets]
    assert m.visible_from(p, targets).tolist() == expected


def test_all_beams_at_max_range_see_a_disc_closed_by_compensation():
    m = LineMap()
    m.update(scan(np.full(360, 10.0), np.zeros(360)))
    check(m)
    assert len(m.lines) == 0
    assert m.detected.area == pytest.approx(math.pi * 100, rel=0.01)
    b = m.compensation
    assert np.hypot(b[:, 0] - 1.0, b[:, 1] - 2.0).min() > 9.9
    assert np.hypot(*(b[:, 2:] - b[:, :2]).T).sum() == pytest.approx(2 * math.pi * 10, rel=0.01)


def two_discs(radius):
    """The area (m^2) two scans from (1, 2) and (1.5, 2) see when every beam ends at ``radius``."""
    return shapely.Point(1.0, 2.0).buffer(radius, 256).union(shapely.Point(1.5, 2.0).buffer(radius, 256)).area


def test_a_laser_touching_everything_sees_nothing():
    m = LineMap()
    m.update(scan(np.zeros(360), np.ones(360)))
    m.update(scan(np.zeros(360), np.ones(360), origin=(1.5, 2.0, 0.0)))
    check(m)
    assert m.detected.area < 1e-4 and len(m.lines) == 0 and len(m.compensation) == 0


def test_a_single_hit_makes_no_line_and_the_rest_is_open():
    one = np.arange(360) == 7
    m = LineMap()
    m.update(scan(np.where(one, 2.0, 10.0), one))
    m.update(scan(np.where(one, 2.0, 10.0), one, origin=(1.5, 2.0, 0.0)))
    check(m)
    assert len(m.lines) == 0
    assert 0.95 * two_discs(10.0) < m.detected.area <= 1.001 * two_discs(10.0)  # minus the beam's notch
    ends = np.vstack([m.compensation[:, :2], m.compensation[:, 2:]])
    assert np.hypot(*(ends - (1.0, 2.0)).T).max() > 9.9  # the range arc is open (B)


@pytest.mark.parametrize("every_other_lost", [False, True])
def test_a_circle_of_hits_is_a_closed_room(every_other_lost):
    """A circle of hits 3 m around the laser (repeated ranges) is a seen surface all round, also
    when every other return is lost (lost returns between hits are dropouts, not openings)."""
    index = np.arange(360)
    hit = index % 2 == 0 if every_other_lost else np.ones(360, bool)
    ranges = np.where(hit, 3.0, 10.0)
    m = LineMap()
    m.update(scan(ranges, hit))
    m.update(scan(ranges, hit, origin=(1.5, 2.0, 0.0)))
    check(m)
    assert m.detected.area == pytest.approx(two_discs(3.0), rel=0.01)
    assert len(m.compensation) == 0
    assert len(m.lines) > 8
    for line in m.lines:  # each line runs along one of the two circles
        mid = (line[:2] + line[2:]) / 2
        assert min(abs(np.hypot(*(mid - o)) - 3.0) for o in ((1.0, 2.0), (1.5, 2.0))) < 0.1


def test_repeated_and_non_finite_beams_and_few_beams():
    m = LineMap()
    m.update(scan([2.0] * 5, [True] * 5, angles=[0.1] * 5))  # one direction repeated
    m.update(scan([np.nan, 2.0, np.inf, 2.0], [True] * 4, angles=[0.0, 1.0, 2.0, np.nan]))
    m.update(scan([], [], angles=[]))
    version = m.version
    m.update(scan(np.full(360, 5.0), np.ones(360), origin=(np.nan, 0.0, 0.0)))
    check(m)
    assert m.version == version  # a scan from an unknown origin changes nothing
    assert m.detected.area < 1e-4 and len(m.lines) == 0  # one usable beam direction sees no area
    with pytest.raises(InputError, match="scan"):
        m.update(scan([1.0, 2.0], [True], angles=[0.0, 1.0]))


def test_partial_field_of_view(room):
    angles = np.linspace(-2.0, 2.0, 200)
    full = synthetic_scan(room, (3.0, 2.0, 0.5), beams=720)
    ranges = np.interp(angles, full.angles, full.ranges)
    m = LineMap()
    m.update(scan(ranges, ranges < 10.0, angles=angles, origin=(3.0, 2.0, 0.5)))
    check(m)
    assert shapely.Point(3.0, 2.0).distance(m.detected) < 1e-9  # the fan starts at the laser
    assert not m.detected.contains(shapely.Point(1.0, 0.8))  # behind the laser: not seen


def test_faults_do_not_punch_through_walls(room):
    """Single lost returns and spurious short ranges never make S_k larger than the clean scan's
    (a lost return between two hits is a dropout, not an opening) and add no lines."""
    rng = np.random.default_rng(5)
    clean = synthetic_scan(room, (4.0, 1.5, 0.0), sigma=0.01, rng=rng)
    ranges, hit = clean.ranges.copy(), clean.hit.copy()
    lost = np.arange(10, 360, 37)
    lost = lost[clean.hit[lost] & clean.hit[lost - 1] & clean.hit[(lost + 1) % 360]]
    assert len(lost) >= 6
    hit[lost], ranges[lost] = False, 10.0
    short = np.arange(25, 360, 53)
    ranges[short] = rng.uniform(0.1, 0.5, len(short))
    reference, m = LineMap(), LineMap()
    reference.update(clean)
    m.update(LaserScan(origin=clean.origin, angles=clean.angles, ranges=ranges, hit=hit, max_range=10.0))
    check(m)
    assert m.detected.difference(reference.detected.buffer(0.01)).area < 0.005  # slivers at corners
    assert m.detected.area > 0.9 * reference.detected.area
    assert len(m.lines) <= len(reference.lines)


def test_lost_returns_are_read_on_the_surface_and_openings_stay_open():
    # a 6 m x 4 m room with a 1 m doorway in its right wall (x = 6, y in [1.5, 2.5])
    faces = np.array([[0, 0, 6, 0], [6, 0, 6, 1.5], [6, 2.5, 6, 4], [6, 4, 0, 4], [0, 4, 0, 0]], float)
    whole = synthetic_scan(faces, (3.0, 2.0, 0.0))
    door = ~whole.hit  # beams out through the doorway
    assert 10 < door.sum() < 40
    index = np.arange(360)
    near_door = np.convolve(door, np.ones(9), "same") > 0  # a lost return beside the doorway merges with it
    lost = whole.hit & ~near_door & ((index % 7 == 0) | (index % 7 == 1) | (index % 11 == 3))  # runs of 1-3
    faulty = replace(whole, ranges=np.where(lost, 10.0, whole.ranges), hit=whole.hit & ~lost)
    filled = fill_dropouts(clean_beams(faulty), gap=0.5)
    reference = clean_beams(whole)
    assert filled.hit.sum() == reference.hit.sum()  # every lost return is back, the doorway still open
    error = np.abs(filled.ranges - reference.ranges)
    assert error.max() < 0.1  # lost returns at a corner are read on the chord across it
    assert (error < 1e-9).sum() >= len(error) - 4  # on a straight wall, exactly where the beam met it
    m, ref = LineMap(), LineMap()
    m.update(faulty)
    ref.update(whole)
    assert m.detected.bounds[2] > 7.0  # S_k still goes out through the doorway
    # and it is the area the whole scan saw, not spikes through the walls where returns were lost
    assert m.detected.symmetric_difference(ref.detected).area < 0.01 * ref.detected.area



def _dropouts_one_run_at_a_time(beams, gap):
    """fill_dropouts as a loop over the runs of lost returns (the reference for the vectorised one)."""
    hit, n = beams.hit, len(beams.hit)
    ranges, new_hit = beams.ranges.copy(), hit.copy()
    hits = hit.nonzero()[0]
    after = np.concatenate([hits[1:], [hits[0] + n]]) if beams.full else hits[1:]
    for a, b in zip(hits[:len(after)], after):
        p, q = beams.points[a], beams.points[b % n]
        if not (1 < b - a <= 4 and math.dist(p, q) < gap):
            continue
        for k in range(a + 1, b):
            d = beams.directions[k % n]
            chord = q - p
            denominator = d[0] * chord[1] - d[1] * chord[0]
            t = ((p[0] - beams.origin[0]) * chord[1] - (p[1] - beams.origin[1]) * chord[0]) / denominator \
                if denominator else math.inf
            if math.isfinite(t) and 0 < t <= beams.max_range:
                ranges[k % n], new_hit[k % n] = t, True
    return ranges, new_hit


@pytest.mark.parametrize("seed", range(6))
def test_lost_returns_are_filled_as_one_run_at_a_time_would(seed):
    rng = np.random.default_rng(seed)
    faces = np.array([[0, 0, 6, 0], [6, 0, 6, 4], [6, 4, 0, 4], [0, 4, 0, 0]], float)
    whole = synthetic_scan(faces, (3.0 + rng.uniform(-1, 1), 2.0 + rng.uniform(-1, 1), rng.uniform(-3, 3)))
    lost = rng.random(360) < 0.25  # runs of every length, some across the scan's wrap
    lost[[0, 359]] = seed % 2 == 0
    faulty = replace(whole, ranges=np.where(lost, 10.0, whole.ranges), hit=whole.hit & ~lost)
    beams = clean_beams(faulty)
    filled = fill_dropouts(beams, gap=0.5)
    ranges, hit = _dropouts_one_run_at_a_time(beams, 0.5)
    assert (filled.hit != beams.hit).any()
    assert np.array_equal(filled.hit, hit)
    assert np.array_equal(filled.ranges, ranges)
