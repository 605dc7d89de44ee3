"""Map images for the environment's observations: pure numpy, no physics.

Every image is a world-aligned window of ``pixels`` x ``pixels`` of side ``resolution`` (m)
centred on the believed position: pixel (row i, column j) covers x from
``cx + (j - pixels / 2) * resolution`` and y down from ``cy - (i - pixels / 2) * resolution``
(row 0 at the top). Values are 0 or 255 (uint8).

- :func:`ffs_layers`: FFS's map of the robot's own scans, kept by an FFS controller that sees
  every observation (its decisions are thrown away): detected area S_k, candidate cells C,
  discarded cells D (a cell layer marks the pixels whose centres lie in one of its cells), the
  line map L_k and the compensation lines B_k (pixels a segment passes through).
- :func:`occupancy`: the scan alone: pixels a beam crossed before its return (or its range), and
  pixels holding a return.
"""

from __future__ import annotations

import math

import numpy as np

from ..mapping import cell_ids


class Window:
    """The pixel grid of one image (see the module docstring)."""

    def __init__(self, centre, pixels: int, resolution: float):
        self.cx, self.cy = float(centre[0]), float(centre[1])
        self.pixels, self.resolution = int(pixels), float(resolution)

    def blank(self, channels: int) -> np.ndarray:
        return np.zeros((channels, self.pixels, self.pixels), np.uint8)

    def mark(self, image: np.ndarray, points: np.ndarray) -> None:
        """Set the pixels holding ``points`` (n, 2; m) to 255; points outside are ignored."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        n, r = self.pixels, self.resolution
        j = np.floor((points[:, 0] - self.cx) / r + n / 2).astype(np.int64)
        i = np.floor((self.cy - points[:, 1]) / r + n / 2).astype(np.int64)
        inside = (i >= 0) & (i < n) & (j >= 0) & (j < n)
        image[i[inside], j[inside]] = 255

    def centres(self) -> np.ndarray:
        """World coordinates (pixels * pixels, 2; m) of the pixel centres, row by row."""
        n, r = self.pixels, self.resolution
        offsets = (np.arange(n) + 0.5 - n / 2) * r
        x = np.broadcast_to(self.cx + offsets, (n, n))
        y = np.broadcast_to((self.cy - offsets)[:, None], (n, n))
        return np.column_stack([x.ravel(), y.ravel()])

    def mark_cells(self, image: np.ndarray, cell_centres: np.ndarray, size: float) -> None:
        """Set the pixels whose centres lie in a cell of side ``size`` (m) centred at one of
        ``cell_centres`` (cells of the grid anchored at the origin, as FFS's)."""
        if not len(cell_centres):
            return
        ids = np.unique(cell_ids(*np.floor(np.asarray(cell_centres) / size).astype(np.int64).T))
        px = self.centres()
        mine = cell_ids(*np.floor(px / size).astype(np.int64).T)
        at = np.minimum(np.searchsorted(ids, mine), len(ids) - 1)
        image[(ids[at] == mine).reshape(self.pixels, self.pixels)] = 255


def segment_points(segments: np.ndarray, spacing: float) -> np.ndarray:
    """Points (m) at most ``spacing`` apart along each segment ``x0, y0, x1, y1`` (k, 4), ends included."""
    segments = np.asarray(segments, dtype=float).reshape(-1, 4)
    if not len(segments):
        return np.empty((0, 2))
    d = segments[:, 2:] - segments[:, :2]
    count = np.ceil(np.hypot(d[:, 0], d[:, 1]) / spacing).astype(np.int64) + 1
    which = np.repeat(np.arange(len(segments)), count)
    first = np.repeat(np.cumsum(count) - count, count)
    t = (np.arange(count.sum()) - first) / np.repeat(np.maximum(count - 1, 1), count)
    return segments[which, :2] + t[:, None] * d[which]


def ffs_layers(snapshot: dict, centre, pixels: int, resolution: float, cell_size: float) -> np.ndarray:
    """The five FFS layers (5, pixels, pixels) of an FFS controller's ``snapshot()``."""
    window = Window(centre, pixels, resolution)
    image = window.blank(5)
    if not snapshot:
        return image
    candidate, discarded = np.asarray(snapshot["candidate"]), np.asarray(snapshot["discarded"])
    window.mark_cells(image[0], np.vstack([candidate.reshape(-1, 2), discarded.reshape(-1, 2)]), cell_size)
    window.mark_cells(image[1], candidate.reshape(-1, 2), cell_size)
    window.mark_cells(image[2], discarded.reshape(-1, 2), cell_size)
    window.mark(image[3], segment_points(snapshot["lines"], resolution / 2))
    window.mark(image[4], segment_points(snapshot["compensation"], resolution / 2))
    return image


def occupancy(scan, pixels: int, resolution: float) -> np.ndarray:
    """The scan's free and hit pixels (2, pixels, pixels) around its origin (the believed pose)."""
    x, y, _ = scan.origin
    window = Window((x, y), pixels, resolution)
    image = window.blank(2)
    half_diagonal = pixels * resolution / math.sqrt(2)
    step = resolution / 2
    reach = np.minimum(np.where(scan.hit, scan.ranges - step, scan.ranges), half_diagonal)
    samples = np.arange(0.0, half_diagonal + step, step)
    along = samples[None, :] <= reach[:, None]
    a = scan.world_angles
    px = x + samples[None, :] * np.cos(a)[:, None]
    py = y + samples[None, :] * np.sin(a)[:, None]
    window.mark(image[0], np.column_stack([px[along], py[along]]))
    window.mark(image[1], scan.hit_points())
    return image
