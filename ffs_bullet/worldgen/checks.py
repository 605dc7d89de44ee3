"""What a generated world must satisfy before it is written (checked on the loaded plan).

* The robot can reach every source from the whole start region: the free space eroded by the
  start clearance (where starts are drawn) is one connected piece, and so is the free space
  eroded by ``ROBOT_CLEARANCE_M`` (the oracle's planning clearance), which covers every source.
* At least one source is hidden (:data:`~ffs_bullet.worldgen.sources.HIDDEN_SHARE`).
"""

from __future__ import annotations

from shapely.geometry import Point

from ..world import FloorPlan
from .sources import HIDDEN_SHARE, PlacedSource

#: Clearance (m) a path to a source must keep from walls: the oracle's default planning clearance.
ROBOT_CLEARANCE_M = 0.3


def _parts(geom) -> int:
    return 0 if geom.is_empty else len(getattr(geom, "geoms", [geom]))


def problem(plan: FloorPlan, sources: list[PlacedSource]) -> str | None:
    """Why ``plan`` may not be written, or None when it may."""
    for clearance in (plan.start.clearance, ROBOT_CLEARANCE_M):
        region = plan.reachable(clearance)
        if _parts(region) != 1:
            return f"the free space eroded by {clearance:g} m is in {_parts(region)} pieces"
    region = plan.reachable(ROBOT_CLEARANCE_M)
    for s in plan.sources:
        if not region.covers(Point(s.position)):
            return f"source {s.name} is not {ROBOT_CLEARANCE_M:g} m clear of walls"
    if not any(s.visible_share < HIDDEN_SHARE for s in sources):
        return "no source is hidden from most of the free space"
    return None
