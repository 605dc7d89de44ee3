"""The localizer's own map: the laser points it accepted, gathered in a grid of local lines.

Each cell (side ``cell`` m) keeps the moments of the points that fell in it (count, sums of x,
y, x^2, xy, y^2, relative to the map's origin, the first point's cell), so adding a scan costs
one pass over its points and the memory is bounded by the area seen, not by the number of
scans. A cell's line is the total-least-squares fit of the points of its 3 x 3 neighbourhood
(whose moments each cell keeps too), refitted whenever a point lands in that neighbourhood; a
cell whose fit is straight (RMS
residual at most ``line_residual`` m, and at least three times as long as wide) has a line,
the others (corners, clutter too sparse to fit, spots seen by one beam) have none. A line's
normal points to the side its points were seen from (each cell sums the unit vectors from its
points back to the laser), so the two faces of a thin wall are two lines facing apart, and a
point seen from one side never pairs with the face seen from the other (:meth:`GridMap.nearest`).

Correspondences come from KD-trees (:class:`scipy.spatial.cKDTree`) of the cells' centres: one
over the cells up to the last rebuild and one over the cells added since, rebuilt when they
change; the large one is rebuilt once the new cells are a quarter of it, so adding a scan
costs a small tree, not a rebuild of the whole map.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..mapping.geometry import MOMENTS, fit_moments

_SHIFT = 1 << 21  # cell keys: (i + 2^20) * 2^21 + (j + 2^20); |i|, |j| < 2^20 cells
_OFFSET = 1 << 20
_NEIGHBOURS = np.array([di * _SHIFT + dj for di in (-1, 0, 1) for dj in (-1, 0, 1)], dtype=np.int64)
#: How much longer than wide (ratio of the spreads' variances) a neighbourhood must be to be a line.
ELONGATION = 9.0
#: The large tree is rebuilt when the cells added since its build reach this share of it.
REBUILD_SHARE = 0.25


class GridMap:
    """Laser points in cells of ``cell`` m, and the lines of the straight cells (module doc).

    Cells are numbered in the order they were first seen; ``normals`` (n, 2), ``offsets`` (n,)
    (m; the line is ``normal . p = offset`` in world coordinates) and ``straight`` (n,) are
    per cell."""

    def __init__(self, cell: float, line_residual: float):
        self.cell = float(cell)
        self.line_residual = float(line_residual)
        self.origin: np.ndarray | None = None
        self.keys = np.empty(0, dtype=np.int64)
        self.moments = np.empty((0, MOMENTS))
        self.views = np.empty((0, 2))  # sum of the unit vectors from each cell's points to the laser
        self.block = np.empty((0, MOMENTS))  # the moments of each cell's 3 x 3 neighbourhood
        self.normals = np.empty((0, 2))
        self.offsets = np.empty(0)
        self.straight = np.empty(0, dtype=bool)
        self._sorted_keys = np.empty(0, dtype=np.int64)
        self._sorted = np.empty(0, dtype=np.int64)  # cell numbers in the order of their keys
        self._trees: list[tuple[cKDTree, int]] = []  # (tree, first cell) over consecutive cells
        self._indexed = 0

    def __len__(self) -> int:
        return len(self.keys)

    def add(self, points: np.ndarray, origin) -> None:
        """Gather world-frame points (n, 2) in m, seen from the laser at ``origin`` (x, y in m),
        into their cells and refit the lines near them."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if not len(points):
            return
        view = np.asarray(origin[:2], dtype=float) - points
        view /= np.maximum(np.hypot(view[:, 0], view[:, 1]), 1e-9)[:, None]
        if self.origin is None:
            self.origin = np.floor(points[0] / self.cell) * self.cell
        local = points - self.origin
        ij = np.floor(local / self.cell).astype(np.int64) + _OFFSET
        inside = ((ij >= 0) & (ij < 2 * _OFFSET)).all(axis=1)  # beyond the grid's extent: not mapped
        local, ij, view = local[inside], ij[inside], view[inside]
        x, y = local[:, 0], local[:, 1]
        terms = np.column_stack([np.ones_like(x), x, y, x * x, x * y, y * y, view])
        new, inverse = np.unique(ij[:, 0] * _SHIFT + ij[:, 1], return_inverse=True)
        sums = np.zeros((len(new), MOMENTS + 2))
        np.add.at(sums, inverse, terms)
        sums, views = sums[:, :MOMENTS], sums[:, MOMENTS:]
        old = len(self.keys)
        cells = self._find(new)
        unseen = cells < 0
        if unseen.any():
            cells[unseen] = self._create(new[unseen])
        self.moments[cells] += sums
        self.views[cells] += views
        near = self._find((new[None, :] + _NEIGHBOURS[:, None]).ravel()).reshape(len(_NEIGHBOURS), -1)
        for ring in near:  # the new points' sums into the blocks of the cells around them (each once)
            had = (ring >= 0) & (ring < old)
            self.block[ring[had]] += sums[had]
        fresh = np.arange(old, len(self.keys))
        if len(fresh):  # a new cell's block: the moments of the cells around it, this scan's included
            around = self._find((self.keys[fresh][:, None] + _NEIGHBOURS[None, :]).ravel()).reshape(-1, 9)
            self.block[fresh] = np.where((around >= 0)[:, :, None], self.moments[np.maximum(around, 0)],
                                         0.0).sum(axis=1)
        touched = np.unique(near[(near >= 0) & (near < old)])
        self._refit(np.concatenate([touched, fresh]))

    def _create(self, keys: np.ndarray) -> np.ndarray:
        """New empty cells of ``keys`` (sorted, none of them known); returns their numbers."""
        first, k = len(self.keys), len(keys)
        cells = first + np.arange(k)
        self.keys = np.concatenate([self.keys, keys])
        for name, width in (("moments", MOMENTS), ("views", 2), ("block", MOMENTS), ("normals", 2)):
            setattr(self, name, np.concatenate([getattr(self, name), np.zeros((k, width))]))
        self.offsets = np.concatenate([self.offsets, np.zeros(k)])
        self.straight = np.concatenate([self.straight, np.zeros(k, dtype=bool)])
        at = np.searchsorted(self._sorted_keys, keys)
        self._sorted_keys = np.insert(self._sorted_keys, at, keys)
        self._sorted = np.insert(self._sorted, at, cells)
        self._index(first)
        return cells

    def nearest(self, points: np.ndarray, max_distance: float) -> np.ndarray:
        """The straight cell whose centre is nearest each world-frame point (n, 2), or -1 where
        the nearest cell within ``max_distance`` (m) is not straight or there is none."""
        best = np.full(len(points), np.inf)
        cell = np.full(len(points), -1, dtype=np.int64)
        if not self._trees:
            return cell
        for tree, first in self._trees:
            dist, idx = tree.query(points, k=1, distance_upper_bound=max_distance)
            closer = dist < best
            best[closer], cell[closer] = dist[closer], idx[closer] + first
        found = cell >= 0
        cell[found & ~self.straight[np.maximum(cell, 0)]] = -1
        return cell

    def _find(self, keys: np.ndarray) -> np.ndarray:
        """Cell numbers of ``keys`` (-1 where there is no such cell)."""
        if not len(self.keys):
            return np.full(len(keys), -1, dtype=np.int64)
        at = np.minimum(np.searchsorted(self._sorted_keys, keys), len(self.keys) - 1)
        return np.where(self._sorted_keys[at] == keys, self._sorted[at], -1)

    def _index(self, first_new: int) -> None:
        """Trees over the cells' centres after cells from ``first_new`` on were added."""
        if len(self.keys) - self._indexed > REBUILD_SHARE * self._indexed:
            self._trees, self._indexed = [], len(self.keys)
            self._trees.append((cKDTree(self._centres(0, self._indexed)), 0))
        else:
            self._trees = self._trees[:1]
            self._trees.append((cKDTree(self._centres(self._indexed, len(self.keys))), self._indexed))

    def _centres(self, start: int, stop: int) -> np.ndarray:
        keys = self.keys[start:stop]
        ij = np.column_stack([keys // _SHIFT, keys % _SHIFT]) - _OFFSET
        return (ij + 0.5) * self.cell + self.origin

    def _refit(self, cells: np.ndarray) -> None:
        """Refit the lines of ``cells`` from the moments of their 3 x 3 neighbourhoods."""
        block = self.block[cells]
        centre, direction, residual = fit_moments(block)
        spread = (block[:, 3] + block[:, 5]) / block[:, 0] - (centre ** 2).sum(axis=1)  # both variances' sum
        self.straight[cells] = ((block[:, 0] >= 4) & (residual <= self.line_residual ** 2)
                                & (spread - residual >= ELONGATION * residual))
        normals = np.column_stack([-direction[:, 1], direction[:, 0]])
        normals *= np.where(np.einsum("ij,ij->i", normals, self.views[cells]) < 0, -1.0, 1.0)[:, None]
        self.normals[cells] = normals
        self.offsets[cells] = np.einsum("ij,ij->i", normals, centre + self.origin)
