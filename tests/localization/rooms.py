"""Synthetic rooms for the localization tests: wall faces as segments (m) and scans against them."""

from __future__ import annotations

import numpy as np

from ffs_bullet.mapping import synthetic_scan

# A 6 m x 4 m room with a door recess (1 m wide, 0.3 m deep) in its left wall and a pillar.
ROOM = np.array([
    [0, 0, 6, 0], [6, 0, 6, 4], [6, 4, 0, 4], [0, 4, 0, 2.5], [0, 2.5, -0.3, 2.5], [-0.3, 2.5, -0.3, 1.5],
    [-0.3, 1.5, 0, 1.5], [0, 1.5, 0, 0], [4, 1, 4.4, 1], [4.4, 1, 4.4, 1.4], [4.4, 1.4, 4, 1.4], [4, 1.4, 4, 1],
], dtype=float)

# A featureless 40 m x 2 m corridor: along it, a scan from its middle sees nothing to hold on to.
CORRIDOR = np.array([[0, 0, 40, 0], [40, 2, 0, 2]], dtype=float)


def scan_points(faces, pose, sigma=0.0, seed=0):
    """Robot-frame hit points (n, 2) in m of a synthetic scan from ``pose``."""
    scan = synthetic_scan(faces, pose, sigma=sigma, rng=np.random.default_rng(seed))
    r, a = scan.ranges[scan.hit], scan.angles[scan.hit]
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def world_points(faces, pose, sigma=0.0, seed=0):
    """World-frame hit points (n, 2) in m of a synthetic scan from ``pose``."""
    scan = synthetic_scan(faces, pose, sigma=sigma, rng=np.random.default_rng(seed))
    return scan.hit_points()
