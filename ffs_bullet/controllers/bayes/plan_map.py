"""The floor plan as the searcher's map: what the belief searcher reads from its own
:class:`~ffs_bullet.mapping.LineMap`, given instead by the true plan (for ``bayes-map``).

The lines are the faces of the walls toward the free space (the rings of its boundary, as a
laser that had seen everything would map them), the detected area S_k is the whole free space,
and no surface is seen off the lines (every wall is a line). So the map's layers
(:func:`~.grid.map_layers`) close every wall, know every free cell and have no frontier. Scans
do not change it.
"""

from __future__ import annotations

import numpy as np

from ...mapping import MappingConfig
from ...mapping.cells import CellGrid
from ...mapping.geometry import boundary_edges
from ...mapping.visibility import Sight, visible


class PlanMap:
    """The :class:`~ffs_bullet.mapping.LineMap` interface of a floor plan (module docstring)."""

    def __init__(self, plan, config: MappingConfig = MappingConfig()):
        self.config = config
        self.detected = plan.free_space
        lines, _ = boundary_edges(plan.free_space)
        lines = lines[np.hypot(lines[:, 2] - lines[:, 0], lines[:, 3] - lines[:, 1]) > 0]
        lines.flags.writeable = False
        self.lines = lines
        self._cells: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._sight: Sight | None = None

    def update(self, scan) -> None:
        """Scans add nothing to the true plan."""

    def detected_cells(self, size: float) -> tuple[np.ndarray, np.ndarray]:
        """Centres (n, 2) in m and ids (n,) of the cells of side ``size`` (m) whose centres lie in
        the free space (as :meth:`LineMap.detected_cells <ffs_bullet.mapping.LineMap.detected_cells>`)."""
        size = float(size)
        if size not in self._cells:
            grid = CellGrid(size)
            grid.add_area(self.detected)
            self._cells[size] = grid.cells()
        return self._cells[size]

    def on_seen_surface(self, points) -> np.ndarray:
        """No point is on a surface seen off the lines: every wall is a line."""
        return np.zeros(len(np.asarray(points, dtype=float).reshape(-1, 2)), dtype=bool)

    def visible_from(self, p, targets, max_distance: float | None = None) -> np.ndarray:
        """True where the segment from ``p`` (2,) to each of ``targets`` (n, 2) crosses no wall face."""
        p = np.asarray(p, dtype=float).reshape(2)
        if self._sight is None or not (self._sight.p == p).all():
            self._sight = Sight(p, self.lines)
        return visible(p, targets, self.lines, max_distance, self._sight)
