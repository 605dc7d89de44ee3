"""Where to go next: geodesic distances on the robot's own map and what a move is expected to teach.

Distances are shortest paths over the grid's passable cells (8-connected; a diagonal move only
between two passable side cells), Dijkstra's algorithm on a sparse graph (scipy). A cell the
laser has not seen costs ``unknown_cost`` times its length: the planner is optimistic about
unknown space, as frontier planners are, but prefers paths through what it has seen.

The value of going to a place t follows infotaxis (Vergassola, Villermaux & Shraiman 2007): the
expected drop of the belief's entropy S, P(t) S + (1 - P(t)) I(t), with P(t) the belief's mass
within the success radius of t (the search would end there) and I(t) the mutual information
between the source's cell and the reading the robot would take at t. I(t) is computed for the
cells that hold most of the belief, from the predictive density of the reading: the belief's
mixture of the link model's means, each conditioned on the robot's nearest earlier observation
as the likelihood is (:mod:`.likelihood`), smoothed by the conditional error (a histogram
convolved with a Gaussian), minus the entropy of that error.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.ndimage import convolve
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ...mapping import segment_crossings
from .grid import Window, unknown_along
from .likelihood import WALL_MERGE_M, Evidence, Sight

_HALF_STEPS = ((0, 1), (1, 0), (1, 1), (1, -1))
BIN_DB = 0.5  # histogram bin of the predictive density (dB)


def cell_graph(window: Window, passable: np.ndarray, cost: np.ndarray) -> tuple[list, list, list]:
    """The grid's edges (rows, cols, weights) between ``passable`` (flat bool) cells, 8-connected
    without corner cutting; a move costs its length (m) times the mean of its cells' ``cost``."""
    ni, nj = window.shape
    grid = passable.reshape(ni, nj)
    flat = np.arange(window.count).reshape(ni, nj)
    rows, cols, weights = [], [], []
    for di, dj in _HALF_STEPS:
        a = (slice(0, ni - di), slice(max(0, -dj), nj - max(0, dj)))
        b = (slice(di, ni), slice(max(0, dj), nj - max(0, -dj)))
        ok = grid[a] & grid[b]
        if di and dj:  # no corner cutting: both side cells passable
            ok &= grid[di:, a[1]] & grid[:ni - di, b[1]]
        u, v = flat[a][ok], flat[b][ok]
        length = window.size * math.hypot(di, dj) * 0.5 * (cost[u] + cost[v])
        rows += [u, v]
        cols += [v, u]
        weights += [length, length]
    return rows, cols, weights


def distance_field(window: Window, passable: np.ndarray, cost: np.ndarray, starts: np.ndarray,
                   start_offsets: np.ndarray, limit: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
    """Geodesic distances (m; inf where unreachable or beyond ``limit``) from the robot to every
    cell, and each cell's predecessor on its shortest path (-9999 at a start or where unreached).

    ``passable`` (flat bool) cells are nodes; a move between two of them costs its length times
    the mean of their ``cost`` factors. The robot reaches each of ``starts`` (flat indices)
    after ``start_offsets`` (m)."""
    rows, cols, weights = cell_graph(window, passable, cost)
    robot = window.count  # the robot itself is an extra node, joined to the start cells
    rows.append(np.full(len(starts), robot))
    cols.append(np.asarray(starts))
    weights.append(np.maximum(np.asarray(start_offsets, dtype=float), 1e-6))
    graph = csr_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(robot + 1, robot + 1))
    dist, pred = dijkstra(graph, directed=True, indices=robot, return_predecessors=True, limit=limit)
    pred = pred[:-1]
    pred[pred == robot] = -9999
    return dist[:-1], pred


