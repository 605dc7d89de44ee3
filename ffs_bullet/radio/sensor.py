"""The robot's RSS sensor: readings (dBm) at its antenna, from the model or from a survey file.

Both sensors take the antenna position (m, 3D) and the trial's generator, and return
``readings_per_position`` readings. Only per-reading randomness comes from that generator; the
field itself is the building's (fixed by ``RadioConfig.field_seed``, or by the survey).

A reading can be taken now and completed later (:meth:`take`, then :meth:`complete` for many at
once): the random draws happen when it is taken, in the generator's order, and the model's
power at the positions is evaluated in one vectorised call, so readings taken while driving cost
one model call per decision and equal what :meth:`read` would have returned at each position.

Survey mode reads the *nearest surveyed cell* (preferring, among the four nearest, the closest
one that no wall separates from the antenna) and draws the readings at random, with
replacement, from that cell's recorded readings. Nearest-cell, not interpolation: a cell's
readings are what was measured there, fading, noise and quantisation included; interpolating
would average fading away (a smoother field than the measured one, with fewer local maxima)
and blend cells across walls. It is also how the paper drove its simulations from 343 cells.
"""

from __future__ import annotations

import numpy as np

from ..observation import Calibration
from .config import RadioConfig
from .engines import DEFAULT_ENGINE, radio_field
from .model import RadioModel, measure, quantised
from .survey import SurveyCells, check_survey, fit_calibration, wall_counter

NEAREST_CANDIDATES = 4


class ModelSensor:
    """Readings from a radio engine's field (the multipath model, or a traced map read at the cell
    the antenna is in): true power at the antenna plus measurement noise."""

    def __init__(self, model: RadioModel, cfg: RadioConfig):
        self.model, self.cfg = model, cfg
        self.calibration: Calibration = model.calibration

    def read(self, xyz, rng: np.random.Generator) -> np.ndarray:
        """``readings_per_position`` readings (dBm) at antenna position ``xyz`` (m)."""
        xyz = np.asarray(xyz, dtype=float)
        power = self.model.power_dbm(xyz[None, :2], xyz[2])[0]
        return measure(power, rng, self.cfg, self.cfg.readings_per_position)

    def take(self, xyz, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """A reading at ``xyz`` (m) to :meth:`complete` later: the position and its noise (dB)."""
        return np.asarray(xyz, dtype=float), rng.normal(0.0, self.cfg.noise_sigma_db, self.cfg.readings_per_position)

    def complete(self, taken: list) -> np.ndarray:
        """The readings (dBm, (n, readings_per_position)) of readings returned by :meth:`take`."""
        if not taken:
            return np.empty((0, self.cfg.readings_per_position))
        xyz = np.array([position for position, _ in taken])
        power = self.model.power_dbm(xyz[:, :2], xyz[:, 2])
        return quantised(power[:, None] + np.array([noise for _, noise in taken]), self.cfg)


class SurveySensor:
    """Readings drawn from the nearest cell of a survey (module docstring)."""

    def __init__(self, cells: SurveyCells, plan, source, cfg: RadioConfig):
        self.cells, self.cfg = cells, cfg
        self.walls = wall_counter(plan)
        self.calibration: Calibration = fit_calibration(cells, source.position, self.walls)

    def nearest(self, xy) -> int:
        """Index of the cell the antenna at ``xy`` (m) reads."""
        xy = np.asarray(xy, dtype=float)[:2]
        d2 = np.sum((self.cells.xy - xy) ** 2, axis=1)
        near = np.argsort(d2)[:NEAREST_CANDIDATES]
        clear = self.walls.crossing_loss(np.broadcast_to(xy, (len(near), 2)), self.cells.xy[near]) == 0
        return int(near[np.argmax(clear)] if clear.any() else near[0])

    def read(self, xyz, rng: np.random.Generator) -> np.ndarray:
        """``readings_per_position`` readings (dBm) drawn from the nearest cell's readings."""
        readings = self.cells.cell_readings(self.nearest(xyz))
        return rng.choice(readings, size=self.cfg.readings_per_position, replace=True)

    take = read  # a survey reading is drawn from recorded values at once; complete() only stacks

    def complete(self, taken: list) -> np.ndarray:
        """The readings (dBm, (n, readings_per_position)) returned by :meth:`take`."""
        return np.array(taken, dtype=float).reshape(len(taken), self.cfg.readings_per_position)


def make_radio_sensor(plan, source, cfg: RadioConfig | None = None, survey=None, engine: str = DEFAULT_ENGINE,
                      engine_cfg=None):
    """The sensor of one trial: the field of ``source`` in ``plan`` from the radio ``engine``
    (cached, :func:`~.engines.radio_field`), or with ``survey`` (a CSV path) that source's
    readings in the survey (validated; InputError if it has none)."""
    cfg = cfg or RadioConfig()
    if survey is None:
        return ModelSensor(radio_field(plan, source, cfg, engine, engine_cfg), cfg)
    return SurveySensor(check_survey(survey, plan, [source.name])[source.name], plan, source, cfg)
