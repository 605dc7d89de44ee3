"""The belief over the source's cell: prior from the robot's own map, evidence from its readings.

The prior is uniform over where the source could be as far as the robot knows: the cells the
laser saw free, and with a lower density the cells it has not seen but could reach without
crossing a blocked cell (a mapped line or a seen wall, :mod:`.grid`): ``unknown_prior`` within
``margin`` of the seen cells, and beyond a frontier ``unknown_prior`` exp(-d / ``frontier_decay``)
up to d = ``frontier_reach``, d the distance from the nearest frontier cell through unblocked
cells (4-connected steps, so a little longer than the straight line). Space beyond the frontiers
keeps its mass until the map closes it off (a corridor that runs on beyond the laser's range may
hold the source far down it), but the farther from where the robot could enter it, the less: to hold
the source, a place deep in unknown space needs all the unseen space on the way to be free as
well, and unknown space behind a long mapped wall is reached only around the wall's end. Cells
within ``visited_radius`` of a place the robot has been are excluded (the trial would have
ended there). The posterior over (hypothesis, cell) is prior times evidence; the belief over
cells marginalises the hypotheses.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from .grid import MapLayers, Window, dilate


class Discs:
    """The cells within ``radius`` (m) of a growing set of places (where the robot has been), on
    the current window."""

    def __init__(self, radius: float):
        self.radius = radius
        self.places: list[np.ndarray] = []
        self.window: Window | None = None
        self.mask = np.zeros(0, dtype=bool)

    def add(self, points: np.ndarray) -> None:
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        self.places.extend(points)
        if self.window is not None:
            self._stamp(points)

    def on(self, window: Window) -> np.ndarray:
        """The mask (flat bool) on ``window``, re-stamped when the window changed."""
        if window != self.window:
            self.window = window
            self.mask = np.zeros(window.count, dtype=bool)
            if self.places:
                self._stamp(np.array(self.places))
        return self.mask

    def forget(self) -> None:
        self.places.clear()
        if self.window is not None:
            self.mask[:] = False

    def _stamp(self, points: np.ndarray) -> None:
        w = self.window
        if self.radius <= 0 or not len(points):
            return
        reach = int(math.ceil(self.radius / w.size))
        offsets = np.arange(-reach, reach + 1)
        di, dj = (a.ravel() for a in np.meshgrid(offsets, offsets, indexing="ij"))
        ij = np.floor(points / w.size).astype(np.int64)
        i = (ij[:, :1] + di[None]).ravel()
        j = (ij[:, 1:] + dj[None]).ravel()
        flat = w.flat(i, j)
        centres = np.column_stack([(i + 0.5) * w.size, (j + 0.5) * w.size])
        near = (flat >= 0) & (np.hypot(*(centres - np.repeat(points, len(di), axis=0)).T) <= self.radius)
        self.mask[flat[near]] = True


def log_prior(window: Window, layers: MapLayers, visited: np.ndarray, margin: float, frontier_reach: float,
              unknown_prior: float, frontier_decay: float = math.inf) -> np.ndarray:
    """Log prior density (flat; -inf where the source cannot be) of the module docstring. A blocked
    cell (a wall runs through it) holds free space on one side of the wall: it counts like unseen
    space when it borders a reachable cell (and is reached from a frontier like its neighbours)."""
    known = layers.known & layers.reachable
    beside = layers.blocked & dilate(layers.reachable.reshape(window.shape)).ravel()
    unseen = (layers.reachable & ~layers.known) | beside
    depth = frontier_distance(window, layers.frontier, layers.reachable, frontier_reach)
    out = np.full(window.count, -np.inf)
    beyond = unseen & np.isfinite(depth)
    out[beyond] = math.log(unknown_prior) - depth[beyond] / frontier_decay
    out[unseen & _within(window, known, margin)] = math.log(unknown_prior)
    out[known] = 0.0
    out[visited] = -np.inf
    return out


def frontier_distance(window: Window, frontier: np.ndarray, passable: np.ndarray, reach: float) -> np.ndarray:
    """Distance (m; inf beyond ``reach``) of every cell from the nearest ``frontier`` cell in
    4-connected steps through ``passable`` cells (flat masks); a blocked cell next to a reached
    one is reached one step later (it holds free space on that side). A breadth-first search
    that touches only each step's ring of new cells, on the grid padded by a reached border so
    that a neighbour is an index offset."""
    ni, nj = window.shape
    width = nj + 2
    out = np.full((ni + 2, width), np.inf)
    out[[0, -1], :] = out[:, [0, -1]] = -1.0  # the border: never reached again
    open_ = np.zeros((ni + 2, width), dtype=bool)
    open_[1:-1, 1:-1] = passable.reshape(ni, nj)
    out, open_ = out.ravel(), open_.ravel()
    ring = np.flatnonzero(np.pad(frontier.reshape(ni, nj), 1).ravel())
    out[ring] = 0.0
    steps = np.array([-width, width, -1, 1])
    for step in range(1, int(reach / window.size) + 1):
        if not len(ring):
            break
        near = (ring[:, None] + steps).ravel()
        fresh = np.zeros(len(out), dtype=bool)
        fresh[near[np.isinf(out[near])]] = True
        out[fresh] = step * window.size
        ring = np.flatnonzero(fresh & open_)
    return out.reshape(ni + 2, width)[1:-1, 1:-1].ravel()


def _within(window: Window, cells: np.ndarray, distance: float) -> np.ndarray:
    """The cells whose centres lie within ``distance`` (m) of a centre of ``cells`` (flat masks)."""
    if not cells.any():
        return np.zeros(window.count, dtype=bool)
    return ndimage.distance_transform_edt(~cells.reshape(window.shape)).ravel() * window.size <= distance


def posterior(scores: np.ndarray, live: np.ndarray, prior: np.ndarray) -> np.ndarray | None:
    """The normalised joint belief (K, cells) from the evidence ``scores`` (K, len(live)) on the
    flat cells ``live`` and the log prior (cells,); None when no live cell has prior mass. Only
    the live cells of finite prior are exponentiated: the others hold no belief."""
    on_live = np.take(prior, live)
    possible = np.flatnonzero(np.isfinite(on_live))
    if not len(possible):
        return None
    joint = np.take(scores, possible, axis=1) + np.take(on_live, possible)[None, :]
    best = float(joint.max())
    if not math.isfinite(best):
        return None
    joint -= best
    np.exp(joint, out=joint)
    out = np.zeros((scores.shape[0], len(prior)))
    cells = live[possible]
    for row, values in zip(out, joint):  # a row at a time: a 2-d scatter is slower
        row[cells] = values
    out /= out.sum()
    return out
