"""Following a planned path (pure geometry, m and rad): the heading a controller commands to
drive along a grid path without cutting its corners."""

from __future__ import annotations

import math

import numpy as np


def heading_along(path_xy: np.ndarray, here: np.ndarray, visible, lookahead: float) -> float:
    """Heading (rad) toward the farthest cell of ``path_xy`` (m) within ``lookahead`` (m) of the
    robot that ``visible(p, cells)`` says it sees: the grid path's staircase is pulled straight,
    but only over a short reach, so the heading keeps to the path's clearance around corners
    and through doorways."""
    near = np.hypot(*(path_xy - here).T) <= lookahead
    near[: min(2, len(near))] = True
    seen = visible(here, path_xy) & near
    far = int(np.flatnonzero(seen).max()) if seen.any() else min(1, len(path_xy) - 1)
    d = path_xy[far] - here
    return math.atan2(d[1], d[0])
