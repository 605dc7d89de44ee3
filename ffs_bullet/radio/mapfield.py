"""A received-power map on a grid of square cells, read like a survey: the cell the antenna is in.

:class:`MapField` stands where a :class:`~.model.RadioModel` stands (``power_dbm``, ``parts``,
``calibration``), so the model's sensor (:class:`~.sensor.ModelSensor`) reads it with the same
measurement noise, quantisation, floor and readings per position, and the realism statistics and
the RSS map take it as they take the model. The map is a fixed function of position (one
building, one source); only the readings' noise comes from the trial's generator.

Its calibration is fitted from its own cells the way a survey's is
(:func:`~.survey.fit_calibration`), since a traced map has no Friis formula to read P0 from.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import shapely

from ..observation import Calibration
from .model import FieldParts
from .stats import _axes
from .survey import SurveyCells, fit_calibration, wall_counter

NO_RAY_DBM = -150.0  # a cell no ray reached reads this (below every receiver floor)


@dataclass(frozen=True)
class MapGrid:
    """``nx`` x ``ny`` cells of side ``cell`` (m); the centre of cell (row 0, column 0) is
    (``x0``, ``y0``) (m)."""

    x0: float
    y0: float
    cell: float
    nx: int
    ny: int

    @classmethod
    def of_plan(cls, plan, cell: float) -> MapGrid:
        """The grid of ``cell`` m over ``plan``'s bounds, aligned like the survey grid
        (:func:`~.stats.grid_cells`): from the lower-left corner, whole cells only."""
        x, y = _axes(plan.bounds, cell)
        return cls(float(x[0]), float(y[0]), float(cell), len(x), len(y))

    @property
    def x(self) -> np.ndarray:
        return self.x0 + self.cell * np.arange(self.nx)

    @property
    def y(self) -> np.ndarray:
        return self.y0 + self.cell * np.arange(self.ny)

    @property
    def centre(self) -> tuple[float, float]:
        """The middle of the grid (m)."""
        return self.x0 + self.cell * (self.nx - 1) / 2, self.y0 + self.cell * (self.ny - 1) / 2

    @property
    def size(self) -> tuple[float, float]:
        """The grid's width and height (m)."""
        return self.cell * self.nx, self.cell * self.ny

    def index(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Row and column of the cell holding each point of ``xy`` (m, (n, 2)); points beyond the
        grid take the nearest edge cell."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        col = np.floor((xy[:, 0] - self.x0) / self.cell + 0.5).astype(int)
        row = np.floor((xy[:, 1] - self.y0) / self.cell + 0.5).astype(int)
        return np.clip(row, 0, self.ny - 1), np.clip(col, 0, self.nx - 1)


class MapField:
    """The power map ``dbm`` ((ny, nx), dBm at the antenna's height) of ``source`` in ``plan`` on
    ``grid``; ``engine`` names where it came from."""

    def __init__(self, plan, source, grid: MapGrid, dbm: np.ndarray, engine: str = "map"):
        dbm = np.asarray(dbm, dtype=float)
        if dbm.shape != (grid.ny, grid.nx):
            raise ValueError(f"a map of shape {dbm.shape} on a grid of {grid.ny} x {grid.nx} cells")
        self.plan, self.source, self.grid, self.engine = plan, source, grid, engine
        self.dbm = np.where(np.isfinite(dbm), np.maximum(dbm, NO_RAY_DBM), NO_RAY_DBM)
        self.dbm.setflags(write=False)

    def power_dbm(self, xy, z=None) -> np.ndarray:
        """Power (dBm) of the cell holding each point of ``xy`` (m, (n, 2)); ``z`` is ignored
        (the map is one plane at the antenna's height)."""
        return self.dbm[self.grid.index(xy)]

    def parts(self, xy, z=None) -> FieldParts:
        """The map's power with the model's breakdown where a map has one: ``los_loss_db`` is the
        number of walls the direct ray crosses (0 in line of sight); a map has no separate
        specular and diffuse power (``diffuse_dbm`` is NaN) and no shadowing term."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        power = self.power_dbm(xy)
        src = np.broadcast_to(np.asarray(self.source.position, dtype=float), xy.shape)
        walls = _walls(self.plan).crossing_loss(src, xy)
        return FieldParts(total_dbm=power, specular_dbm=power, diffuse_dbm=np.full(len(xy), np.nan),
                          shadow_db=np.zeros(len(xy)), los_loss_db=walls)

    def cells(self) -> SurveyCells:
        """The map's free-space cells as a survey of one reading (the cell's power) per cell."""
        gx, gy = np.meshgrid(self.grid.x, self.grid.y)
        inside = shapely.contains_xy(self.plan.free_space, gx, gy)
        n = int(inside.sum())
        power = self.dbm[inside]
        return SurveyCells(source=self.source.name, xy=np.column_stack([gx[inside], gy[inside]]), readings=power,
                           start=np.arange(n), count=np.ones(n, dtype=int), mean_dbm=power)

    @functools.cached_property
    def calibration(self) -> Calibration:
        """P0 at d0 = 1 m fitted from the map's cells like a survey's (module docstring)."""
        return fit_calibration(self.cells(), self.source.position, _walls(self.plan))


@functools.lru_cache(maxsize=8)
def _walls(plan):
    return wall_counter(plan)
