"""Walls seen but not mapped as lines close the belief's grid: a corridor's walls seen at grazing
incidence, and not a doorway seen through."""

from __future__ import annotations

import numpy as np

from ffs_bullet.controllers.bayes.grid import END_SLACK, line_cells, map_layers, window_around
from ffs_bullet.controllers.bayes.surfaces import _runs, surface_cells
from ffs_bullet.mapping import LineMap, synthetic_scan
from ffs_bullet.vectors import nearest_segment_distance

# A corridor 2.2 m wide and 40 m long, closed at both ends.
CORRIDOR = np.array([[0, 0, 40, 0], [40, 0, 40, 2.2], [40, 2.2, 0, 2.2], [0, 2.2, 0, 0]], dtype=float)


def scanned(faces, poses) -> LineMap:
    m = LineMap()
    for pose in poses:
        m.update(synthetic_scan(faces, pose))
    return m


def test_a_corridor_wall_seen_at_grazing_incidence_closes_the_grid_where_no_line_was_mapped():
    poses = [(x, 1.8, 0.0) for x in (19.5, 20.0, 20.5)]  # 0.4 m from the upper wall
    m = scanned(CORRIDOR, poses)
    w = window_around(m.detected.bounds, 0.4, 4.0)
    lines = line_cells(w, m.lines)
    surfaces = surface_cells(w, m, END_SLACK)
    c = w.centres
    # the upper wall's hits, from the scans themselves: where the laser saw it
    hits = np.vstack([synthetic_scan(CORRIDOR, p).hit_points() for p in poses])
    seen = hits[np.abs(hits[:, 1] - 2.2) < 0.01, 0]
    wall_row = (c[:, 1] > 2.0) & (c[:, 1] < 2.4)
    along = wall_row & (c[:, 0] > seen.min() + 0.4) & (c[:, 0] < seen.max() - 0.4)
    assert (lines | surfaces)[along].all()
    assert (surfaces & ~lines)[along].sum() >= 10  # metres of wall that the lines alone leave open
    # nothing is closed away from a wall
    assert (nearest_segment_distance(c[surfaces], CORRIDOR) < 0.4 * 0.75).all()
    # so the frontier is where the views ended in the open, down the corridor, not along its sides
    layers = map_layers(w, m, np.array(poses[1][:2]), clearance=0.22)
    front = c[layers.frontier]
    assert len(front) and (np.abs(front[:, 0] - 20.0) > 8.0).all()


def test_a_doorway_seen_through_stays_open():
    # a wall at y = 3 with a 0.9 m doorway at x in [4.55, 5.45] onto a room 4 m deep, seen from
    # a room below it, in front of the doorway and from either side
    faces = np.array([[0, 0, 10, 0], [10, 0, 10, 3], [10, 3, 5.45, 3], [5.45, 3, 5.45, 3.15], [5.45, 3.15, 10, 3.15],
                      [10, 3.15, 10, 7], [10, 7, 0, 7], [0, 7, 0, 3.15], [0, 3.15, 4.55, 3.15],
                      [4.55, 3.15, 4.55, 3], [4.55, 3, 0, 3], [0, 3, 0, 0]], dtype=float)
    poses = [(2.0, 1.5, 0.0), (5.0, 1.5, 0.0), (8.0, 1.5, 0.0), (5.0, 2.4, 0.0)]
    m = scanned(faces, poses)
    w = window_around(m.detected.bounds, 0.4, 2.0)
    layers = map_layers(w, m, np.array([5.0, 1.5]), clearance=0.22)
    assert layers.reachable[w.cell_of(np.array([[5.0, 3.1], [5.0, 5.0], [8.0, 6.0]]))].all()


def test_runs_join_consecutive_pieces_of_one_ring_and_close_over_its_end():
    kept = np.array([True, True, False, True, True, True, False, True, False, True])
    ring = np.array([0, 0, 0, 0, 0, 1, 1, 1, 2, 2])
    label = _runs(kept, ring)
    assert label[0] == label[1] == label[3] == label[4]  # ring 0's last run goes on over its start
    assert label[5] == label[7] != label[0]  # ring 1 likewise, its own run
    assert label[9] not in (label[0], label[5])  # ring 2 starts with a gap: nothing to join
    assert len({label[i] for i in np.flatnonzero(kept)}) == 3
