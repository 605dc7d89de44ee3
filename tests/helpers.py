"""Helpers shared by the tests (importable as ``helpers``: tests/ is on the path)."""

from __future__ import annotations

import math
from statistics import NormalDist


def box_world(width: float = 8.0, height: float = 2.0, **extra) -> dict:
    """A closed rectangular room as a world document (for tests that mutate one)."""
    doc = {"name": "box", "walls": [{"polyline": [[0, 0], [width, 0], [width, height], [0, height]], "closed": True}],
           "sources": [{"name": "A", "position": [width / 2, height / 2]}]}
    doc.update(extra)
    return doc


def truncated_variance(sigma: float, bound: float = math.pi) -> float:
    """Variance (rad^2) of N(0, sigma^2) truncated to [-bound, bound], in closed form."""
    a = bound / sigma
    n = NormalDist()
    return sigma**2 * (1 - 2 * a * n.pdf(a) / (n.cdf(a) - n.cdf(-a)))


def without_timing(row: dict) -> dict:
    """A batch row without what depends on the machine's speed (wall time, decision timings,
    the scan matcher's CPU time per match)."""
    info = {k: v for k, v in row.get("info", {}).items() if not k.startswith("decision_ms")}
    if "estimator" in info:
        info["estimator"] = {k: v for k, v in info["estimator"].items() if not k.startswith("match_ms")}
    return {**{k: v for k, v in row.items() if k != "wall_time_s"}, "info": info}
