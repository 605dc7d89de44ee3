"""The robot's own map (paper 2.1.2, Fig. 3): line map L_k, detected area S_k, compensation B_k.

Each :meth:`LineMap.update` extracts segments from a world-frame scan, fuses them into L_k,
cuts out of L_k what the scan saw through (:mod:`.clearing`), and grows S_k by the scan's free
polygon (whose wall edges are snapped onto L_k). The polygon's edges along surfaces the laser
saw off the lines mark a raster of cells (``surface_cell`` m, as large as the explored extent,
whatever the number of scans) that explains S_k's boundary there, so that B_k is only where
the view ended in the open. B_k, the cells of S_k and the cells of B_k are derived on demand
and cached until the next update; the cells of S_k and the surface raster are kept
incrementally, since both only grow, and the lines as seen from the scan's origin (a
:class:`~.visibility.Sight`) serve the line-of-sight tests of the decision taken there.
"""

from __future__ import annotations

from collections import OrderedDict, deque

import numpy as np

from ..errors import InputError
from ..observation import LaserScan
from .area import DetectedArea
from .beams import clean_beams, crossings, fill_dropouts
from .cells import CellGrid, cut_segments
from .clearing import seen_through
from .compensation import compensation_lines
from .config import MappingConfig
from .extract import extract_segments
from .fusion import LineStore
from .view import build_view
from .visibility import Sight, visible

RECENT_VIEWS = 8  # free polygons kept to bring cell rasters up to date incrementally
CELL_SIZES = 4  # cell sizes whose rasters are kept


