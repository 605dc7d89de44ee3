"""The area one scan saw free: a star-shaped polygon around the laser.

Its vertices are beam end points in angular order. A beam ends on the first fused line of the
map it meets, if that is nearer than what it measured (a hit within ``snap_distance`` behind or
in front of the line is moved onto it), so the polygon's edges along a wall lie on L_k, the hits
in between can be dropped without changing the polygon, and neither range noise nor a pose
error carries S_k through a mapped wall. Runs of beams that saw nothing
are kept as chords of the range circle that cut at most ``arc_tolerance`` into it, and a single
beam without a return between two hits (a dropout, not an opening) is held at the nearer of
its neighbours. Between any other two neighbouring beams (a depth step at a door jamb or a
corner, the edge of an opening, hits on no mapped wall) the laser saw nothing, so the polygon
claims only the nearer of the two ranges there: it steps along the farther beam instead of
cutting the chord across a corner. Because the vertices stay in angular order, a point is
inside exactly when it is nearer to the origin than the edge at its bearing, which
:meth:`View.contains` evaluates for many points at once.

Each such step is also labelled: it runs along a surface the laser saw when the beams either
side ended on one surface (hits the breakpoint rule joins, or hits in a straight line with their
neighbours, as on a wall seen at grazing incidence); otherwise it is a frontier (the side of a
run of beams that saw nothing to the range, a depth step at a jamb or an opening, a corner
hiding what lies behind it). The polygon's edges at surface steps are kept in
:attr:`View.surface`; its shape does not depend on the labels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from shapely.geometry import Polygon

from .beams import Beams
from .config import MappingConfig
from .extract import jump_limit
from .geometry import columns

MIN_RANGE_M = 1e-3  # vertices stay off the origin so the polygon stays simple


@dataclass(frozen=True)
class View:
    """Vertices at ``angles`` (rad, increasing, span < 2 pi) and ``ranges`` (m) from ``origin``;
    unless ``full``, the polygon also has the origin as a vertex (a fan). ``surface`` (k, 4)
    holds the polygon's edges x0, y0, x1, y1 (m) off the mapped lines that run along a surface
    the laser saw (see :func:`_one_surface`); its other edges off the lines are frontiers."""

    origin: np.ndarray
    angles: np.ndarray
    ranges: np.ndarray
    full: bool
    surface: np.ndarray

    @cached_property
    def _offsets(self) -> tuple[np.ndarray, np.ndarray]:
        """The vertices at ``angles`` relative to ``origin`` (m): their x and y columns."""
        return self.ranges * np.cos(self.angles), self.ranges * np.sin(self.angles)

    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per vertex k, for the edge from it to the next (wrapping around): cross(next, this)
        and the x and y of next - this, of their :attr:`_offsets`."""
        x, y = self._offsets
        fx, fy = np.concatenate([x[1:], x[:1]]), np.concatenate([y[1:], y[:1]])
        return fx * y - fy * x, fx - x, fy - y

    @cached_property
    def vertices(self) -> np.ndarray:
        x, y = self._offsets
        ox, oy = self.origin
        start = 0 if self.full else 1
        xy = np.empty((len(x) + start, 2))
        xy[start:, 0], xy[start:, 1] = x + ox, y + oy
        if not self.full:
            xy[0] = self.origin
        xy.flags.writeable = False
        return xy

    def polygon(self) -> Polygon:
        xy = self.vertices
        return Polygon(xy) if len(xy) >= 3 else Polygon()

    def bounds(self) -> tuple[float, float, float, float]:
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        return float(x.min()), float(y.min()), float(x.max()), float(y.max())

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Whether each of ``points`` (n, 2) lies inside the polygon (boundary excluded)."""
        rx, ry = points[:, 0] - self.origin[0], points[:, 1] - self.origin[1]
        rho = np.hypot(rx, ry)
        theta0 = self.angles[0]
        phi = np.mod(np.arctan2(ry, rx) - theta0, 2 * math.pi) + theta0
        k = self.angles.searchsorted(phi, side="right") - 1  # phi >= angles[0], so k >= 0
        if not self.full:
            k = np.minimum(k, len(self.angles) - 2)
        turn, step_x, step_y = self._edges
        with np.errstate(divide="ignore", invalid="ignore"):
            edge = turn[k] * rho / (step_x[k] * ry - step_y[k] * rx)
        inside = (rho == 0) | (rho < edge)
        return inside if self.full else inside & (phi <= self.angles[-1])


def build_view(beams: Beams, lines: np.ndarray, met, config: MappingConfig) -> View:
    """The free polygon of ``beams`` given the fused ``lines`` (k, 4) of the map and where the
    beams meet them (``met``, from :func:`.beams.crossings`): a beam ends on the first line it
    meets when that is nearer than its range (for a hit, than its range plus ``snap_distance``)."""
    r = beams.ranges.copy()
    hit = beams.hit
    n = len(r)
    prev, nxt = beams.neighbours()
    dropout = ~hit & hit[prev] & hit[nxt]
    if not beams.full:
        dropout[[0, -1]] = False
    r[dropout] = np.minimum(r[prev], r[nxt])[dropout]
    line = np.full(n, -1)
    lid, ray, t, _ = met
    if len(lid):
        first = np.full(n, np.inf)
        np.minimum.at(first, ray, t)
        win = t == first[ray]
        first_line = np.full(n, len(lines))
        np.minimum.at(first_line, ray[win], lid[win])  # of lines met at the same range, the lowest index
        stop = first <= r + np.where(hit, config.snap_distance, 0.0)
        r[stop] = np.minimum(first[stop], beams.max_range)
        line[stop] = first_line[stop]
    on_line = line >= 0
    free = ~hit & ~dropout & ~on_line
    arc = 2.0 * math.acos(max(1.0 - config.arc_tolerance / max(beams.max_range, 1e-9), -1.0))
    every = max(1, int(arc / max(beams.step, 1e-9)))
    wall_edge = on_line & (line == line[nxt])
    free_edge = free & free[nxt]
    step = ~(wall_edge | free_edge)
    if not beams.full:
        step[-1] = False
    spike = step & step[prev] & (r > r[prev]) & (r > r[nxt])
    if not beams.full:
        spike[[0, -1]] = False
    measured = r.copy()  # a lone farther beam is labelled by what it saw
    r[spike] = np.maximum(r[prev], r[nxt])[spike]  # a lone farther beam claims no area
    inner_free = free_edge & free[prev] & (np.arange(n) % every != 0)
    drop = (wall_edge & (line == line[prev])) | inner_free
    if not beams.full:
        drop[[0, -1]] = False
    # a step edge i -> i + 1 becomes two: the nearer range is held to the farther beam's bearing,
    # or to the nearer beam's wall line where that crosses the farther beam first
    i = step.nonzero()[0]
    j = nxt[i]
    ahead = r[i] <= r[j]
    extra_key = np.where(ahead, 2 * j, 2 * i + 2)
    near, far = np.where(ahead, i, j), np.where(ahead, j, i)
    extra_angle = beams.angles[far]
    extra_range = np.minimum(r[near], _line_range(beams, lines, line[near], far))
    keep = (~drop).nonzero()[0]
    key = np.concatenate([2 * keep + 1, extra_key])
    order = key.argsort(kind="stable")
    angles = np.concatenate([beams.angles[keep], extra_angle])[order]
    ranges = np.concatenate([r[keep], extra_range])[order]
    along = _one_surface(beams, measured, hit | on_line, dropout & ~on_line, i, j, config).nonzero()[0]
    ox, oy = beams.origin
    dx, dy = beams.directions[:, 0], beams.directions[:, 1]
    fa, ia, ja = far[along], i[along], j[along]
    reach = np.maximum(extra_range[along], MIN_RANGE_M)  # the corners, then the beams' vertices either side
    cx, cy = ox + reach * dx.take(fa), oy + reach * dy.take(fa)
    ri, rj = np.maximum(r.take(ia), MIN_RANGE_M), np.maximum(r.take(ja), MIN_RANGE_M)
    surface = columns(np.concatenate([ox + ri * dx.take(ia), cx]), np.concatenate([oy + ri * dy.take(ia), cy]),
                      np.concatenate([cx, ox + rj * dx.take(ja)]), np.concatenate([cy, oy + rj * dy.take(ja)]))
    return View(origin=beams.origin, angles=angles, ranges=np.maximum(ranges, MIN_RANGE_M), full=beams.full,
                surface=surface)


def _one_surface(beams: Beams, r: np.ndarray, solid: np.ndarray, lost: np.ndarray, i: np.ndarray, j: np.ndarray,
                 config: MappingConfig) -> np.ndarray:
    """Whether each step edge ``i`` -> ``j`` runs along a surface the laser saw rather than a
    frontier, given the beams' ranges ``r`` (m) and which of them ended on something (``solid``;
    a ``lost`` beam, a single lost return between two hits, is bridged). With a, b the beams
    either side, it does when both are solid and either the breakpoint rule joins them
    (:func:`.extract.jump_limit`) or the surface runs straight on through them: b lies within 3
    range sigmas of the line through a and the end point before it, or a of the line through b
    and the one after it (a wall at an incidence too shallow for the breakpoint rule gives
    collinear hits far apart; a depth step does not)."""
    n = len(r)
    a = (i - lost[i]) % n
    b = (j + lost[j]) % n
    prior, onward = (a - 1) % n, (b + 1) % n
    back, on = solid[prior], solid[onward]
    if not beams.full:
        back &= a > 0
        on &= b < n - 1
    # points as complex numbers relative to the laser: cross(u, v) = Im(conj(u) v), dot = Re
    z = r * (beams.directions @ np.array([1.0, 1.0j]))
    za, zb = z[a], z[b]
    d = zb - za
    w = np.concatenate([za - z[prior], z[onward] - zb])  # the chords before a and after b
    wd = np.conj(w) * np.concatenate([d, d])
    straight = (np.abs(wd.imag) <= (3.0 * config.range_sigma + 1e-3) * np.abs(w)) & (wd.real > 0)
    k = len(a)
    step = np.mod(beams.angles[b] - beams.angles[a], 2 * math.pi)
    joined = (np.abs(d) <= jump_limit(r[a], step, config)) | (back & straight[:k]) | (on & straight[k:])
    return solid[a] & solid[b] & joined & (a != b)


def _line_range(beams: Beams, lines: np.ndarray, line: np.ndarray, beam: np.ndarray) -> np.ndarray:
    """Range (m) at which each ``beam`` meets the infinite line ``lines[line]`` ahead of the
    laser; inf where ``line`` is -1 or the line is parallel to or behind the beam."""
    out = np.full(len(beam), np.inf)
    ok = (line >= 0).nonzero()[0]
    if len(ok):
        seg = lines.take(line[ok], axis=0)
        ax, ay = seg[:, 0] - beams.origin[0], seg[:, 1] - beams.origin[1]
        ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        b = beam[ok]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ax * ey - ay * ex) / (beams.directions[:, 0].take(b) * ey - beams.directions[:, 1].take(b) * ex)
        out[ok] = np.where(t > 0, t, np.inf)
    return out