def fields_from(window: Window, passable: np.ndarray, cost: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Geodesic distances (m; inf where unreachable) from each of ``cells`` (flat) to every cell,
    (len(cells), count), on the graph of :func:`distance_field`."""
    if not len(cells):
        return np.empty((0, window.count))
    rows, cols, weights = cell_graph(window, passable, cost)
    graph = csr_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(window.count, window.count))
    return np.atleast_2d(dijkstra(graph, directed=True, indices=np.asarray(cells)))


def path_to(pred: np.ndarray, target: int) -> np.ndarray:
    """Flat cell indices from a start cell to ``target`` along the predecessors."""
    chain = [int(target)]
    while pred[chain[-1]] >= 0:
        chain.append(int(pred[chain[-1]]))
    return np.array(chain[::-1])


def capture_mass(window: Window, p: np.ndarray, radius: float) -> np.ndarray:
    """For every cell, the belief's mass in the cells whose centres lie within ``radius`` (m) of
    its centre (flat)."""
    return convolve(p.reshape(window.shape), disc(window.size, radius), mode="constant").ravel()


def disc(size: float, radius: float) -> np.ndarray:
    """The cells (a square 0/1 array, odd side) whose centres lie within ``radius`` (m) of the
    middle one's, for cells of side ``size`` (m)."""
    reach = int(radius / size)
    d = np.arange(-reach, reach + 1) * size
    return (np.hypot(*np.meshgrid(d, d, indexing="ij")) <= radius).astype(float)


def entropy(p: np.ndarray) -> float:
    """Shannon entropy (nats) of a distribution over cells."""
    q = p[p > 0]
    return float(-(q * np.log(q)).sum())


def information(evidence: Evidence, joint: np.ndarray, cells: np.ndarray, targets: np.ndarray, sight: Sight,
                var_own: np.ndarray) -> np.ndarray:
    """Mutual information (nats) between the source's cell and one observation at each of
    ``targets`` (n, 2) in m, of independent error variance ``var_own`` (n,) in dB^2, given the
    ``joint`` belief (K, m) over hypotheses and the flat ``cells`` (m,).

    I = H(z) - sum_c p(c) H(z | c): H(z) of the predictive mixture on bins of ``BIN_DB``, and
    H(z | c) that of a Gaussian with the conditional error's variance plus the spread of the
    hypotheses' means for c (what the reading says about the exponent is not counted). The
    Student-t error enters with its variance, scale^2 dof / (dof - 2)."""
    model = evidence.model
    window = evidence.window
    centres = np.take(window.centres, cells, axis=0)
    n, m = len(targets), len(cells)
    a = np.repeat(targets, m, axis=0)
    b = np.tile(centres, (n, 1))
    walls = model.walls(segment_crossings(a, b, sight.lines, WALL_MERGE_M),
                        unknown_along(window, sight.seen, a, b, 2 * window.size))
    mean = model.mean_dbm(np.hypot(*(b - a).T), walls).reshape(-1, n, m)
    var = model.sigma_shadow ** 2 + np.asarray(var_own, dtype=float)
    parents = evidence.nearest(targets)
    known = np.unique(parents[parents >= 0])
    readings = [evidence.readings[k] for k in known]
    if readings:  # the parents' errors on the cells, all in one go: (K, parents, m)
        xy = np.array([r.xy for r in readings])
        distance = np.hypot(centres[None, :, 0] - xy[:, :1], centres[None, :, 1] - xy[:, 1:])
        crossed = np.array([r.walls[cells] for r in readings]).astype(float)
        z = np.array([r.z for r in readings])
        errors = z[None, :, None] - model.mean_dbm(distance.ravel(), crossed.ravel()).reshape(-1, len(known), m)
    for at, (k, parent) in enumerate(zip(known, readings)):
        mine = np.flatnonzero(parents == k)
        cov = np.array([model.shared(math.dist(targets[i], parent.xy)) for i in mine])
        var_parent = model.sigma_shadow ** 2 + parent.var_own
        mean[:, mine, :] += (cov / var_parent)[None, :, None] * errors[:, at, None, :]
        var[mine] -= cov * cov / var_parent
    var = var * (model.dof / (model.dof - 2.0) if model.dof > 2.5 else 5.0)
    cell_mass = joint.sum(axis=0)
    given = joint / np.maximum(cell_mass, 1e-300)
    spread = np.einsum("km,knm->nm", given, mean ** 2) - np.einsum("km,knm->nm", given, mean) ** 2
    own = 0.5 * np.log(2 * math.pi * math.e * (var[:, None] + np.maximum(spread, 0.0))) @ cell_mass
    return np.array([max(0.0, _entropy_of_mixture(mean[:, i, :], joint, math.sqrt(var[i])) - own[i])
                     for i in range(n)])


def _entropy_of_mixture(mean: np.ndarray, weights: np.ndarray, sd: float) -> float:
    """Differential entropy (nats) of sum w N(mean, sd^2), on bins of ``BIN_DB``."""
    lo, hi = float(mean.min()) - 4 * sd, float(mean.max()) + 4 * sd
    hist = np.bincount(((mean - lo) / BIN_DB).astype(np.int64).ravel(), weights=weights.ravel(),
                       minlength=int((hi - lo) / BIN_DB) + 1)
    half = int(4 * sd / BIN_DB)
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) * BIN_DB / sd) ** 2)
    predictive = np.convolve(hist, kernel / kernel.sum())
    return entropy(predictive / predictive.sum()) + math.log(BIN_DB)
