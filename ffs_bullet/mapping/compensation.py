"""The compensation line set B_k: the boundary of S_k that neither L_k nor a seen surface explains.

A boundary point is explained when it lies within ``explain_distance`` of a line, i.e. inside
the line's capsule. A capsule is convex, so along a straight boundary edge the explained part
for one line is a single parameter interval, computed in closed form (slab for the side,
quadratic for the round caps). The union of these intervals is removed from each edge. What is
left is cut into parts of half a surface cell, and the parts in the cells of a surface the laser
saw off the lines (a raster marked along the scans' surface edges, :mod:`.view`) are removed
too: boundary along a wall too sparsely hit for a line is no frontier. What remains, chained
along the boundary rings, is B_k once chains shorter than ``min_compensation_length`` (slivers
at line ends) are dropped.
"""

from __future__ import annotations

import numpy as np

from .cells import CellGrid
from .geometry import boundary_edges, columns, segment_lengths, trues


def compensation_lines(area, lines: np.ndarray, explain: float, min_length: float, surface: CellGrid) -> np.ndarray:
    """B_k as segments (k, 4) x0, y0, x1, y1 (m): ``area``'s boundary beyond ``explain`` (m) of
    ``lines`` (n, 4) and outside the cells of ``surface``, in chains of at least ``min_length`` (m)."""
    if area.is_empty:
        return np.empty((0, 4))
    edges, ring = boundary_edges(area)
    edge_id, lo, hi = _explained(edges, lines, explain)
    piece_edge, t0, t1 = _uncovered(edges, *_complement(len(edges), edge_id, lo, hi), surface)
    x, y, ex, ey = _starts_and_steps(edges, piece_edge)
    pieces = columns(x + ex * t0, y + ey * t0, x + ex * t1, y + ey * t1)
    keep = _long_chains(pieces, piece_edge, t0, t1, ring, min_length)
    return pieces.compress(keep, axis=0)


def _starts_and_steps(edges: np.ndarray, which: np.ndarray):
    """x0, y0 and x1 - x0, y1 - y0 of the ``edges`` (k, 4) of indices ``which``, as columns
    (gathered with ``take``: fancy indexing rows of a 2-D array costs several times more)."""
    seg = edges.take(which, axis=0)
    x, y = seg[:, 0], seg[:, 1]
    return x, y, seg[:, 2] - x, seg[:, 3] - y


def _explained(edges: np.ndarray, lines: np.ndarray, eps: float):
    """(edge index, t_lo, t_hi) of each explained interval of an edge by a nearby line."""
    if not len(lines):
        return np.empty(0, dtype=np.int64), np.empty(0), np.empty(0)
    edge_id, line_id = _near_boxes(edges, lines, eps)
    n = len(edge_id)
    ax, ay, ex, ey = _starts_and_steps(edges, edge_id)
    lx, ly = lines[:, 0], lines[:, 1]
    wx, wy = lines[:, 2] - lx, lines[:, 3] - ly
    wlen = np.maximum(np.hypot(wx, wy), 1e-12)
    ux, uy = (wx / wlen).take(line_id), (wy / wlen).take(line_id)
    rx, ry = ax - lx.take(line_id), ay - ly.take(line_id)
    # the slab of the capsule's side (across the line) and of its length (along it), then its
    # two round caps, each as one array pass over every pair
    across = np.concatenate([ux * ry - uy * rx, ux * rx + uy * ry])
    rate = np.concatenate([ux * ey - uy * ex, ux * ex + uy * ey])
    low, high = np.zeros(2 * n), np.concatenate([np.zeros(n), wlen.take(line_id)])
    low[:n], high[:n] = -eps, eps
    slab_lo, slab_hi = _linear_interval(across, rate, low, high)
    cap_lo, cap_hi = _disc_interval(np.concatenate([rx, ax - lines[:, 2].take(line_id)]),
                                    np.concatenate([ry, ay - lines[:, 3].take(line_id)]),
                                    np.concatenate([ex, ex]), np.concatenate([ey, ey]), eps)
    c_lo = np.concatenate([np.maximum(slab_lo[:n], slab_lo[n:]), cap_lo]).reshape(3, n)
    c_hi = np.concatenate([np.minimum(slab_hi[:n], slab_hi[n:]), cap_hi]).reshape(3, n)
    ok = c_lo <= c_hi
    lo = np.maximum(np.where(ok, c_lo, np.inf).min(axis=0), 0.0)
    hi = np.minimum(np.where(ok, c_hi, -np.inf).max(axis=0), 1.0)
    ok = lo < hi
    return edge_id[ok], lo[ok], hi[ok]


def _near_boxes(edges: np.ndarray, lines: np.ndarray, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """(edge, line) pairs whose bounding boxes, the lines' grown by ``eps``, overlap, by edge and line."""
    ex0, ex1 = np.minimum(edges[:, 0], edges[:, 2]), np.maximum(edges[:, 0], edges[:, 2])
    ey0, ey1 = np.minimum(edges[:, 1], edges[:, 3]), np.maximum(edges[:, 1], edges[:, 3])
    lx0, lx1 = np.minimum(lines[:, 0], lines[:, 2]) - eps, np.maximum(lines[:, 0], lines[:, 2]) + eps
    ly0, ly1 = np.minimum(lines[:, 1], lines[:, 3]) - eps, np.maximum(lines[:, 1], lines[:, 3]) + eps
    overlap = (ex0[:, None] <= lx1) & (ex1[:, None] >= lx0) & (ey0[:, None] <= ly1) & (ey1[:, None] >= ly0)
    return np.divmod(overlap.ravel().nonzero()[0], len(lines))


def _linear_interval(f0, f1, low, high):
    """Interval of t where low <= f0 + f1 t <= high (empty as lo > hi)."""
    flat = np.abs(f1) < 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        ta, tb = (low - f0) / f1, (high - f0) / f1
    inside = (f0 >= low) & (f0 <= high)
    lo = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(ta, tb))
    hi = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(ta, tb))
    return lo, hi


