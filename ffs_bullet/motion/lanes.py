"""Free lanes ahead of the robot among obstacle points (pure geometry, m and rad): how far the
robot could drive along a heading before a point enters the lane its body sweeps. The step
driver stops and follows walls by it; TGS tells open headings from walls by it."""

from __future__ import annotations

import math

import numpy as np

#: Lateral room (m) a lane keeps beside the robot's radius.
SIDE_MARGIN_M = 0.03


def lane_clearance(position: np.ndarray, heading: float, points: np.ndarray, half_width: float) -> float:
    """Distance (m) ahead of ``position`` along ``heading`` to the first point inside the lane of
    ``half_width`` (m); ``inf`` if the lane is free."""
    offsets = np.asarray(points, dtype=float).reshape(-1, 2) - position
    return float(lane_clearances(offsets[:, 0], offsets[:, 1], (heading,), half_width)[0])


def lane_clearances(dx: np.ndarray, dy: np.ndarray, headings, half_width: float) -> np.ndarray:
    """:func:`lane_clearance` along each of ``headings`` (rad) of obstacle points at offsets
    ``dx``, ``dy`` (m) from the robot, all headings in one pass."""
    c = np.array([[math.cos(h)] for h in headings])
    s = np.array([[math.sin(h)] for h in headings])
    ahead = dx * c + dy * s
    inside = (ahead > 0) & (np.abs(dy * c - dx * s) < half_width)
    return np.where(inside, ahead, math.inf).min(axis=1, initial=math.inf)
