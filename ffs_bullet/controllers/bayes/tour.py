"""Looking further than one move: the expected path of a search tour over the belief.

**Clusters.** The belief is summarised by a few places of mass: greedily, the reachable cell whose
disc of ``radius`` holds the most belief, its disc then taken out, and again, up to ``k`` places.

**Expected tour.** A searcher that goes to the clusters one after the other finds the source in
cluster i after the path L_i to it, so a tour costs sum_i w_i L_i / sum_i w_i. The order is the
search-theory index rule (the next cluster is the one of most mass per metre from where the
robot is, after Blackwell's rule for searching boxes): a near cluster that is cheap to refute
comes before a far one of the same mass. The expected tour from a candidate place, plus the path
to it, is the candidate's expected remaining path.

**Cover tour.** When the belief lies within a metre or two but no place holds ``commit_mass`` of
it, the cells holding most of it are visited in a greedy nearest-neighbour tour, each stop
covering the cells within the success radius of it.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import convolve

from .grid import Window
from .planner import capture_mass, disc


def clusters(window: Window, belief: np.ndarray, eligible: np.ndarray, radius: float, k: int,
             floor: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """Up to ``k`` cluster places (flat cells among ``eligible``) and the belief's mass in the disc
    of ``radius`` (m) around each, discs taken out one after the other; a cluster holds at least
    ``floor`` of the belief."""
    kernel = disc(window.size, radius)
    r = len(kernel) // 2
    p = np.array(belief, dtype=float).reshape(window.shape)
    mass = capture_mass(window, p.ravel(), radius).reshape(window.shape)
    cells, masses = [], []
    for _ in range(k):
        best = int(np.argmax(np.where(eligible, mass.ravel(), -1.0)))
        if not eligible[best] or mass.flat[best] < floor:
            break
        cells.append(best)
        masses.append(float(mass.flat[best]))
        # take the disc out: its mass leaves the discs of the cells within 2 r of it
        bi, bj = divmod(best, window.nj)
        near = (slice(max(bi - 2 * r, 0), min(bi + 2 * r + 1, window.ni)),
                slice(max(bj - 2 * r, 0), min(bj + 2 * r + 1, window.nj)))
        ii, jj = np.ogrid[near]
        inside = np.hypot((ii - bi) * window.size, (jj - bj) * window.size) <= radius
        taken = np.where(inside, p[near], 0.0)
        p[near] -= taken
        mass[near] -= convolve(taken, kernel, mode="constant")
    return np.array(cells, dtype=np.int64), np.array(masses)


def expected_tour(start: np.ndarray, between: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """Expected path (m) to the source of a tour over clusters, from each of n places.

    ``start`` (n, K): distance (m) from each place to each cluster; ``between`` (K, K): between
    the clusters; ``mass`` (K,): their belief. Clusters out of reach (inf) are left out. Each
    tour takes next the cluster of most mass per metre from where it is."""
    start = np.atleast_2d(np.asarray(start, dtype=float))
    mass = np.asarray(mass, dtype=float)
    out = np.full(len(start), np.inf)
    for i, d0 in enumerate(start):
        left = np.isfinite(d0) & (mass > 0)
        total = mass[left].sum()
        if total <= 0:
            continue
        d, walked, cost = d0, 0.0, 0.0
        while left.any():
            index = np.where(left, mass / np.maximum(d, 1e-9), -np.inf)
            nxt = int(np.argmax(index))
            if not np.isfinite(d[nxt]):
                break
            walked += d[nxt]
            cost += mass[nxt] * walked
            left[nxt] = False
            d = between[nxt]
        out[i] = cost / total
    return out


def mass_cells(belief: np.ndarray, share: float) -> np.ndarray:
    """The most likely flat cells that hold ``share`` of the belief, most likely first."""
    order = np.argsort(-belief, kind="stable")
    held = np.cumsum(belief[order])
    return order[:int(np.searchsorted(held, share * held[-1])) + 1]


def cover_tour(points: np.ndarray, first_cost: np.ndarray, radius: float) -> np.ndarray:
    """A greedy nearest-neighbour tour (indices into ``points`` (m, 2), in m) whose stops pass
    within ``radius`` (m) of every point: the first stop is the point of least ``first_cost``
    (m, e.g. the path from the robot), each next one the nearest point not yet covered."""
    points = np.asarray(points, dtype=float)
    left = np.ones(len(points), dtype=bool)
    cost = np.asarray(first_cost, dtype=float)
    stops = []
    while left.any():
        k = int(np.argmin(np.where(left, cost, np.inf)))
        stops.append(k)
        gap = np.hypot(*(points - points[k]).T)
        left &= gap > radius
        cost = gap
    return np.array(stops, dtype=np.int64)
