"""Plane vectors and segments (m), numpy only: the small geometry that the mapping, the
controllers and the gradient-field analysis share. Segments are rows x0, y0, x1, y1."""

from __future__ import annotations

import numpy as np


def unit(v: np.ndarray) -> np.ndarray:
    """``v`` scaled to length 1 along its last axis: a (2,) vector or the rows of an (n, 2)
    array; a zero vector stays zero."""
    v = np.asarray(v, dtype=float)
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(norm > 0, norm, 1.0)


def unit_vectors(points: np.ndarray, origin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(U, r): unit vectors (n, 2) from ``origin`` to each of ``points`` and the distances r (n,)
    in m; U = 0 where r = 0."""
    points = np.asarray(points, dtype=float)
    dx, dy = points[:, 0] - origin[0], points[:, 1] - origin[1]
    r = np.hypot(dx, dy)
    scale = np.where(r > 0, r, 1.0)
    u = np.empty((len(r), 2))
    u[:, 0], u[:, 1] = dx / scale, dy / scale  # x and y columns: no (n, 2) broadcasting
    return u, r


def point_segment_distances(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance (m) from each of ``points`` (n, 2) to each of ``segments`` (k, 4): an (n, k) array."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    segments = np.asarray(segments, dtype=float).reshape(-1, 4)
    px, py = points[:, 0:1], points[:, 1:2]  # x and y columns: no (n, k, 2) arrays
    ax, ay = segments[:, 0], segments[:, 1]
    abx, aby = segments[:, 2] - ax, segments[:, 3] - ay
    t = ((px - ax) * abx + (py - ay) * aby) / np.maximum(abx * abx + aby * aby, 1e-12)
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    dx, dy = px - (ax + t * abx), py - (ay + t * aby)
    return np.sqrt(dx * dx + dy * dy)


def nearest_segment_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance (m) from each of ``points`` (n, 2) to the nearest of ``segments`` (k, 4); inf
    without segments."""
    if len(segments) == 0 or len(points) == 0:
        return np.full(len(points), np.inf)
    return point_segment_distances(points, segments).min(axis=1)
