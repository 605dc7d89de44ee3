"""What the RSS-only searchers (GACRW, chemotaxis) read from their own motion: the direction of
the step they last drove."""

from __future__ import annotations

import math

import numpy as np

#: Displacement (m) below which a step counts as no motion.
MIN_MOTION = 0.02


def motion_direction(previous: np.ndarray | None, here: np.ndarray, fallback: float) -> float:
    """Direction (rad) of the displacement from ``previous`` to ``here`` (m), or ``fallback``
    (rad) when there is no previous position or the robot moved less than :data:`MIN_MOTION`."""
    if previous is not None:
        d = here - previous
        if math.hypot(d[0], d[1]) > MIN_MOTION:
            return math.atan2(d[1], d[0])
    return fallback
