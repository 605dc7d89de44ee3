"""The fused line map L_k: segments that describe the same wall become one refitted line.

Each line keeps the moments of every point it was fitted from (count, sums of x, y, x^2, xy,
y^2), so merging is exact refitting by total least squares at a constant memory cost per line,
and its extent, the two extreme end points of the segments merged into it, projected onto the
refitted line. Two lines are one wall when they are collinear (angle, distance of the shorter
one's end points from the longer one's line) and their extents overlap or nearly touch.
Merging runs to a fixed point, so no two lines of the map satisfy that test and re-observed
walls never add lines.

Where the laser saw through a line (:mod:`.clearing`), the stretch is cut out and the line is
replaced by the parts that remain. The moments do not say where along the line its points lay,
so each part gets the moments of the line's points as if they were spread evenly along it: its
share of them by length, its own centre and even spread along the line, the line's residual
across it. A part keeps the line's direction and residual exactly; its point count and its
weight in later refits are approximate.
"""

from __future__ import annotations

import math

import numpy as np

from .config import MappingConfig
from .geometry import MOMENTS, columns, fit_moments, segment_lengths


class LineStore:
    """Fused lines: ``moments`` (n, 6), ``ends`` (n, 4) x0, y0, x1, y1 (m), ``centre`` and
    unit ``direction`` (n, 2) of the fitted lines."""

    def __init__(self, config: MappingConfig):
        self.config = config
        self.moments = np.empty((0, MOMENTS))
        self.ends = np.empty((0, 4))
        self.centre = np.empty((0, 2))
        self.direction = np.empty((0, 2))

    def __len__(self) -> int:
        return len(self.moments)

    def add(self, moments: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Fuse new segments (their moments and end points); return each one's line index (-1 if
        its line was dropped to respect ``max_lines``)."""
        n_old = len(self)
        new = np.arange(n_old, n_old + len(moments))
        if not len(new):
            return new
        centre, direction, _ = fit_moments(moments)
        self.moments = np.concatenate([self.moments, moments])
        self.ends = np.concatenate([self.ends, ends])
        self.centre = np.concatenate([self.centre, centre])
        self.direction = np.concatenate([self.direction, direction])
        changed = np.zeros(len(self), dtype=bool)
        changed[new] = True
        return self._cap(self._settle(changed, new))

    def cut(self, line: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> None:
        """Cut the stretches [``lo``, ``hi``] (m along the line from its first end point) out of
        lines ``line`` (sorted by line and ``lo``, disjoint). A cut line is replaced by its parts
        of at least ``min_length``, each with the moments of the line's points as if they were
        spread evenly along it (see :meth:`_spread`); the parts then fuse like new lines."""
        length = segment_lengths(self.ends)
        first = np.ones(len(line), dtype=bool)
        first[1:] = line[1:] != line[:-1]
        last = np.append(first[1:], True)
        part_line = np.concatenate([line, line[last]])
        part_lo = np.concatenate([np.where(first, 0.0, np.roll(hi, 1)), hi[last]])
        part_hi = np.concatenate([lo, length[line[last]]])
        keep = (part_hi - part_lo >= self.config.min_length) & (part_hi > part_lo)
        part_line, part_lo, part_hi = part_line[keep], part_lo[keep], part_hi[keep]
        moments, ends = self._spread(part_line, part_lo, part_hi, length)
        whole = np.setdiff1d(np.arange(len(self)), line)
        order = np.lexsort((np.concatenate([np.full(len(whole), -1.0), part_lo]),
                            np.concatenate([whole, part_line])))
        self.moments = np.concatenate([self.moments[whole], moments])[order]
        self.ends = np.concatenate([self.ends[whole], ends])[order]
        self.centre, self.direction, _ = fit_moments(self.moments)
        changed = np.concatenate([np.zeros(len(whole), dtype=bool), np.ones(len(part_line), dtype=bool)])[order]
        self._cap(self._settle(changed, np.empty(0, dtype=np.int64)))

    def _spread(self, line: np.ndarray, lo: np.ndarray, hi: np.ndarray, length: np.ndarray):
        """Moments and end points of the parts [lo, hi] (m) of lines ``line`` (of ``length``):
        the line's points are taken to be spread evenly along it, so a part gets its share of
        them by length, centred on the part, with the variance along it of an even spread and
        the line's mean squared residual across it. The parts lie on the line, in its direction."""
        a = self.ends[line, :2]
        u = (self.ends[line, 2:] - a) / np.maximum(length[line], 1e-12)[:, None]
        mid = a + u * (0.5 * (lo + hi))[:, None]
        _, _, residual = fit_moments(self.moments[line])
        count = self.moments[line, 0] * (hi - lo) / np.maximum(length[line], 1e-12)
        spread = (hi - lo) ** 2 / 12.0  # variance along the line of points spread evenly over the part
        (ux, uy), (mx, my) = u.T, mid.T
        moments = count[:, None] * np.column_stack([
            np.ones(len(line)), mx, my,
            spread * ux * ux + residual * uy * uy + mx * mx,
            (spread - residual) * ux * uy + mx * my,
            spread * uy * uy + residual * ux * ux + my * my])
        ends = np.column_stack([a + u * lo[:, None], a + u * hi[:, None]])
        return moments, ends

    def _settle(self, changed: np.ndarray, where: np.ndarray) -> np.ndarray:
        """Merge to a fixed point from the ``changed`` lines; return ``where`` mapped to the new indices."""
        for _ in range(len(self)):
            i, j = self._compatible_pairs(changed)
            if not len(i):
                break
            mapping, changed = self._merge(i, j)
            where = mapping[where]
        return where

    def _compatible_pairs(self, changed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs (i changed, j < i or j unchanged) of lines that describe one wall."""
        cfg = self.config
        idx = changed.nonzero()[0]
        n = len(self)
        dx, dy = self.direction[:, 0], self.direction[:, 1]
        # (changed, every line) as a matrix, row by row: the pairs in the order of i, then j
        ix, iy = dx.take(idx)[:, None], dy.take(idx)[:, None]
        parallel = np.abs(ix * dy - iy * dx) <= math.sin(cfg.merge_angle)
        parallel &= (np.arange(n) < idx[:, None]) | ~changed
        row, j = np.divmod(parallel.ravel().nonzero()[0], n)
        i = idx.take(row)
        if not len(i):
            return i, j
        length = segment_lengths(self.ends)
        longer = length.take(i) >= length.take(j)
        ref, other = np.where(longer, i, j), np.where(longer, j, i)
        cx, cy = self.centre[:, 0].take(ref), self.centre[:, 1].take(ref)
        ux, uy = dx.take(ref), dy.take(ref)
        oe, re = self.ends.take(other, axis=0), self.ends.take(ref, axis=0)
        # the other line's end points and the reference line's, relative to the reference line
        ox0, oy0, ox1, oy1 = oe[:, 0] - cx, oe[:, 1] - cy, oe[:, 2] - cx, oe[:, 3] - cy
        near = np.maximum(np.abs(ux * oy0 - uy * ox0), np.abs(ux * oy1 - uy * ox1)) <= cfg.merge_distance
        t0, t1 = ox0 * ux + oy0 * uy, ox1 * ux + oy1 * uy
        r0, r1 = (re[:, 0] - cx) * ux + (re[:, 1] - cy) * uy, (re[:, 2] - cx) * ux + (re[:, 3] - cy) * uy
        gap = np.maximum(np.minimum(t0, t1), np.minimum(r0, r1)) - np.minimum(np.maximum(t0, t1), np.maximum(r0, r1))
        ok = near & (gap <= cfg.merge_gap)
        return i[ok], j[ok]

    def _merge(self, i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Merge the connected components of the pairs; return old -> new index and the merged mask."""
        root = _components(len(self), i, j)
        is_root = root == np.arange(len(root))  # a component's root is its lowest index
        labels = is_root.nonzero()[0]
        inverse = is_root.cumsum()[root] - 1
        moments = np.zeros((len(labels), MOMENTS))
        np.add.at(moments, inverse, self.moments)
        centre, direction, _ = fit_moments(moments)
        cx, cy = centre[:, 0].take(inverse), centre[:, 1].take(inverse)
        ux, uy = direction[:, 0].take(inverse), direction[:, 1].take(inverse)
        e = self.ends
        t = np.concatenate([(e[:, 0] - cx) * ux + (e[:, 1] - cy) * uy, (e[:, 2] - cx) * ux + (e[:, 3] - cy) * uy])
        lab = np.concatenate([inverse, inverse])
        lo = np.full(len(labels), np.inf)
        hi = np.full(len(labels), -np.inf)
        np.minimum.at(lo, lab, t)
        np.maximum.at(hi, lab, t)
        self.moments, self.centre, self.direction = moments, centre, direction
        x, y, ux, uy = centre[:, 0], centre[:, 1], direction[:, 0], direction[:, 1]
        self.ends = columns(x + ux * lo, y + uy * lo, x + ux * hi, y + uy * hi)
        merged = np.bincount(inverse, minlength=len(labels)) > 1
        return inverse, merged

    def _cap(self, where: np.ndarray) -> np.ndarray:
        """Drop the least supported lines beyond ``max_lines``; remap ``where``."""
        excess = len(self) - self.config.max_lines
        if excess <= 0:
            return where
        keep = np.sort((-self.moments[:, 0]).argsort(kind="stable")[: self.config.max_lines])
        remap = np.full(len(self), -1)
        remap[keep] = np.arange(len(keep))
        for name in ("moments", "ends", "centre", "direction"):
            setattr(self, name, getattr(self, name)[keep])
        return remap[where]


def _components(n: int, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Root of each of ``n`` nodes after joining the pairs (i, j) (union-find)."""
    parent = list(range(n))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    i, j = i.tolist(), j.tolist()
    for a, b in zip(i, j):
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    root = np.arange(n)
    touched = list(set(i).union(j))
    root[touched] = [find(a) for a in touched]
    return root
