"""Motion planning on the robot's own map (paper 2.1.5: the line map's layout "is used in ...
motion planning"): when the motion target is hidden behind a wall, the heading follows the
shortest path to it through the detected area, a grid of cells the laser has seen free.

Pure numpy. Cells are grid indices (i, j) of side ``size`` (m); the grid is 8-connected.
"""

from __future__ import annotations


import numpy as np

from ...mapping.geometry import trues

_STEPS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def grid_path(free_ij: np.ndarray, start_ij: tuple[int, int], goal_ij: tuple[int, int]) -> np.ndarray:
    """Cells (k, 2) of a path with the fewest 8-connected moves from ``start_ij`` to ``goal_ij``
    through ``free_ij`` (start and goal are allowed even if not free); empty when unreachable.

    Breadth-first search whose wavefront is advanced as whole arrays; string-pulling the
    result (:func:`ffs_bullet.motion.paths.heading_along`) straightens its staircase.
    """
    pts = np.vstack([free_ij, [start_ij], [goal_ij]])
    lo = pts.min(axis=0) - 1
    rows, cols = pts.max(axis=0) - lo + 2
    free = np.zeros(rows * cols, dtype=bool)
    flat = lambda ij: (np.asarray(ij)[..., 0] - lo[0]) * cols + (np.asarray(ij)[..., 1] - lo[1])  # noqa: E731
    free[flat(free_ij)] = True
    s, g = int(flat(start_ij)), int(flat(goal_ij))
    free[[s, g]] = True  # the one-cell frame around the box stays blocked: no bounds checks
    parent = np.full(rows * cols, -1, dtype=np.int64)
    parent[s] = s
    offsets = _STEPS[:, 0] * cols + _STEPS[:, 1]
    frontier = np.array([s])
    while len(frontier) and parent[g] < 0:
        nb = (frontier[:, None] + offsets[None, :]).ravel()
        src = frontier.repeat(len(offsets))
        ok = free[nb] & (parent[nb] < 0)
        nb, src = nb[ok], src[ok]
        order = nb.argsort(kind="stable")  # each new cell's parent: the first frontier cell to reach it
        nb, src = nb[order], src[order]
        first = trues(len(nb))
        first[1:] = nb[1:] != nb[:-1]
        frontier = nb[first]
        parent[frontier] = src[first]
    if parent[g] < 0:
        return np.empty((0, 2), dtype=int)
    chain = [g]
    while chain[-1] != s:
        chain.append(int(parent[chain[-1]]))
    cells = np.array(chain[::-1])
    return np.column_stack([cells // cols + lo[0], cells % cols + lo[1]])
