"""The belief's grid: square cells over the robot's own map and the unknown space around it.

Cell (i, j) of side ``size`` (m) covers [i size, (i + 1) size) x [j size, (j + 1) size), as the
mapping layer's cells do (:mod:`ffs_bullet.mapping.cells`), so the detected cells of S_k index
it directly. A :class:`Window` is the block of cells i0 <= i < i0 + ni, j0 <= j < j0 + nj held
in flat arrays (row-major, flat index (i - i0) nj + (j - j0)). What the map says about each cell
(:func:`map_layers`): a line of L_k, or S_k's boundary along a surface the laser saw off the lines
(:mod:`.surfaces`), runs through it (``blocked``), the laser saw it free (``known``), it keeps
the robot's radius from every line (``roomy``), it can be reached from the robot's cell without
crossing a blocked one (``reachable``, 4-connected, so a line drawn as an 8-connected chain of
cells closes the way) and it is a frontier: a reachable known cell next to a reachable unknown
one (Yamauchi's frontier cells), so only where the views ended in the open, not along walls
seen at grazing incidence. Pure numpy and scipy; never reads the world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import ndimage

from ...mapping import cell_indices
from ...mapping.cells import CellGrid
from ...vectors import nearest_segment_distance
from .surfaces import surface_cells

_FOUR = ndimage.generate_binary_structure(2, 1)
#: How much (in cells) shorter than mapped a line's ends are drawn in the blocked layer.
END_SLACK = 0.25


@dataclass(frozen=True)
class Window:
    """Cells i0 <= i < i0 + ni, j0 <= j < j0 + nj of side ``size`` (m)."""

    size: float
    i0: int
    j0: int
    ni: int
    nj: int

    @property
    def shape(self) -> tuple[int, int]:
        return self.ni, self.nj

    @property
    def count(self) -> int:
        return self.ni * self.nj

    @property
    def origin(self) -> tuple[float, float]:
        """The lower-left corner (m) of cell (i0, j0)."""
        return self.i0 * self.size, self.j0 * self.size

    @cached_property
    def centres(self) -> np.ndarray:
        """Centres (count, 2) in m, in flat order (read-only)."""
        i = np.repeat(np.arange(self.i0, self.i0 + self.ni), self.nj)
        j = np.tile(np.arange(self.j0, self.j0 + self.nj), self.ni)
        out = np.column_stack([(i + 0.5) * self.size, (j + 0.5) * self.size])
        out.flags.writeable = False
        return out

    def flat(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Flat indices of cells (i, j), -1 outside the window."""
        i, j = np.asarray(i, dtype=np.int64) - self.i0, np.asarray(j, dtype=np.int64) - self.j0
        inside = (i.astype(np.uint64) < self.ni) & (j.astype(np.uint64) < self.nj)  # negatives wrap to huge
        return np.where(inside, i * self.nj + j, -1)

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """Flat indices of the cells holding points ``xy`` (n, 2) in m, -1 outside."""
        ij = np.floor(np.asarray(xy, dtype=float).reshape(-1, 2) / self.size).astype(np.int64)
        return self.flat(ij[:, 0], ij[:, 1])

    def covers(self, bounds) -> bool:
        """Whether the window holds every cell of the box ``bounds`` (xmin, ymin, xmax, ymax) in m."""
        xmin, ymin, xmax, ymax = bounds
        s = self.size
        return (math.floor(xmin / s) >= self.i0 and math.floor(ymin / s) >= self.j0
                and math.floor(xmax / s) < self.i0 + self.ni and math.floor(ymax / s) < self.j0 + self.nj)

    def union(self, other: Window) -> Window:
        """The smallest window holding both (same cell size)."""
        i0, j0 = min(self.i0, other.i0), min(self.j0, other.j0)
        i1, j1 = max(self.i0 + self.ni, other.i0 + other.ni), max(self.j0 + self.nj, other.j0 + other.nj)
        return Window(self.size, i0, j0, i1 - i0, j1 - j0)

    def index_in(self, other: Window) -> np.ndarray:
        """For each cell of ``other``, its flat index here (-1 where this window has no such cell)."""
        i = np.repeat(np.arange(other.i0, other.i0 + other.ni), other.nj)
        j = np.tile(np.arange(other.j0, other.j0 + other.nj), other.ni)
        return self.flat(i, j)


