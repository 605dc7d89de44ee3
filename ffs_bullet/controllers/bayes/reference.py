"""Privileged references that bound what the belief searcher could do, like the oracle.

``bayes-map`` is :class:`~.controller.BayesController` handed the true floor plan as its map
(:class:`~.plan_map.PlanMap`: every wall a line, the whole free space seen, no frontier), on one
window over the plan fixed from the start; scans no longer change the map, and no space is
unseen, so the link model counts the walls of the plan and never unexplored space. Everything
else (link model, belief, planner) is unchanged, so against ``bayes`` it isolates what mapping
costs. The walls' materials do not enter: the link model counts walls with its own
hypotheses of a loss per wall, as ``bayes`` does; handing it the true losses would change its
radio model too and mix the two gaps this reference separates.

``bayes-model`` is ``bayes-map`` with the simulator's radio field as its likelihood
(:mod:`.field_likelihood`): the model's mean power at every robot place from a source at every
cell (:func:`ffs_bullet.radio.field.radio_field`, built for the trial's radio configuration
and cached on disk), with the model's own noise statistics, in the evidence and in the
planner's information score. It never reads the source's position (only its height and
power, which fix the field), so with the same planner it is the information limit of that
planner. It refuses a trial whose readings come from a survey: there the field would not be
the one the readings come from.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError
from ...mapping import cell_indices
from ...observation import Decision, Observation
from ...radio.field import radio_field
from .controller import BayesController
from .field_likelihood import FieldEvidence, FieldNoise
from .grid import Window, dilate, window_around
from .likelihood import Sight
from .plan_map import PlanMap


class BayesMapController(BayesController):
    """bayes handed the true floor plan as its map (privileged reference: what mapping costs)."""

    name = "bayes-map"
    privileged = True
    reads_scan = False

    def reset(self, task, rng: np.random.Generator) -> None:
        super().reset(task, rng)
        self.map = None

    def bind_world(self, plan, source, radio=None) -> None:
        self.map = PlanMap(plan)
        self.window = plan_window(plan, self.params.cell_size)

    def decide(self, obs: Observation) -> Decision:
        if self.map is None:
            raise RuntimeError(f"controller '{self.name}' is privileged: bind_world(plan, source) must follow reset")
        return super().decide(obs)

    def _window_for(self, here: np.ndarray) -> Window:
        """The window over the whole plan, fixed by :meth:`bind_world`."""
        return self.window

    def _layers(self, window: Window, here: np.ndarray):
        """The plan's layers; every cell is seen (inside the building and out)."""
        layers, sight = super()._layers(window, here)
        return layers, Sight(lines=sight.lines, seen=np.ones(window.count, dtype=bool))


class BayesModelController(BayesMapController):
    """bayes-map with the simulator's mean radio field as its likelihood (privileged reference:
    the information limit of the planner)."""

    name = "bayes-model"

    def bind_world(self, plan, source, radio=None) -> None:
        super().bind_world(plan, source)
        p, window = self.params, self.window
        cells = field_cells(window, self.map)
        field = self._field(plan, source, radio, window, cells)
        noise = FieldNoise(shadow_sd=radio.shadow_sigma_db, shadow_corr=radio.shadow_corr_m,
                           spread_sd=field.spread_db if radio.diffuse else 0.0,
                           noise_sd=math.sqrt(radio.noise_sigma_db ** 2 + radio.quantum_db ** 2 / 12),
                           floor_dbm=radio.floor_dbm, dof=p.dof)
        self.evidence = FieldEvidence(field.mean_dbm, window, cells, noise)

    def prepare(self, plan, source, radio=None) -> None:
        """Build (or find) the radio field of ``plan`` and ``source``."""
        window = plan_window(plan, self.params.cell_size)
        self._field(plan, source, radio, window, field_cells(window, PlanMap(plan)))

    def _field(self, plan, source, radio, window: Window, cells: np.ndarray):
        """The radio field on the centres of ``cells`` of ``window`` (from the cache when it is there)."""
        if radio is None:
            raise InputError("controller 'bayes-model' needs the image model the readings come from; this trial reads "
                             "a survey or another radio engine: expected neither --survey nor --radio-engine sionna",
                             key="--radio-engine")
        return radio_field(plan, window.centres[cells], radio, source.height, source.power_dbm, radio.rx_height_m,
                           self.params.cell_size)

    def _own_variance(self, count: int, spots: int) -> float:
        return self.evidence.noise.own_variance(count, spots)

    def _information(self, joint, cells, targets, sight, var_own) -> np.ndarray:
        return self.evidence.information(joint, cells, targets, var_own)

    def _hypotheses(self, joint: np.ndarray) -> dict:
        return {}


def plan_window(plan, cell_size: float) -> Window:
    """The window of cells of side ``cell_size`` (m) over the plan's bounds and a cell around them."""
    return window_around(plan.bounds, cell_size, cell_size)


def field_cells(window: Window, plan_map: PlanMap) -> np.ndarray:
    """Flat indices of the cells of ``window`` that the field covers: those whose centres lie in
    the free space and their neighbours (where a wall's cells beside it may hold the source, and
    where the robot's cell is when it passes close to a wall)."""
    _, ids = plan_map.detected_cells(window.size)
    free = np.zeros(window.count, dtype=bool)
    at = window.flat(*cell_indices(ids))
    free[at[at >= 0]] = True
    return np.flatnonzero(dilate(free.reshape(window.shape)).ravel())
