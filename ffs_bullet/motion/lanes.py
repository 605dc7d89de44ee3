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
    return offsets_clearance(np.asarray(points, dtype=float).reshape(-1, 2) - position, heading, half_width)


def offsets_clearance(offsets: np.ndarray, heading: float, half_width: float) -> float:
    """:func:`lane_clearance` of obstacle points given as offsets (m) from the robot."""
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = offsets[:, 0], offsets[:, 1]
    ahead = dx * c + dy * s
    inside = (ahead > 0) & (np.abs(dy * c - dx * s) < half_width)
    return float(np.min(ahead, where=inside, initial=math.inf))