def window_around(bounds, size: float, margin: float) -> Window:
    """The window of cells of ``size`` (m) covering ``bounds`` grown by ``margin`` (m) on every side."""
    xmin, ymin, xmax, ymax = bounds
    i0, j0 = math.floor((xmin - margin) / size), math.floor((ymin - margin) / size)
    i1, j1 = math.floor((xmax + margin) / size), math.floor((ymax + margin) / size)
    return Window(float(size), i0, j0, i1 - i0 + 1, j1 - j0 + 1)


@dataclass(frozen=True)
class MapLayers:
    """What the robot's map says about each cell of a window (flat bool arrays)."""

    blocked: np.ndarray
    known: np.ndarray
    roomy: np.ndarray
    reachable: np.ndarray
    frontier: np.ndarray


def map_layers(window: Window, line_map, here: np.ndarray, clearance: float, seen_walls: bool = True) -> MapLayers:
    """The layers of :class:`MapLayers` for ``window`` from a :class:`~ffs_bullet.mapping.LineMap`,
    the robot at ``here`` (m); ``clearance`` (m) is the least distance of a roomy cell's centre
    from every line; without ``seen_walls`` only the lines block (:mod:`.surfaces`)."""
    lines = line_map.lines
    blocked = line_cells(window, lines)
    if seen_walls:
        blocked |= surface_cells(window, line_map, END_SLACK)
    known = np.zeros(window.count, dtype=bool)
    _, ids = line_map.detected_cells(window.size)
    if len(ids):
        at = window.flat(*cell_indices(ids))
        known[at[at >= 0]] = True
    open_cells = ~blocked
    roomy = open_cells.copy()
    # a line runs within a quarter cell of the blocked cells, so a cell k cells from every blocked
    # one keeps (k - 3/4) cells from every line: only nearer cells need their distances
    ring = max(1, int(math.ceil(clearance / window.size + 0.75)) - 1)
    near = dilate(blocked.reshape(window.shape), ring)
    band = np.flatnonzero(near.ravel() & open_cells)
    if len(band) and len(lines):
        roomy[band] = nearest_segment_distance(np.take(window.centres, band, axis=0), lines) >= clearance
    known &= open_cells
    reachable = reachable_from(window, open_cells, here)
    unknown = (reachable & ~known).reshape(window.shape)
    frontier = known & reachable & dilate(unknown).ravel()
    return MapLayers(blocked=blocked, known=known, roomy=roomy, reachable=reachable, frontier=frontier)


def dilate(mask: np.ndarray, iterations: int = 1) -> np.ndarray:
    """The cells of the 2-d bool ``mask`` and those within ``iterations`` 4-connected steps of
    them (``scipy.ndimage.binary_dilation`` with the cross, outside the grid empty), by shifted ors."""
    out = mask
    for _ in range(iterations):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


def line_cells(window: Window, lines: np.ndarray) -> np.ndarray:
    """Flat mask of the cells that a line of ``lines`` (k, 4) in m passes through, drawn as
    8-connected chains (:meth:`~ffs_bullet.mapping.cells.CellGrid.mark_along`) with each end
    ``END_SLACK`` of a cell short (a line shorter than twice that is drawn as its midpoint's cell).

    A mapped doorway is narrower than the opening (a line fit stops at the last beam hit on the
    frame), and an end drawn at full length marks a whole cell: a gap of just under two cells
    between two ends could close. Drawn short, a gap of 2 - 2 END_SLACK cells always leaves a cell
    free, while two lines that meet at a corner or a T still close the way: their end cells stay
    8-adjacent, which a 4-connected fill does not cross."""
    out = np.zeros(window.count, dtype=bool)
    if not len(lines):
        return out
    lines = np.asarray(lines, dtype=float).reshape(-1, 4)
    a, b = lines[:, :2], lines[:, 2:]
    length = np.hypot(*(b - a).T)
    cut = np.minimum(END_SLACK * window.size, 0.5 * length) / np.maximum(length, 1e-12)
    shortened = np.hstack([a + cut[:, None] * (b - a), b - cut[:, None] * (b - a)])
    raster = CellGrid(window.size)
    raster.mark_along(shortened)
    ii, jj = np.nonzero(raster.mask)
    at = window.flat(ii + raster.i0, jj + raster.j0)
    out[at[at >= 0]] = True
    return out


def reachable_from(window: Window, open_cells: np.ndarray, here: np.ndarray) -> np.ndarray:
    """Flat mask of the open cells 4-connected to the open cell nearest to ``here`` (m)."""
    labels, _ = ndimage.label(open_cells.reshape(window.shape), structure=_FOUR)
    labels = labels.ravel()
    start = nearest_open(window, open_cells, here)
    if start < 0:
        return np.zeros(window.count, dtype=bool)
    return labels == labels[start]


