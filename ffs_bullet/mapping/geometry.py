"""Small vectorised geometry shared by the mapping modules (coordinates in m)."""

from __future__ import annotations

import numpy as np
import shapely

MOMENTS = 6  # n, sum x, sum y, sum x^2, sum x y, sum y^2


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z component of the cross product of (..., 2) arrays."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product of (..., 2) arrays."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def columns(*cols: np.ndarray) -> np.ndarray:
    """The 1-D arrays ``cols`` (equal lengths) as the columns of one (n, len(cols)) array (a
    cheaper np.column_stack)."""
    out = np.empty((len(cols[0]), len(cols)))
    for k, c in enumerate(cols):
        out[:, k] = c
    return out


def trues(n: int) -> np.ndarray:
    """A boolean array of ``n`` True (a cheaper np.ones(n, dtype=bool))."""
    out = np.empty(n, dtype=bool)
    out.fill(True)
    return out


def rows4(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segments (n, 4) from their first and second end points ``a``, ``b`` (n, 2) each."""
    return np.concatenate([a, b], axis=1)


def prefix_moments(points: np.ndarray) -> np.ndarray:
    """(m + 1, 6) running sums of the point moments; rows ``e + 1`` minus ``s`` give points s..e."""
    x, y = points[:, 0], points[:, 1]
    terms = np.empty((len(points), MOMENTS))
    terms[:, 0], terms[:, 1], terms[:, 2], terms[:, 3], terms[:, 4], terms[:, 5] = 1.0, x, y, x * x, x * y, y * y
    out = np.zeros((len(points) + 1, MOMENTS))
    terms.cumsum(axis=0, out=out[1:])
    return out


def fit_moments(moments: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Total-least-squares lines of point sets given by their moments (k, 6).

    Returns the centroids (k, 2), unit directions (k, 2) and the mean squared perpendicular
    residuals (k,) in m^2.
    """
    n = moments[:, 0]
    cx, cy = moments[:, 1] / n, moments[:, 2] / n
    sxx = moments[:, 3] / n - cx * cx
    sxy = moments[:, 4] / n - cx * cy
    syy = moments[:, 5] / n - cy * cy
    theta = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
    half = 0.5 * (sxx + syy)
    residual = np.maximum(half - np.hypot(0.5 * (sxx - syy), sxy), 0.0)
    return columns(cx, cy), columns(np.cos(theta), np.sin(theta)), residual


def along(points: np.ndarray, centre: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Signed position (m) of points along lines through ``centre`` with unit ``direction``."""
    return dot(points - centre, direction)


def segment_lengths(segments: np.ndarray) -> np.ndarray:
    """Lengths (m) of (k, 4) segments x0, y0, x1, y1."""
    return np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1])


def boundary_edges(area) -> tuple[np.ndarray, np.ndarray]:
    """Edges (k, 4) of every ring of a polygonal ``area`` and the ring index of each (ascending)."""
    if area.geom_type == "Polygon" and not shapely.get_num_interior_rings(area):
        coords = shapely.get_coordinates(area)  # one ring: no ring objects to build
        ring = np.zeros(len(coords), dtype=np.intp)
    else:
        coords, ring = shapely.get_coordinates(shapely.get_rings(shapely.get_parts(area)), return_index=True)
    same = ring[1:] == ring[:-1]
    return rows4(coords[:-1], coords[1:]).compress(same, axis=0), ring[:-1].compress(same)
