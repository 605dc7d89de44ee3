"""Geodesic shortest paths through a floor plan's free space (visibility graph, pure shapely).

The robot centre keeps ``clearance`` metres from walls: the graph's vertices are the corners of
the free space eroded by ``clearance`` (where shortest paths bend), and an edge is valid when
its segment stays inside the free space eroded by ``slack`` (<= clearance), so that starts and
goals in narrower places still connect. Lengths in metres.
"""

from __future__ import annotations

import functools
import heapq
import math

import numpy as np
import shapely
from shapely.geometry import Point
from shapely.ops import nearest_points

from .world import FloorPlan

GRAPHS_KEPT = 8  # visibility graphs a process keeps (the most recently used)


class VisibilityGraph:
    """Shortest paths between points of a plan's free space; build once per (plan, clearance)."""

    def __init__(self, plan: FloorPlan, clearance: float, slack: float):
        self.region = plan.reachable(slack)
        shapely.prepare(self.region)
        self._inner = self.region.buffer(-0.01)  # points snap a little inside, off the boundary
        corners = []
        for poly in getattr(plan.reachable(clearance), "geoms", [plan.reachable(clearance)]):
            for ring in [poly.exterior, *poly.interiors]:
                corners.extend(ring.coords[:-1])
        self.nodes = np.array(corners, dtype=float).reshape(-1, 2)
        n = len(self.nodes)
        ii, jj = np.triu_indices(n, k=1)
        ok = self._visible(self.nodes[ii], self.nodes[jj])
        self.adjacency: list[list[tuple[int, float]]] = [[] for _ in range(n)]
        for i, j in zip(ii[ok], jj[ok]):
            d = float(np.hypot(*(self.nodes[i] - self.nodes[j])))
            self.adjacency[i].append((j, d))
            self.adjacency[j].append((i, d))

    def _visible(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        if len(a) == 0:
            return np.zeros(0, dtype=bool)
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        return shapely.covers(self.region, lines)

    def snap(self, p: tuple[float, float]) -> np.ndarray:
        """``p`` moved onto the region if it lies outside (the nearest point of the region)."""
        pt = Point(p)
        if self.region.covers(pt):
            return np.array(p, dtype=float)
        q = nearest_points(self._inner if not self._inner.is_empty else self.region, pt)[0]
        return np.array([q.x, q.y])

    def shortest_path(self, start: tuple[float, float], goal: tuple[float, float]) -> np.ndarray:
        """Waypoints from ``start`` to ``goal`` (both snapped onto the region); ``(k, 2)`` array.
        Returns an empty array when no path exists."""
        s, g = self.snap(start), self.snap(goal)
        if self._visible(s[None], g[None])[0]:
            return np.array([s, g])
        n = len(self.nodes)
        from_s = self._visible(np.repeat(s[None], n, 0), self.nodes) if n else np.zeros(0, bool)
        to_g = self._visible(self.nodes, np.repeat(g[None], n, 0)) if n else np.zeros(0, bool)
        dist_s = np.hypot(*(self.nodes - s).T)
        dist_g = np.hypot(*(self.nodes - g).T)
        best = np.full(n, math.inf)
        prev = np.full(n, -1)
        heap = []
        for i in np.flatnonzero(from_s):
            best[i] = dist_s[i]
            heapq.heappush(heap, (best[i], int(i)))
        goal_cost, goal_prev = math.inf, -1
        while heap:
            d, i = heapq.heappop(heap)
            if d > best[i] or d >= goal_cost:
                continue
            if to_g[i] and d + dist_g[i] < goal_cost:
                goal_cost, goal_prev = d + dist_g[i], i
            for j, w in self.adjacency[i]:
                if d + w < best[j]:
                    best[j] = d + w
                    prev[j] = i
                    heapq.heappush(heap, (best[j], j))
        if goal_prev < 0:
            return np.empty((0, 2))
        chain = [g]
        i = goal_prev
        while i >= 0:
            chain.append(self.nodes[i])
            i = prev[i]
        chain.append(s)
        return np.array(chain[::-1])


def path_length(points: np.ndarray) -> float:
    """Length (m) of a polyline given as an ``(k, 2)`` array."""
    if len(points) < 2:
        return 0.0
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def visibility_graph(plan: FloorPlan, clearance: float = 0.3, slack: float | None = None) -> VisibilityGraph:
    """The plan's visibility graph for ``clearance`` (m), built once per process for each
    (plan, clearance, slack) and then shared (plans compare by content)."""
    slack = min(clearance, plan.start.clearance) if slack is None else slack
    return _graph(plan, round(clearance, 6), round(slack, 6))


@functools.lru_cache(maxsize=GRAPHS_KEPT)
def _graph(plan: FloorPlan, clearance: float, slack: float) -> VisibilityGraph:
    return VisibilityGraph(plan, clearance, slack)


def geodesic_distance(plan: FloorPlan, start: tuple[float, float], goal: tuple[float, float],
                      clearance: float = 0.3) -> float:
    """Length (m) of the shortest path from ``start`` to ``goal``; ``inf`` if there is none."""
    path = visibility_graph(plan, clearance).shortest_path(start, goal)
    return path_length(path) if len(path) else math.inf

