"""The oracle: knows the floor plan and the source, follows the geodesic shortest path.

It is the lower bound every searcher is compared against. Each decision replans from the
current position on the plan's visibility graph (:mod:`ffs_bullet.paths`) and steps toward the
next waypoint, never past it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..observation import Decision, Observation
from ..paths import visibility_graph
from .base import Controller
from .params import param


@dataclass(frozen=True)
class OracleParams:
    clearance: float = param(0.3, 0.18, 1.0, help="distance (m) the planned path keeps from walls", tunable=False)


class OracleController(Controller):
    name = "oracle"
    reads_scan = False
    Params = OracleParams
    privileged = True
    uses_radio = False

    def bind_world(self, plan, source, radio=None) -> None:
        self.graph = visibility_graph(plan, self.params.clearance)
        self.goal = np.array(source.position, dtype=float)

    def decide(self, obs: Observation) -> Decision:
        here = obs.position
        path = self.graph.shortest_path(tuple(here), tuple(self.goal))
        if len(path) < 2:
            return Decision(heading=obs.pose[2], step_length=0.0, mode="no-path", done=True, reason="no_path")
        for waypoint in path[1:]:
            gap = waypoint - here
            dist = math.hypot(*gap)
            if dist > 0.02:
                break
        heading = math.atan2(gap[1], gap[0])
        return Decision(heading=heading, step_length=min(self.task.step_length, dist),
                        target=(float(waypoint[0]), float(waypoint[1])), mode="geodesic")
