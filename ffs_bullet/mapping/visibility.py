"""Line of sight against the line map (paper eq. 6, Fig. 4): does p -> target cross a line?

Every line is reduced to the interval of bearings it covers as seen from p. Targets are sorted
by bearing, so each line meets only the targets inside its interval (two binary searches), and
for those a target is hidden when the line crosses its bearing nearer than the target. The
work is proportional to the number of (line, target behind or in front of it) pairs, not to
lines x targets. The same pairing finds where laser beams meet the map's lines
(:mod:`ffs_bullet.mapping.view`). A :class:`Sight` keeps the lines' intervals from one point,
so the several tests of one decision, and the scan's beams from the same place, share them.
"""

from __future__ import annotations

import math

import numpy as np

from ..vectors import point_segment_distances
from .geometry import cross, trues

TWO_PI = 2 * math.pi


def visible(p: np.ndarray, targets: np.ndarray, lines: np.ndarray, max_distance: float | None = None,
            sight: Sight | None = None) -> np.ndarray:
    """True where the segment from ``p`` (2,) to each of ``targets`` (n, 2) crosses none of
    ``lines`` (k, 4) x0, y0, x1, y1 (m). With ``max_distance`` (m), targets farther than it from
    ``p`` are reported False and lines farther than it are not considered. ``sight``, the
    :class:`Sight` of these lines from ``p``, saves working it out again."""
    p = np.asarray(p, dtype=float).reshape(2)
    targets = np.asarray(targets, dtype=float).reshape(-1, 2)
    rx, ry = targets[:, 0] - p[0], targets[:, 1] - p[1]
    out = trues(len(targets))
    if max_distance is not None:
        out &= rx * rx + ry * ry <= max_distance * max_distance
    if not len(lines) or not out.any():
        return out
    sight = sight if sight is not None else Sight(p, lines)
    among = sight.within(max_distance) if max_distance is not None else None
    _, tgt, offset, ex, ey = sight.pairs(np.arctan2(ry, rx), among)
    hidden = np.abs(offset) < np.abs(ex * ry.take(tgt) - ey * rx.take(tgt))
    out[tgt[hidden]] = False
    return out


class Sight:
    """``lines`` (k, 4) in m as seen from ``p`` (2,): the interval of bearings each covers, to
    pair them with the rays from ``p`` at many bearings (:meth:`pairs`), as often as asked.

    Reading taken: lines whose supporting line passes through ``p`` (|offset| below 1e-9 of
    their length) are ignored. Seen from ``p`` such a line is edge-on: it covers no bearing and
    could hide only targets exactly on its extension. And a line through the robot's centre
    itself can only be a misplaced wall (the robot is never inside one); letting it block would
    hide everything on its far side (docs/paper-readings.md).
    """

    def __init__(self, p: np.ndarray, lines: np.ndarray):
        self.p = np.asarray(p, dtype=float).reshape(2)
        self.lines = np.asarray(lines, dtype=float).reshape(-1, 4)
        px, py = self.p
        ax, ay = self.lines[:, 0] - px, self.lines[:, 1] - py
        bx, by = self.lines[:, 2] - px, self.lines[:, 3] - py
        self.ex, self.ey = ex, ey = bx - ax, by - ay
        self.offset = offset = ax * ey - ay * ex  # |offset| / |e| is the distance from p to the line
        useful = (np.abs(offset) > 1e-9 * np.maximum(np.hypot(ex, ey), 1e-12)).nonzero()[0]
        ang_a = np.mod(np.arctan2(ay.take(useful), ax.take(useful)), TWO_PI)
        span = np.mod(np.arctan2(by.take(useful), bx.take(useful)) - ang_a, TWO_PI)
        ccw = span <= math.pi
        lo = np.where(ccw, ang_a, np.mod(ang_a + span, TWO_PI))
        hi = lo + np.where(ccw, span, TWO_PI - span)
        wrap = (hi > TWO_PI).nonzero()[0]  # a line across bearing 0 covers two intervals
        self._line = np.concatenate([useful, useful[wrap]])
        self._lo = np.concatenate([lo, np.zeros(len(wrap))])
        self._hi = np.concatenate([np.minimum(hi, TWO_PI), hi[wrap] - TWO_PI])
        self._distance = None

    def within(self, distance: float) -> np.ndarray:
        """Which lines lie within ``distance`` (m) of ``p``."""
        if self._distance is None:
            self._distance = point_segment_distances(self.p[None], self.lines)[0]
        return self._distance <= distance

    def pairs(self, bearings: np.ndarray, among: np.ndarray | None = None):
        """Every (line, ray) pair where the ray from ``p`` at ``bearings`` (rad) meets one of the
        lines (of those ``among`` marks, if given), edge-on lines left out.

        Returns the line and ray indices, and per pair the line's ``offset`` = cross(a - p, b - a)
        and the x and y of its direction ``e`` = b - a; the ray along unit ``d`` meets the line at
        distance |offset| / |cross(e, d)| (m)."""
        bear = np.mod(bearings, TWO_PI)
        order = bear.argsort(kind="stable")
        line, lo, hi = self._line, self._lo, self._hi
        if among is not None:
            keep = among[line]
            line, lo, hi = line[keep], lo[keep], hi[keep]
        which, pos = _in_intervals(bear[order], lo, hi)
        line = line[which]
        return line, order[pos], self.offset.take(line), self.ex.take(line), self.ey.take(line)


