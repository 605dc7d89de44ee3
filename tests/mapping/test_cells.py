"""Cells of S_k on a grid anchored at the world origin: ids are stable and decode exactly."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from ffs_bullet.errors import InputError
from ffs_bullet.mapping import LineMap, MappingConfig, cell_centres, cell_ids, cell_indices, synthetic_scan

POSES = [(1.0, 1.0, 0.0), (3.0, 2.0, 1.0), (5.0, 3.0, 2.0), (2.5, 3.6, -1.0), (0.5, 3.0, 0.5), (4.0, 1.0, 3.0)]


def test_ids_round_trip_and_sort_like_indices():
    rng = np.random.default_rng(0)
    i = np.concatenate([rng.integers(-2**31, 2**31, 500), [-2**31, 2**31 - 1, 0, -1]])
    j = np.concatenate([rng.integers(-2**31, 2**31, 500), [2**31 - 1, -2**31, -1, 0]])
    ids = cell_ids(i, j)
    assert ids.dtype == np.int64
    ii, jj = cell_indices(ids)
    assert np.array_equal(ii, i) and np.array_equal(jj, j)
    assert np.array_equal(np.argsort(ids, kind="stable"), np.lexsort((j, i)))
    assert cell_centres(cell_ids([0, -1], [0, 2]), 0.5).tolist() == [[0.25, 0.25], [-0.25, 1.25]]


def brute_force_cells(area, size):
    x0, y0, x1, y1 = area.bounds
    i = np.arange(np.floor(x0 / size) - 1, np.ceil(x1 / size) + 1)
    j = np.arange(np.floor(y0 / size) - 1, np.ceil(y1 / size) + 1)
    ii, jj = np.meshgrid(i, j, indexing="ij")
    centres = np.column_stack([(ii.ravel() + 0.5) * size, (jj.ravel() + 0.5) * size])
    inside = shapely.contains_xy(area, centres[:, 0], centres[:, 1])
    near = shapely.distance(area.boundary, shapely.points(centres)) < 2 * MappingConfig().area_tolerance + 1e-9
    return set(cell_ids(ii.ravel(), jj.ravel())[inside & ~near].tolist()), set(
        cell_ids(ii.ravel(), jj.ravel())[near].tolist())


@pytest.mark.parametrize("shift", [(0.0, 0.0), (-10.3, -7.1)])
def test_cells_are_the_grid_cells_whose_centres_lie_in_s(room, shift):
    faces = room + np.array([*shift, *shift])
    m = LineMap()
    rng = np.random.default_rng(1)
    for x, y, yaw in POSES:
        m.update(synthetic_scan(faces, (x + shift[0], y + shift[1], yaw), sigma=0.01, rng=rng))
        centres, ids = m.detected_cells(0.2)
        inside, near = brute_force_cells(m.detected, 0.2)
        got = set(ids.tolist())
        assert inside <= got and got - inside <= near
        assert np.allclose(cell_centres(ids, 0.2), centres)
        assert np.all(np.diff(ids) > 0)


def test_ids_are_stable_across_updates(room):
    m = LineMap()
    rng = np.random.default_rng(2)
    previous = {}
    for x, y, yaw in POSES:
        m.update(synthetic_scan(room, (x, y, yaw), sigma=0.01, rng=rng))
        centres, ids = m.detected_cells(0.25)
        now = dict(zip(ids.tolist(), map(tuple, centres.tolist())))
        assert all(now[k] == v for k, v in previous.items())  # S_k only grows: no cell is lost or moved
        previous = now
    assert len(previous) > 300


def test_incremental_and_rebuilt_rasters_agree(room):
    """A size asked after every update, one asked only at the end (rebuilt from S_k) and one
    asked again after falling out of the recent-scan window give the same cells."""
    rng = np.random.default_rng(3)
    m = LineMap()
    m.detected_cells(0.3)
    for k in range(12):
        m.update(synthetic_scan(room, POSES[k % len(POSES)], sigma=0.01, rng=rng))
        m.detected_cells(0.2)
    inc = m.detected_cells(0.2)[1]
    stale = m.detected_cells(0.3)[1]
    fresh = m.detected_cells(0.15)[1]
    inside, near = brute_force_cells(m.detected, 0.2)
    assert inside <= set(inc.tolist()) and set(inc.tolist()) - inside <= near
    for ids, size in ((stale, 0.3), (fresh, 0.15)):
        inside, near = brute_force_cells(m.detected, size)
        assert inside <= set(ids.tolist()) and set(ids.tolist()) - inside <= near


def test_results_are_read_only_and_sizes_are_checked(room):
    m = LineMap()
    m.update(synthetic_scan(room, (2.0, 2.0, 0.0)))
    centres, ids = m.detected_cells(0.2)
    with pytest.raises(ValueError):
        ids[0] = 1
    for bad in (0.0, -0.2, float("nan"), "0.2", True):
        with pytest.raises(InputError, match="size"):
            m.detected_cells(bad)


def test_the_listed_cells_follow_the_raster_as_areas_are_added():
    """The ids and centres a grid keeps as cells are marked equal a listing of its raster."""
    from ffs_bullet.mapping.cells import CellGrid

    rng = np.random.default_rng(5)
    grid = CellGrid(0.2)
    for _ in range(8):
        c, r = rng.uniform(-5, 5, 2), rng.uniform(0.3, 3.0)
        grid.add((c[0] - r, c[1] - r, c[0] + r, c[1] + r), lambda xy, c=c, r=r: np.hypot(*(xy - c).T) < r)
        centres, ids = grid.cells()
        ii, jj = np.nonzero(grid.mask)
        i, j = ii + grid.i0, jj + grid.j0
        assert np.array_equal(ids, cell_ids(i, j))
        assert np.array_equal(centres, np.column_stack([(i + 0.5) * 0.2, (j + 0.5) * 0.2]))
    assert len(ids) > 100


def test_insert_sorted_merges_in_order():
    from ffs_bullet.mapping.cells import insert_sorted

    rng = np.random.default_rng(6)
    ids = np.unique(rng.integers(0, 1000, 300))
    new = np.setdiff1d(np.unique(rng.integers(-10, 1010, 100)), ids)
    merged, at, old = insert_sorted(ids, new)
    assert np.array_equal(merged, np.union1d(ids, new))
    assert np.array_equal(merged[at], new) and np.array_equal(merged[old], ids)
