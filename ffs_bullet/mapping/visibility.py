"""Line of sight against the line map (paper eq. 6, Fig. 4): does p -> target cross a line?

Every line is reduced to the interval of bearings it covers as seen from p. Targets are sorted
by bearing, so each line meets only the targets inside its interval (two binary searches), and
for those a target is hidden when the line crosses its bearing nearer than the target. The
work is proportional to the number of (line, target behind or in front of it) pairs, not to
lines x targets. The same pairing finds where laser beams meet the map's lines
(:mod:`ffs_bullet.mapping.view`).
"""

from __future__ import annotations

import math

import numpy as np

from ..vectors import point_segment_distances
from .geometry import cross

TWO_PI = 2 * math.pi


def visible(p: np.ndarray, targets: np.ndarray, lines: np.ndarray, max_distance: float | None = None) -> np.ndarray:
    """True where the segment from ``p`` (2,) to each of ``targets`` (n, 2) crosses none of
    ``lines`` (k, 4) x0, y0, x1, y1 (m). With ``max_distance`` (m), targets farther than it from
    ``p`` are reported False and lines farther than it are not considered."""
    p = np.asarray(p, dtype=float).reshape(2)
    targets = np.asarray(targets, dtype=float).reshape(-1, 2)
    rel = targets - p
    out = np.ones(len(targets), dtype=bool)
    if max_distance is not None:
        out &= np.einsum("ij,ij->i", rel, rel) <= max_distance * max_distance
    lines = np.asarray(lines, dtype=float).reshape(-1, 4)
    if max_distance is not None and len(lines):
        lines = lines[point_segment_distances(p, lines)[0] <= max_distance]
    if not len(lines) or not out.any():
        return out
    line, tgt, offset, e = bearing_pairs(p, np.arctan2(rel[:, 1], rel[:, 0]), lines)
    hidden = np.abs(offset) < np.abs(cross(e, rel[tgt]))
    out[tgt[hidden]] = False
    return out


def bearing_pairs(p: np.ndarray, bearings: np.ndarray, lines: np.ndarray):
    """Every (line, ray) pair where the ray from ``p`` at ``bearings`` (rad) meets the line.

    Returns the line and ray indices, and per pair the line's ``offset`` = cross(a - p, b - a)
    and direction ``e`` = b - a; the ray along unit ``d`` meets the line at distance
    |offset| / |cross(e, d)| (m).

    Reading taken: lines whose supporting line passes through ``p`` (|offset| below 1e-9 of
    their length) are ignored. Seen from ``p`` such a line is edge-on: it covers no bearing and
    could hide only targets exactly on its extension. And a line through the robot's centre
    itself can only be a misplaced wall (the robot is never inside one); letting it block would
    hide everything on its far side (docs/paper-readings.md).
    """
    a, b = lines[:, :2] - p, lines[:, 2:] - p
    e = b - a
    offset = cross(a, e)  # |offset| / |e| is the distance from p to the line
    useful = np.flatnonzero(np.abs(offset) > 1e-9 * np.maximum(np.hypot(e[:, 0], e[:, 1]), 1e-12))
    a, b = a[useful], b[useful]
    bear = np.mod(bearings, TWO_PI)
    order = np.argsort(bear, kind="stable")
    sorted_bear = bear[order]
    ang_a = np.mod(np.arctan2(a[:, 1], a[:, 0]), TWO_PI)
    span = np.mod(np.arctan2(b[:, 1], b[:, 0]) - ang_a, TWO_PI)
    ccw = span <= math.pi
    lo = np.where(ccw, ang_a, np.mod(ang_a + span, TWO_PI))
    hi = lo + np.where(ccw, span, TWO_PI - span)
    line_idx, pos = _in_intervals(sorted_bear, lo, np.minimum(hi, TWO_PI))
    wrap = np.flatnonzero(hi > TWO_PI)
    if len(wrap):
        li2, pos2 = _in_intervals(sorted_bear, np.zeros(len(wrap)), hi[wrap] - TWO_PI)
        line_idx = np.concatenate([line_idx, wrap[li2]])
        pos = np.concatenate([pos, pos2])
    line = useful[line_idx]
    return line, order[pos], offset[line], e[line]


def _in_intervals(sorted_values: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All (interval index, position) pairs with lo <= sorted_values[position] <= hi."""
    first = np.searchsorted(sorted_values, lo, side="left")
    last = np.searchsorted(sorted_values, hi, side="right")
    count = np.maximum(last - first, 0)
    which = np.repeat(np.arange(len(lo)), count)
    starts = np.repeat(first - (np.cumsum(count) - count), count)
    return which, starts + np.arange(count.sum())
