"""Square cells anchored at the world origin, and the pieces of B_k (paper eqs. 8-13).

Cell (i, j) of side ``size`` covers [i size, (i + 1) size) x [j size, (j + 1) size) (m); its id
is ``i * 2**32 + (j + 2**31)`` as int64, so ids sort like (i, j) and decode exactly for
|i|, |j| < 2**31.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from .geometry import columns, segment_lengths, trues

_J_OFFSET = 1 << 31
_J_MASK = (1 << 32) - 1


def cell_ids(i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Ids (int64) of cells with grid indices ``i``, ``j``."""
    return (np.asarray(i, dtype=np.int64) << 32) + (np.asarray(j, dtype=np.int64) + _J_OFFSET)


def cell_indices(ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Grid indices (i, j) of cell ``ids``."""
    ids = np.asarray(ids, dtype=np.int64)
    return ids >> 32, (ids & _J_MASK) - _J_OFFSET


def insert_sorted(ids: np.ndarray, new: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``ids`` (ascending) with ``new`` (ascending, none of them in ``ids``) merged in order;
    also the places the new ones took in it and a mask of the places the old ones kept."""
    at = ids.searchsorted(new) + np.arange(len(new))
    old = trues(len(ids) + len(new))
    old[at] = False
    out = np.empty(len(old), dtype=ids.dtype)
    out[at], out[old] = new, ids
    return out, at, old


def cell_centres(ids: np.ndarray, size: float) -> np.ndarray:
    """Centres (n, 2) in m of the cells ``ids`` of side ``size`` (m)."""
    i, j = cell_indices(ids)
    return np.column_stack([(i + 0.5) * size, (j + 0.5) * size])


class CellGrid:
    """Which cells of side ``size`` (m) have their centre in a growing area: a boolean raster
    that grows to cover what it is given."""

    def __init__(self, size: float):
        self.size = float(size)
        self.mask = np.zeros((0, 0), dtype=bool)
        self.i0 = self.j0 = 0
        # the marked cells' ids (ascending) and their centres' x and y, kept up to date by :meth:`add`
        self._ids = np.empty(0, dtype=np.int64)
        self._x = self._y = np.empty(0)
        self._listed = True

    def _window(self, bounds) -> tuple[slice, slice, np.ndarray] | None:
        """Index ranges of the cells whose centres lie in ``bounds`` (the raster grown to hold them)."""
        xmin, ymin, xmax, ymax = bounds
        s = self.size
        i_lo, i_hi = math.ceil(xmin / s - 0.5), math.floor(xmax / s - 0.5)
        j_lo, j_hi = math.ceil(ymin / s - 0.5), math.floor(ymax / s - 0.5)
        if i_lo > i_hi or j_lo > j_hi:
            return None
        self._grow(i_lo, i_hi, j_lo, j_hi)
        si = slice(i_lo - self.i0, i_hi - self.i0 + 1)
        sj = slice(j_lo - self.j0, j_hi - self.j0 + 1)
        return si, sj, np.array([i_lo, j_lo])

    def _grow(self, i_lo: int, i_hi: int, j_lo: int, j_hi: int) -> None:
        """Grow the raster, with a margin, to hold cells i_lo..i_hi x j_lo..j_hi off its rim."""
        ni, nj = self.mask.shape
        if ni and i_lo > self.i0 and j_lo > self.j0 and i_hi < self.i0 + ni - 1 and j_hi < self.j0 + nj - 1:
            return
        pad = 16
        lo_i = min(i_lo, self.i0) - pad if ni else i_lo - pad
        lo_j = min(j_lo, self.j0) - pad if nj else j_lo - pad
        hi_i = max(i_hi, self.i0 + ni - 1) + pad if ni else i_hi + pad
        hi_j = max(j_hi, self.j0 + nj - 1) + pad if nj else j_hi + pad
        grown = np.zeros((hi_i - lo_i + 1, hi_j - lo_j + 1), dtype=bool)
        grown[self.i0 - lo_i:self.i0 - lo_i + ni, self.j0 - lo_j:self.j0 - lo_j + nj] = self.mask
        self.mask, self.i0, self.j0 = grown, lo_i, lo_j

    def mark_along(self, segments: np.ndarray) -> None:
        """Mark the cells of points at most ``size`` / 2 apart along each of ``segments`` (k, 4)
        in m, both ends included."""
        if not len(segments):
            return
        count = (segment_lengths(segments) * (2.0 / self.size)).astype(np.int64) + 2
        seg = np.arange(len(segments)).repeat(count)
        t = (np.arange(len(seg)) - (count.cumsum() - count).repeat(count)) / (count - 1).repeat(count)
        x0, y0 = segments[:, 0].take(seg), segments[:, 1].take(seg)
        i = np.floor((x0 + (segments[:, 2].take(seg) - x0) * t) / self.size).astype(np.int64)
        j = np.floor((y0 + (segments[:, 3].take(seg) - y0) * t) / self.size).astype(np.int64)
        self._grow(int(i.min()), int(i.max()), int(j.min()), int(j.max()))
        self.mask[i - self.i0, j - self.j0] = True
        self._listed = False

    def near_marked(self, points: np.ndarray) -> np.ndarray:
        """Whether each of ``points`` (n, 2) in m has a marked cell among those of the corners of
        the square of side 0.9 ``size`` around it. That holds for every point within ``size`` / 5
        of a segment given to :meth:`mark_along`, and for none farther than 2.1 ``size`` from all of them."""
        return self.near_marked_xy(points[:, 0], points[:, 1])

    def near_marked_xy(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`near_marked` of the points of coordinates ``x``, ``y`` (n,) in m."""
        ni, nj = self.mask.shape
        if not ni:
            return np.zeros(len(x), dtype=bool)
        q = 0.45 * self.size
        # rows: x - q, x + q, y - q, y + q, turned into the corners' raster indices (the raster's
        # rim is never marked, so clipping onto it changes nothing)
        c = np.empty((4, len(x)))
        c[:2], c[2:] = x, y
        c += np.array([[-q], [q], [-q], [q]])
        c /= self.size
        idx = np.floor(c, out=c).astype(np.int64)
        idx -= np.array([[self.i0], [self.i0], [self.j0], [self.j0]])
        np.maximum(idx, 0, out=idx)
        np.minimum(idx, np.array([[ni - 1], [ni - 1], [nj - 1], [nj - 1]]), out=idx)
        flat = self.mask.ravel()
        lo, hi = idx[0] * nj, idx[1] * nj
        return flat[lo + idx[2]] | flat[lo + idx[3]] | flat[hi + idx[2]] | flat[hi + idx[3]]

    def add(self, bounds, contains) -> None:
        """Mark the cells inside ``bounds`` whose centres ``contains`` ((n, 2) -> bool (n,)) accepts;
        cells already marked are not asked again."""
        window = self._window(bounds)
        if window is None:
            return
        si, sj, base = window
        sub = self.mask[si, sj]
        free = (~sub).ravel().nonzero()[0]  # row-major: by i, then j, like the ids
        if not len(free):
            return
        ii, jj = np.divmod(free, sub.shape[1])
        i, j = ii + base[0], jj + base[1]
        x, y = (i + 0.5) * self.size, (j + 0.5) * self.size
        inside = contains(columns(x, y))
        sub[ii[inside], jj[inside]] = True
        if self._listed and inside.any():
            self._ids, at, old = insert_sorted(self._ids, cell_ids(i[inside], j[inside]))
            self._x, self._y = _merged(self._x, x[inside], at, old), _merged(self._y, y[inside], at, old)

    def add_area(self, area) -> None:
        """Mark the cells whose centres lie in a shapely polygonal ``area``."""
        if area.is_empty:
            return
        shapely.prepare(area)
        self.add(area.bounds, lambda xy: shapely.contains_xy(area, xy[:, 0], xy[:, 1]))

    def cells(self) -> tuple[np.ndarray, np.ndarray]:
        """Centres (n, 2) in m and ids (n,) of the marked cells, ids ascending."""
        if not self._listed:
            ii, jj = np.nonzero(self.mask)
            i, j = ii + self.i0, jj + self.j0
            self._x, self._y = (i + 0.5) * self.size, (j + 0.5) * self.size
            self._ids = cell_ids(i, j)
            self._listed = True
        return columns(self._x, self._y), self._ids.copy()


def _merged(old_values: np.ndarray, new_values: np.ndarray, at: np.ndarray, old: np.ndarray) -> np.ndarray:
    """``old_values`` and ``new_values`` (1-D) interleaved as :func:`insert_sorted` placed them."""
    out = np.empty(len(old))
    out[at], out[old] = new_values, old_values
    return out


def cut_segments(segments: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each of ``segments`` (k, 4) cut into equal pieces of at most ``size`` m: the pieces'
    centres (n, 2) and lengths (n,) in m, and the index of each piece's segment (n,), the pieces
    in the segments' order and each segment's from its start to its end."""
    length = segment_lengths(segments)
    count = np.maximum(np.ceil(length / size - 1e-9), 1).astype(np.int64)
    seg = np.arange(len(segments)).repeat(count)
    offsets = count.cumsum() - count
    k = np.arange(count.sum()) - offsets.repeat(count)
    frac = (k + 0.5) / count[seg]
    x0, y0 = segments[:, 0].take(seg), segments[:, 1].take(seg)
    centres = columns(x0 + (segments[:, 2].take(seg) - x0) * frac, y0 + (segments[:, 3].take(seg) - y0) * frac)
    return centres, length[seg] / count[seg], seg