def segment_crossings(a: np.ndarray, b: np.ndarray, lines: np.ndarray, merge: float = 0.0) -> np.ndarray:
    """Number of ``lines`` (k, 4) that each segment ``a[i]`` -> ``b[i]`` ((n, 2) each, m) crosses,
    as int64 (n,). A crossing less than ``merge`` (m) along the segment beyond the one before it
    counts with it: the two faces of one wall, each mapped as a line, are one wall to go
    through. Exact, every segment against every line (for a few thousand segments)."""
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    lines = np.asarray(lines, dtype=float).reshape(-1, 4)
    if not len(lines) or not len(a):
        return np.zeros(len(a), dtype=np.int64)
    d = b - a
    q, e = lines[:, :2], lines[:, 2:] - lines[:, :2]
    denom = cross(d[:, None, :], e[None, :, :])
    w = q[None, :, :] - a[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(w, e[None, :, :]) / denom  # along the segment
        u = cross(w, d[:, None, :]) / denom  # along the line
    seg, _ = np.nonzero((t > 0) & (t < 1) & (u >= 0) & (u <= 1))
    at = t[(t > 0) & (t < 1) & (u >= 0) & (u <= 1)] * np.hypot(d[seg, 0], d[seg, 1])
    if merge > 0 and len(seg):
        order = np.lexsort((at, seg))
        seg, at = seg[order], at[order]
        new = np.ones(len(seg), dtype=bool)
        new[1:] = (seg[1:] != seg[:-1]) | (np.diff(at) >= merge)
        seg = seg[new]
    return np.bincount(seg, minlength=len(a)).astype(np.int64)


def crossing_counts(p: np.ndarray, targets: np.ndarray, lines: np.ndarray, merge: float = 0.0,
                    sector: float = math.radians(0.25)) -> np.ndarray:
    """:func:`segment_crossings` from one point ``p`` (2,) to very many ``targets`` (n, 2), e.g.
    a grid of cells, binned by bearing: the bearings around ``p`` are cut into sectors of width
    ``sector`` (rad), each line is met with the middle ray of each sector it spans, and a target
    counts the crossings of its sector's ray nearer than itself. Exact but for targets within
    half a sector of a line end's bearing and targets closer to a line than the sector's width
    at their range; the work grows with the sectors the lines span plus the targets, not with
    their product."""
    p = np.asarray(p, dtype=float).reshape(2)
    targets = np.asarray(targets, dtype=float).reshape(-1, 2)
    lines = np.asarray(lines, dtype=float).reshape(-1, 4)
    if not len(lines) or not len(targets):
        return np.zeros(len(targets), dtype=np.int64)
    rel = targets - p
    distance = np.hypot(rel[:, 0], rel[:, 1])
    sectors = int(math.ceil(TWO_PI / sector))
    width = TWO_PI / sectors
    a, b = lines[:, :2] - p, lines[:, 2:] - p
    e = b - a
    offset = cross(a, e)
    useful = np.abs(offset) > 1e-9 * np.maximum(np.hypot(e[:, 0], e[:, 1]), 1e-12)
    a, e, offset = a[useful], e[useful], offset[useful]
    ang_a = np.mod(np.arctan2(a[:, 1], a[:, 0]), TWO_PI)
    span = np.mod(np.arctan2(a[:, 1] + e[:, 1], a[:, 0] + e[:, 0]) - ang_a, TWO_PI)
    lo = np.where(span <= math.pi, ang_a, ang_a + span - TWO_PI)  # the line covers [lo, lo + extent]
    extent = np.where(span <= math.pi, span, TWO_PI - span)
    first = np.ceil(lo / width - 0.5).astype(np.int64)  # the sectors whose middle ray it spans
    count = np.maximum(np.floor((lo + extent) / width - 0.5).astype(np.int64) - first + 1, 0)
    which = np.arange(len(lo)).repeat(count)
    ray_sector = (first - (count.cumsum() - count)).repeat(count) + np.arange(count.sum())
    ray = (ray_sector + 0.5) * width
    with np.errstate(divide="ignore", invalid="ignore"):
        at = np.abs(offset[which]) / np.abs(e[which, 0] * np.sin(ray) - e[which, 1] * np.cos(ray))
    # a target meets the crossings of its sector's ray nearer than itself: a table of each
    # sector's crossing ranges, ascending, padded with inf
    ok = np.isfinite(at)
    ray_sector = np.mod(ray_sector[ok], sectors)
    order = np.lexsort((at[ok], ray_sector))
    ray_sector, at = ray_sector[order], at[ok][order]
    if merge > 0 and len(at):
        keep = np.ones(len(at), dtype=bool)
        keep[1:] = (np.diff(at) >= merge) | (ray_sector[1:] != ray_sector[:-1])
        ray_sector, at = ray_sector[keep], at[keep]
    per = np.bincount(ray_sector, minlength=sectors)
    table = np.full((sectors, max(int(per.max()), 1) if len(per) else 1), np.inf)
    table[ray_sector, np.arange(len(at)) - (per.cumsum() - per).repeat(per)] = at
    bearing = np.mod(np.arctan2(rel[:, 1], rel[:, 0]), TWO_PI)
    own = np.minimum(np.floor(bearing / width), sectors - 1).astype(np.int64)
    counts = np.zeros(len(targets), dtype=np.int64)
    for column in table.T:  # a few columns: the most crossings any sector's ray has
        counts += column[own] < distance
    return counts


def _in_intervals(sorted_values: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All (interval index, position) pairs with lo <= sorted_values[position] <= hi."""
    first = sorted_values.searchsorted(lo, side="left")
    last = sorted_values.searchsorted(hi, side="right")
    count = np.maximum(last - first, 0)
    which = np.arange(len(lo)).repeat(count)
    starts = (first - (count.cumsum() - count)).repeat(count)
    return which, starts + np.arange(count.sum())