class LineMap:
    """L_k, S_k and B_k built from the scans given to :meth:`update`, never from the world."""

    def __init__(self, config: MappingConfig = MappingConfig()):
        self.config = config
        self._store = LineStore(config)
        self._area = DetectedArea(config.area_tolerance)
        self._surface = CellGrid(config.surface_cell)
        self._marked = 0
        self._version = 0
        self._views: deque = deque(maxlen=RECENT_VIEWS)
        self._grids: OrderedDict[float, tuple[CellGrid, int]] = OrderedDict()
        self._cache: dict = {}

    @property
    def version(self) -> int:
        """Number of scans fused (a scan without a finite pose or with fewer than 3 beams is skipped)."""
        return self._version

    def update(self, scan: LaserScan) -> None:
        """Fuse one scan (world frame from its believed ``origin``) into the map."""
        beams = clean_beams(scan)
        if beams is None:
            return
        beams = fill_dropouts(beams, self.config.passable_gap)
        ex = extract_segments(beams.points, beams.ranges, beams.angles, beams.hit, beams.full, self.config)
        self._store.add(ex.moments, ex.ends)
        sight = Sight(beams.origin, self._store.ends)
        met = crossings(beams, self._store.ends, sight)
        cuts = seen_through(beams, self._store.ends, met, self.config)
        if len(cuts[0]):
            self._store.cut(*cuts)
            sight = Sight(beams.origin, self._store.ends)
            met = crossings(beams, self._store.ends, sight)
        view = build_view(beams, self._store.ends, met, self.config)
        self._area.add(view)
        if len(self._views) == RECENT_VIEWS and self._views[0][0] > self._marked:
            self._surface_cells()  # before the oldest view, not yet in the raster, is dropped
        self._version += 1
        self._views.append((self._version, view))
        self._cache.clear()
        self._cache["sight"] = sight  # the map's lines seen from the scan's origin, where the robot decides next

    @property
    def lines(self) -> np.ndarray:
        """L_k: (n, 4) segments x0, y0, x1, y1 (m)."""
        if "lines" not in self._cache:
            self._cache["lines"] = _frozen(self._store.ends.copy())
        return self._cache["lines"]

    @property
    def line_support(self) -> np.ndarray:
        """Number of laser points fused into each line of :attr:`lines`."""
        return self._store.moments[:, 0].astype(np.int64)

    @property
    def detected(self):
        """S_k: the union of what the scans saw free, a shapely (Multi)Polygon."""
        return self._area.geometry

    @property
    def compensation(self) -> np.ndarray:
        """B_k: (k, 4) segments (m) along S_k's boundary where the scans' views ended in the open
        (beyond ``explain_distance`` of L_k and off the seen surfaces)."""
        if "compensation" not in self._cache:
            cfg = self.config
            b = compensation_lines(self.detected, self.lines, cfg.explain_distance, cfg.min_compensation_length,
                                   self._surface_cells())
            self._cache["compensation"] = _frozen(b)
        return self._cache["compensation"]

    def on_seen_surface(self, points) -> np.ndarray:
        """Whether each of ``points`` (n, 2) in m is next to a cell of side ``surface_cell`` that a
        scan's edge along a surface seen off the lines passed through: where S_k's boundary is
        explained without a line (and is not B_k)."""
        return self._surface_cells().near_marked(np.asarray(points, dtype=float).reshape(-1, 2))

    def visible_from(self, p, targets, max_distance: float | None = None) -> np.ndarray:
        """True where the segment from ``p`` (2,) to each of ``targets`` (n, 2) crosses no line
        of L_k (paper eq. 6, Fig. 4). With ``max_distance`` (m), farther targets are False."""
        if max_distance is not None and not max_distance >= 0:
            raise InputError(f"expected a distance >= 0 m, got {max_distance!r}", key="max_distance")
        p = np.asarray(p, dtype=float).reshape(2)
        sight = self._cache.get("sight")
        if sight is None or not (sight.p == p).all():
            sight = self._cache["sight"] = Sight(p, self.lines)  # a decision asks from one place
        return visible(p, targets, self.lines, max_distance, sight)

    def detected_cells(self, size: float) -> tuple[np.ndarray, np.ndarray]:
        """Centres (n, 2) in m and ids (n,) int64 (ascending) of the grid cells of side ``size``
        (m), anchored at the world origin, whose centres lie in S_k; see :mod:`.cells`."""
        size = _cell_size(size)
        key = ("cells", size)
        if key not in self._cache:
            self._cache[key] = tuple(_frozen(a) for a in self._grid(size).cells())
        return self._cache[key]

    def compensation_cells(self, size: float) -> tuple[np.ndarray, np.ndarray]:
        """B_k cut into pieces of at most ``size`` m: centres (k, 2) and lengths (k,) in m."""
        size = _cell_size(size)
        key = ("bcells", size)
        if key not in self._cache:
            self._cache[key] = tuple(_frozen(a) for a in cut_segments(self.compensation, size)[:2])
        return self._cache[key]

    def _surface_cells(self) -> CellGrid:
        """The raster of seen-surface cells, brought up to date with the latest scans' edges along
        surfaces (marked on demand, and in :meth:`update` before a view would be forgotten)."""
        pending = [view.surface for version, view in self._views if version > self._marked]
        if pending:
            self._surface.mark_along(np.concatenate(pending))
        self._marked = self._version
        return self._surface

    def _grid(self, size: float) -> CellGrid:
        """The raster of cells of ``size``, brought up to date with the latest scans."""
        grid, seen = self._grids.pop(size, (None, 0))
        missing = self._version - seen
        if grid is None or missing > len(self._views):
            grid = CellGrid(size)
            grid.add_area(self.detected)
        else:
            for version, view in self._views:
                if version > seen:
                    grid.add(view.bounds(), view.contains)
        self._grids[size] = (grid, self._version)
        while len(self._grids) > CELL_SIZES:
            self._grids.popitem(last=False)
        return grid


def _cell_size(size) -> float:
    if isinstance(size, bool) or not isinstance(size, (int, float, np.floating)) or not 1e-3 <= size <= 100:
        raise InputError(f"expected a cell size in [0.001, 100] m, got {size!r}", key="size")
    return float(size)


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a