def nearest_open(window: Window, open_cells: np.ndarray, here: np.ndarray, reach: int = 3) -> int:
    """Flat index of the open cell whose centre is nearest to ``here`` (m) among the cells at most
    ``reach`` cells away from its own, -1 if there is none."""
    i, j = (int(v) for v in np.floor(np.asarray(here, dtype=float) / window.size))
    di, dj = np.meshgrid(np.arange(-reach, reach + 1), np.arange(-reach, reach + 1), indexing="ij")
    flat = window.flat(i + di.ravel(), j + dj.ravel())
    ok = flat >= 0
    flat = flat[ok]
    flat = flat[open_cells[flat]]
    if not len(flat):
        return -1
    centres = window.centres[flat]
    return int(flat[np.argmin(np.hypot(*(centres - here).T))])


def unknown_lengths(window: Window, seen: np.ndarray, p: np.ndarray, bearing: np.ndarray, distance: np.ndarray,
                    sector: float = math.radians(2.0)) -> np.ndarray:
    """Length (m) of the straight path from ``p`` to each target at ``bearing`` (rad) and
    ``distance`` (m) that runs through cells not ``seen`` (flat mask; cells outside the window
    count as not seen), by sectors of ``sector`` (rad): each sector's middle ray is sampled every
    cell from ``p`` (as far as its farthest target needs), and a target takes its sector's unseen
    length up to its own range."""
    p = np.asarray(p, dtype=float).reshape(2)
    if not len(distance):
        return np.zeros(0)
    step = window.size
    sectors = int(math.ceil(2 * math.pi / sector))
    width = 2 * math.pi / sectors
    own = np.minimum(np.floor(_turn(bearing) / width), sectors - 1).astype(np.int64)
    k = np.floor(distance / step - 0.5).astype(np.int64)  # the last sample short of the target
    need = np.zeros(sectors, dtype=np.int64)  # samples each sector's ray needs
    np.maximum.at(need, own, k + 1)
    ray = np.repeat(np.arange(sectors), need)
    first = np.cumsum(need) - need  # each sector's first sample in the flat order
    along = (np.arange(len(ray)) - first[ray] + 0.5) * step
    angle = (np.arange(sectors) + 0.5) * width
    unseen = ~_seen_at(window, seen, p[0] + along * np.cos(angle)[ray], p[1] + along * np.sin(angle)[ray])
    before = np.zeros(len(ray) + 1, dtype=np.int64)  # unseen samples before each sample, all sectors
    np.cumsum(unseen, out=before[1:])
    start = first[own]
    return (before[start + np.where(k >= 0, k + 1, 0)] - before[start]) * step


def _turn(angle: np.ndarray) -> np.ndarray:
    """``np.mod(angle, 2 pi)``: for angles in (-2 pi, 2 pi), as ``arctan2`` gives, the negative
    ones plus 2 pi, which is what ``np.mod`` computes for them (but that -0.0 stays -0.0), at a
    fraction of its time."""
    turn = 2 * math.pi
    if len(angle) and -turn < angle.min() and angle.max() < turn:
        return np.where(angle < 0, angle + turn, angle)
    return np.mod(angle, turn)


def _seen_at(window: Window, seen: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Whether the cells holding the points (``x``, ``y``) in m are ``seen`` (flat mask; outside
    the window: not seen)."""
    at = window.flat(np.floor(x / window.size), np.floor(y / window.size))
    return (at >= 0) & seen[np.maximum(at, 0)]


def unknown_along(window: Window, seen: np.ndarray, a: np.ndarray, b: np.ndarray, spacing: float) -> np.ndarray:
    """Length (m) of each segment ``a[i]`` -> ``b[i]`` ((n, 2), m) through cells not ``seen``
    (flat mask; outside the window: not seen), sampled about every ``spacing`` (m)."""
    a, b = np.asarray(a, dtype=float).reshape(-1, 2), np.asarray(b, dtype=float).reshape(-1, 2)
    if not len(a):
        return np.zeros(0)
    length = np.hypot(*(b - a).T)
    count = np.ceil(length / spacing).astype(np.int64) + 1
    segment = np.repeat(np.arange(len(a)), count)
    t = (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count) + 0.5) / np.repeat(count, count)
    d = b - a
    x = np.take(a[:, 0], segment) + t * np.take(d[:, 0], segment)
    y = np.take(a[:, 1], segment) + t * np.take(d[:, 1], segment)
    unseen = ~_seen_at(window, seen, x, y)
    return np.bincount(segment, weights=unseen, minlength=len(a)) / count * length
