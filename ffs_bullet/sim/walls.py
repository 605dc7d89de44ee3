"""The walls of a floor plan as one triangle mesh, the scene's static wall body.

Each wall is a box over its footprint (the segment extended by half the thickness at both ends,
so walls that meet at a corner close it, and half the thickness to each side) from the floor to
``height``: 8 vertices and 12 outward-facing triangles. A ray test against triangles is exact
(to rounding) and cheaper than against PyBullet box shapes, which it casts by an iterative convex
cast (off by up to a few millimetres); one mesh also has no limit on the number of walls.
"""

from __future__ import annotations

import numpy as np

#: Corners of a unit box footprint (u along the wall, v across it), counter-clockwise from above.
_CORNERS = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float)
#: Triangles of a box whose vertices 0-3 are the bottom corners and 4-7 the top ones.
_TRIANGLES = np.array([(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
                       (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)])


def wall_mesh(walls, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (m, shape (8 n, 3)) and triangle vertex indices (shape (12 n, 3)) of ``n``
    walls (:class:`~ffs_bullet.world.Wall`) as boxes ``height`` m tall standing on z = 0."""
    mid = np.array([w.midpoint for w in walls], dtype=float).reshape(-1, 2)
    half_u = np.array([(w.length + w.thickness) / 2 for w in walls], dtype=float)
    half_v = np.array([w.thickness / 2 for w in walls], dtype=float)
    angle = np.array([w.angle for w in walls], dtype=float)
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    u, v = _CORNERS[:, 0] * half_u[:, None], _CORNERS[:, 1] * half_v[:, None]  # (n, 4)
    x, y = mid[:, :1] + c * u - s * v, mid[:, 1:] + s * u + c * v
    ring = np.stack([x, y], axis=-1)  # (n, 4, 2)
    n = len(ring)
    bottom = np.concatenate([ring, np.zeros((n, 4, 1))], axis=-1)
    top = np.concatenate([ring, np.full((n, 4, 1), float(height))], axis=-1)
    vertices = np.concatenate([bottom, top], axis=1).reshape(-1, 3)
    triangles = (_TRIANGLES[None] + 8 * np.arange(n)[:, None, None]).reshape(-1, 3)
    return vertices, triangles