def _disc_interval(rx, ry, ex, ey, eps):
    """Interval of t where |(rx, ry) + (ex, ey) t| <= eps."""
    qa = ex * ex + ey * ey
    qb = ex * rx + ey * ry
    qc = (rx * rx + ry * ry) - eps * eps
    disc = qb * qb - qa * qc
    root = np.sqrt(np.maximum(disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        lo, hi = (-qb - root) / qa, (-qb + root) / qa
    good = (disc >= 0) & (qa > 0)
    return np.where(good, lo, np.inf), np.where(good, hi, -np.inf)


def _complement(n_edges: int, edge_id, lo, hi):
    """Uncovered (edge, t0, t1) pieces of [0, 1] on every edge given covered intervals."""
    # by edge, then by start (they usually come so: the sort only when not)
    step = edge_id[1:] - edge_id[:-1]
    if not ((step > 0) | ((step == 0) & (lo[1:] >= lo[:-1]))).all():
        order = np.lexsort((lo, edge_id))
        edge_id, lo, hi = edge_id[order], lo[order], hi[order]
    reach = np.maximum.accumulate(hi + 2.0 * edge_id) - 2.0 * edge_id if len(hi) else hi
    first = trues(len(edge_id))
    first[1:] = edge_id[1:] != edge_id[:-1]
    last = trues(len(edge_id))
    last[:-1] = first[1:]
    before = np.zeros(len(reach))
    before[1:] = np.where(first[1:], 0.0, reach[:-1])
    gap = lo > before
    bare = (np.bincount(edge_id, minlength=n_edges) == 0).nonzero()[0]
    tail = last & (reach < 1.0)
    pe = np.concatenate([edge_id[gap], edge_id[tail], bare])
    t0 = np.concatenate([before[gap], reach[tail], np.zeros(len(bare))])
    t1 = np.concatenate([lo[gap], np.ones(tail.sum() + len(bare))])
    # by edge, then by start: within an edge the gaps come in order and its tail after them,
    # so a stable sort by edge alone orders them as a sort by (edge, start) would
    order = pe.argsort(kind="stable")
    return pe[order], t0[order], t1[order]


def _uncovered(edges: np.ndarray, piece_edge, t0, t1, surface: CellGrid):
    """The pieces (edge, t0, t1) cut where they run through cells of ``surface``: each piece is
    cut into parts of at most half a cell, and the parts whose midpoints are in a marked cell
    are left out."""
    ax, ay, ex, ey = _starts_and_steps(edges, piece_edge)
    length = (t1 - t0) * np.hypot(ex, ey)
    count = np.maximum(np.ceil(length / (surface.size / 2)), 1).astype(np.int64)
    start = count.cumsum() - count
    piece = np.arange(len(count)).repeat(count)
    k = np.arange(len(piece)) - start.repeat(count)
    lo = t0[piece] + ((t1 - t0) / count)[piece] * k  # part k of a piece starts at t0 + k span
    lo[start] = t0
    hi = np.empty(len(lo))  # and ends where the next starts, the last at t1
    hi[:-1] = lo[1:]
    hi[start + count - 1] = t1
    mid = 0.5 * (lo + hi)
    keep = (~surface.near_marked_xy(ax[piece] + ex[piece] * mid, ay[piece] + ey[piece] * mid)).nonzero()[0]
    first = trues(len(keep))
    first[1:] = keep[1:] != keep[:-1] + 1
    first[1:] |= piece[keep[1:]] != piece[keep[:-1]]
    last = trues(len(keep))
    last[:-1] = first[1:]
    return piece_edge[piece[keep[first]]], lo[keep[first]], hi[keep[last]]


def _long_chains(pieces, piece_edge, t0, t1, ring, min_length) -> np.ndarray:
    """Mask of pieces in chains (pieces joined end to start along a ring) of at least ``min_length``."""
    if not len(pieces):
        return np.zeros(0, dtype=bool)
    r = ring[piece_edge]
    joins = np.zeros(len(pieces), dtype=bool)
    joins[1:] = (r[1:] == r[:-1]) & (piece_edge[1:] == piece_edge[:-1] + 1) & (t0[1:] == 0.0) & (t1[:-1] == 1.0)
    chain = (~joins).cumsum() - 1
    # a chain that reaches the ring's last edge and one that starts at its first edge are one chain
    ring_first = ring.searchsorted(r, side="left")
    ring_last = ring.searchsorted(r, side="right") - 1
    head = (piece_edge == ring_first) & (t0 == 0.0)
    tail = (piece_edge == ring_last) & (t1 == 1.0)
    label = chain.copy()
    for h in (head & ~joins).nonzero()[0]:
        t = (tail & (r == r[h])).nonzero()[0]
        if len(t) and chain[t[-1]] != chain[h]:
            label[chain == chain[t[-1]]] = chain[h]
    total = np.bincount(label, weights=segment_lengths(pieces), minlength=chain.max() + 1)
    return total[label] >= min_length
