"""Line segments from one scan: adaptive breakpoints, then split-and-merge's split step.

The hits, in beam order, are cut into clusters wherever two or more beams in a row returned
nothing or two consecutive hits are farther apart than a wall seen at the shallowest accepted
incidence could explain (the adaptive breakpoint detector of Borges & Aldon 2004) or than
``passable_gap`` (far away at grazing incidence the breakpoint rule allows gaps of a tenth of
the range, and a doorway between two hits must not become wall). Each cluster is split
recursively at the point farthest from the chord through its end points while that distance
exceeds ``split_distance`` (iterative end-point fit); a split point, usually a corner, is
left out of both neighbouring fits, and each interval then takes in the few neighbouring hits
that lie within 3 range sigmas of its line (near a corner seen at a shallow angle the split
lands beside the corner, and those hits would otherwise be lost). All intervals of one
recursion level are processed together in numpy, so a scan costs a few array passes per level
rather than one Python call per segment. Each interval is fitted by total least squares from
prefix sums of the point moments. The merge step of split-and-merge (collinear neighbours
become one segment) is done by the fusion layer, which applies the same collinearity test
within a scan and against the map (:mod:`ffs_bullet.mapping.fusion`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .config import MappingConfig
from .geometry import MOMENTS, columns, fit_moments, prefix_moments, trues


@dataclass(frozen=True)
class Extraction:
    """Segments of one scan: point ``moments`` (s, 6) and end points ``ends`` (s, 4) x0, y0,
    x1, y1 (m) on the fitted lines."""

    moments: np.ndarray
    ends: np.ndarray

    def __len__(self) -> int:
        return len(self.ends)


def extract_segments(points: np.ndarray, ranges: np.ndarray, angles: np.ndarray, hit: np.ndarray, cyclic: bool,
                     config: MappingConfig) -> Extraction:
    """Segments from beams sorted by increasing world ``angles`` (rad) with end ``points`` (m).

    ``cyclic`` says that the last beam neighbours the first (a full-circle scan).
    """
    hits = hit.nonzero()[0]
    if len(hits) < config.min_points:
        return Extraction(np.empty((0, MOMENTS)), np.empty((0, 4)))
    order, c_start, c_stop = _clusters(points, ranges, angles, hits, cyclic, config)
    big = c_stop - c_start + 1 >= config.min_points
    c_start, c_stop = c_start[big], c_stop[big]
    pts = points.take(order, axis=0)
    px, py = pts[:, 0].copy(), pts[:, 1].copy()
    starts, stops = _split(px, py, c_start, c_stop, config.split_distance)
    by_start = starts.argsort(kind="stable")
    starts, stops = starts[by_start], stops[by_start]
    shared = starts[1:] == stops[:-1]  # a split point (a corner) belongs to neither fit
    starts[1:] += shared
    stops[:-1] -= shared
    keep = stops - starts + 1 >= config.min_points
    starts, stops = starts[keep], stops[keep]
    prefix = prefix_moments(pts)
    centre, direction, _ = fit_moments(prefix.take(stops + 1, axis=0) - prefix.take(starts, axis=0))
    cluster = c_start.searchsorted(starts, side="right") - 1
    starts, stops = _grow(px, py, starts, stops, centre, direction, c_start[cluster], c_stop[cluster],
                          3.0 * config.range_sigma + 1e-3, config.min_points + 1)
    moments = prefix.take(stops + 1, axis=0) - prefix.take(starts, axis=0)
    centre, direction, residual = fit_moments(moments)
    cx, cy, ux, uy = centre[:, 0], centre[:, 1], direction[:, 0], direction[:, 1]
    t0 = (px[starts] - cx) * ux + (py[starts] - cy) * uy
    t1 = (px[stops] - cx) * ux + (py[stops] - cy) * uy
    ends = columns(cx + ux * t0, cy + uy * t0, cx + ux * t1, cy + uy * t1)
    good = (np.abs(t1 - t0) >= config.min_length) & (residual <= config.max_residual ** 2)
    return Extraction(moments.compress(good, axis=0), ends.compress(good, axis=0))


def _grow(px, py, starts, stops, centre, direction, lo, hi, tol: float, reach: int):
    """Extend each interval over up to ``reach`` neighbouring points of its cluster [lo, hi] that
    lie within ``tol`` (m) of its line (the points a split left near a corner)."""
    sign = np.array([[1], [-1]])  # row 0: onward from the stops, row 1: back from the starts
    n = len(starts)
    # (reach, 2, n): the points after the stops and before the starts
    idx = np.concatenate([stops, starts]).reshape(2, n) + sign * np.arange(1, reach + 1)[:, None, None]
    inside = sign * (idx - np.concatenate([hi, lo]).reshape(2, n)) <= 0
    at = np.minimum(np.maximum(idx, 0), len(px) - 1)
    across = direction[:, 0] * (py[at] - centre[:, 1]) - direction[:, 1] * (px[at] - centre[:, 0])
    count = np.cumprod(inside & (np.abs(across) <= tol), axis=0).sum(axis=0)
    return starts - count[1], stops + count[0]


def _clusters(points, ranges, angles, hits, cyclic, config):
    """Beam indices of the hits rotated to start at a breakpoint, and the clusters' [start, stop].

    A hit cut off from both neighbours (a spurious short range, or a lone far return) is left
    out, so that the neighbours it separated can join."""
    breaks = _breaks(points, ranges, angles, hits, cyclic, config)
    lone = breaks & np.concatenate([breaks[1:], [breaks[0] or not cyclic]])
    if lone.any() and len(hits) - lone.sum() >= 2:
        hits = hits[~lone]
        breaks = _breaks(points, ranges, angles, hits, cyclic, config)
    first = int(breaks.argmax()) if breaks.any() else 0
    order = np.concatenate([hits[first:], hits[:first]])
    breaks = np.concatenate([breaks[first:], breaks[:first]])
    breaks[0] = True
    starts = breaks.nonzero()[0]
    stops = np.concatenate([starts[1:] - 1, [len(order) - 1]])
    return order, starts, stops


def _breaks(points, ranges, angles, hits, cyclic, config) -> np.ndarray:
    """Whether each hit starts a new cluster: two or more lost returns before it, or too far a
    jump from the previous hit, one the breakpoint rule does not explain or wider than
    ``passable_gap`` (index 0 looks back across the wrap of a full-circle scan)."""
    x, y = points[:, 0].take(hits), points[:, 1].take(hits)
    gap = np.hypot(x[1:] - x[:-1], y[1:] - y[:-1])
    breaks = np.empty(len(hits), dtype=bool)
    a = angles[hits]
    limit = np.minimum(jump_limit(ranges[hits[:-1]], a[1:] - a[:-1], config), config.passable_gap)
    breaks[1:] = (hits[1:] - hits[:-1] > 2) | (gap > limit)
    breaks[0] = True
    if cyclic and hits[0] + len(angles) - hits[-1] <= 2:
        wrap = angles[hits[0]] + 2 * np.pi - angles[hits[-1]]
        limit = min(jump_limit(ranges[hits[-1]], wrap, config), config.passable_gap)
        breaks[0] = math.hypot(x[0] - x[-1], y[0] - y[-1]) > limit
    return breaks


def jump_limit(ranges, step, config: MappingConfig):
    """Largest distance (m) between the hits of two beams ``step`` (rad) apart, the first at
    ``ranges`` (m), that one surface seen at ``break_incidence`` or steeper explains, plus 3
    range sigmas (Borges & Aldon 2004)."""
    return ranges * np.sin(step) / np.sin(np.maximum(config.break_incidence - step, 1e-3)) + 3.0 * config.range_sigma


def _split(px: np.ndarray, py: np.ndarray, starts: np.ndarray, stops: np.ndarray, threshold: float):
    """Iterative end-point fit on all intervals at once, on the points of coordinates ``px``,
    ``py``; returns the final [start, stop] pairs."""
    done_s, done_e = [starts[:0]], [stops[:0]]
    while len(starts):
        n = stops - starts + 1
        offsets = n.cumsum() - n
        group = np.arange(len(starts)).repeat(n)
        idx = np.arange(len(group)) + (starts - offsets)[group]
        ax, ay = px[starts], py[starts]
        chord_x, chord_y = px[stops] - ax, py[stops] - ay
        # distance from the chord times its length
        area = np.abs(chord_x[group] * (py[idx] - ay[group]) - chord_y[group] * (px[idx] - ax[group]))
        worst = np.maximum.reduceat(area, offsets)
        split = (worst > threshold * np.hypot(chord_x, chord_y)) & (n >= 3)
        done_s.append(starts[~split])
        done_e.append(stops[~split])
        at_worst = (split[group] & (area == worst[group])).nonzero()[0]
        g = group[at_worst]
        first = trues(len(g))
        first[1:] = g[1:] != g[:-1]
        cut = idx[at_worst[first]]
        starts, stops = np.concatenate([starts[split], cut]), np.concatenate([cut, stops[split]])
    return np.concatenate(done_s), np.concatenate(done_e)
