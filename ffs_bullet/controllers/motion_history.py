"""What searchers read from their own motion: the direction of the step they last drove (GACRW,
chemotaxis) and whether they keep coming back to one spot (FFS, bayes)."""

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


def looping(visits: list[np.ndarray], here: np.ndarray, window: int, needed: int, radius: float) -> bool:
    """Add ``here`` (m) to ``visits``, the decision positions kept for the last ``window``
    decisions, and whether at least ``needed`` of them lie within ``radius`` (m) of it."""
    visits.append(np.array(here, dtype=float))
    del visits[:-window]
    if len(visits) < needed:
        return False
    d = np.asarray(visits) - here
    return int((np.einsum("ij,ij->i", d, d) < radius ** 2).sum()) >= needed
