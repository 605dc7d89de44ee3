"""Bayesian search: a belief over the source's cell, and moves chosen for what they teach.

Each decision, at the robot's position:

1. fuse the scan into the robot's own line map (:mod:`ffs_bullet.mapping`, as FFS does);
2. the readings of the step just driven (those taken while driving and the ten here) become one
   observation, and the evidence gains its term (:mod:`.likelihood`);
3. the belief is the map's prior times the evidence (:mod:`.belief`), on a grid over the map and
   the unknown space around it (:mod:`.grid`);
4. if some reachable place holds at least ``commit_mass`` of the belief within the success
   radius, the robot goes there (``commit``); otherwise every candidate place within
   ``horizon`` of geodesic path on the map is scored by the expected drop of the belief's
   entropy per metre (:mod:`.planner`) and the robot heads for the best (``explore``), keeping
   its last target while that scores within ``hysteresis`` of the best;
5. one step of ``step_length`` along the planned path, pulled straight where the map shows no
   wall, through the motion layer like every controller.

Named ends and remedies: a target the robot does not get 0.2 m closer to (along its planned
path) in ``patience`` decisions is given up (``forget_after`` decisions); looping between a few
spots gives up the target, and ``max_loops`` such loops end the trial (``looping``); a belief
with no cell left (every place excluded) forgets the visited places; if none is left even so,
the seen walls are left out of the grid for the rest of the trial (a wall seen at grazing
incidence may hide a way no view has seen through), and if still none, the trial ends
(``belief_empty``); with no passable cell near the robot it steps straight toward the
belief's best place (``straight``). After a trial :meth:`diagnose` tells how much belief was on the true
source.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...mapping import LineMap, MappingConfig
from ...motion.paths import heading_along
from ...observation import Decision, Observation
from ..base import Controller, TaskInfo
from ..motion_history import looping
from ..params import param
from .belief import Discs, log_prior, posterior
from .grid import Window, map_layers, window_around
from .likelihood import Evidence, LinkModel, NoiseEstimate, Sight, aggregate
from .planner import capture_mass, distance_field, entropy, fields_from, information, path_to
from .tour import clusters, cover_tour, expected_tour, mass_cells

#: How much farther (m) than needed the belief's grid grows at once (each growth scores its new
#: cells for every observation).
GROW_M = 2.0
#: Cost factor of a path through a cell nearer to a mapped line than the robot's clearance: paths
#: keep off walls, but a doorway no wider than two cells stays passable.
TIGHT_COST = 4.0


@dataclass(frozen=True)
class BayesParams:
    """Parameters of the belief searcher (m, dB, decisions)."""

    exponent_min: float = param(1.0, 0.8, 2.5, help="smallest path-loss exponent hypothesis")
    exponent_max: float = param(3.0, 1.5, 5.0, help="largest path-loss exponent hypothesis")
    exponents: int = param(5, 1, 12, integer=True, tunable=False, help="exponent hypotheses, evenly spaced")
    wall_loss_db: float = param(5.0, 0.0, 20.0, help="loss (dB) of a mapped wall on the straight path")
    wall_losses: int = param(1, 1, 5, integer=True, tunable=False,
                             help="wall-loss hypotheses, spread over [wall_loss_db / 2, 2 wall_loss_db]")
    wall_loss_cap: float = param(15.0, 3.0, 60.0, help="the walls' loss (dB) levels off at this")
    antenna_height: float = param(0.5, 0.05, 3.0, help="height (m) between the antennas: the least distance")
    wall_spacing: float = param(5.0, 1.0, 100.0, scale="log",
                                help="metres of unexplored space on a path that count as one wall")
    sigma_shadow: float = param(4.0, 0.5, 12.0, help="sd (dB) of the error nearby places share")
    corr_length: float = param(3.0, 0.3, 30.0, scale="log", help="distance (m) over which that error decorrelates")
    sigma_fading: float = param(3.0, 0.5, 10.0, help="sd (dB) of one spot's own small-scale fading")
    fading_length: float = param(0.1, 0.02, 1.0, tunable=False, help="spots this far apart (m) fade independently")
    dof: float = param(4.0, 1.0, 100.0, scale="log", help="degrees of freedom of the Student-t error")
    cell_size: float = param(0.4, 0.1, 0.6, tunable=False, help="side (m) of the belief's cells")
    margin: float = param(0.5, 0.0, 30.0, help="unknown space (m) around the seen free space that holds belief")
    frontier_reach: float = param(10.0, 1.0, 50.0, help="unknown space (m) beyond a frontier that holds belief")
    frontier_decay: float = param(5.0, 0.5, 100.0, scale="log",
                                  help="distance (m) beyond a frontier over which the prior density falls by e")
    unknown_prior: float = param(0.25, 0.01, 1.0, scale="log",
                                 help="prior density of the source in unknown space, relative to seen free space")
    visited_radius: float = param(0.4, 0.0, 0.6, help="cells this close (m) to a visited place hold no source")
    horizon: float = param(8.0, 2.0, 40.0, help="candidate places up to this geodesic distance (m)")
    candidate_spacing: float = param(1.0, 0.25, 3.0, tunable=False, help="spacing (m) of candidate places")
    max_candidates: int = param(12, 4, 200, integer=True, tunable=False, help="candidate places scored per decision")
    belief_cells: int = param(150, 50, 5000, integer=True, tunable=False,
                              help="most likely cells a candidate's information is computed on")
    unknown_cost: float = param(1.5, 1.0, 5.0, help="cost factor of a path through unknown space")
    info_weight: float = param(1.0, 0.0, 5.0, help="weight of a reading's expected information against the "
                               "chance of finding the source (0: go where the most belief is per metre)")
    commit_mass: float = param(0.5, 0.05, 0.99, help="belief within the success radius that sends the robot there")
    tour_clusters: int = param(0, 0, 16, integer=True, tunable=False,
                               help="belief clusters the expected remaining path is planned over (0: off)")
    cluster_radius: float = param(2.0, 0.5, 10.0, help="radius (m) of a cluster of belief")
    tour_slack: float = param(2.0, 0.0, 20.0, help="explore only candidates whose expected remaining path is "
                              "within this (m) of the least")
    cover_share: float = param(0.0, 0.0, 0.99, help="share of the belief toured when it lies within cover_radius "
                               "of its best place (0: off)")
    cover_radius: float = param(1.5, 0.5, 5.0, help="radius (m) within which a concentrated belief is toured")
    hysteresis: float = param(1.5, 1.0, 10.0, scale="log", help="keep the last target while its score is within "
                              "this factor of the best")
    step_length: float = param(0.488, 0.2, 1.0, help="length (m) of one step")
    replan_every: int = param(3, 1, 20, integer=True, tunable=False,
                              help="decisions an exploring move is kept before the candidates are scored again")
    clearance: float = param(0.22, 0.1, 0.5, tunable=False,
                             help="least distance (m) of a planned cell from a mapped line")
    patience: int = param(6, 2, 100, integer=True, tunable=False,
                          help="decisions without getting 0.2 m closer to a target before it is given up")
    forget_after: int = param(40, 1, 1000, integer=True, tunable=False,
                              help="decisions a given-up target stays given up")
    loop_window: int = param(24, 6, 500, integer=True, tunable=False, help="decisions looked back for looping")
    loop_visits: int = param(6, 2, 100, integer=True, tunable=False,
                             help="visits to one spot within the window that count as looping")
    loop_radius: float = param(0.2, 0.05, 1.0, tunable=False, help="radius (m) of a spot for looping")
    max_loops: int = param(5, 1, 100, integer=True, tunable=False, help="loops that end the trial")

    def __post_init__(self):
        if self.exponent_min > self.exponent_max:
            raise InputError(f"expected exponent_max >= exponent_min ({self.exponent_min}), got {self.exponent_max}",
                             key="exponent_max")


def link_model(p: BayesParams, calibration) -> LinkModel:
    """The link model of the parameters: every pair of exponent and wall-loss hypotheses."""
    exponents = np.linspace(p.exponent_min, p.exponent_max, p.exponents) if p.exponents > 1 else \
        np.array([0.5 * (p.exponent_min + p.exponent_max)])
    losses = np.geomspace(max(p.wall_loss_db, 0.1) / 2, max(p.wall_loss_db, 0.1) * 2, p.wall_losses) \
        if p.wall_losses > 1 else np.array([p.wall_loss_db])
    pairs = list(itertools.product(exponents, losses))
    return LinkModel(p0_dbm=calibration.p0_dbm, d0=calibration.d0, exponents=tuple(float(n) for n, _ in pairs),
                     wall_losses=tuple(float(w) for _, w in pairs), height=p.antenna_height,
                     wall_spacing=p.wall_spacing, wall_loss_cap=p.wall_loss_cap,
                     sigma_shadow=p.sigma_shadow, corr_length=p.corr_length, sigma_fading=p.sigma_fading,
                     fading_length=p.fading_length, dof=p.dof)


@dataclass
class Plan:
    """A move: its ``mode``, ``target`` (m), the planned ``path`` (k, 2) of cell centres (m) and
    the decision it was made at."""

    mode: str
    target: np.ndarray
    path: np.ndarray
    decided: int

    def gap(self, here: np.ndarray) -> float:
        """Distance (m) from ``here`` to the nearest point of the path."""
        return float(np.hypot(*(self.path - here).T).min()) if len(self.path) else math.inf

    def ahead(self, here: np.ndarray) -> np.ndarray:
        """The path from its point nearest to ``here`` on, ending at the target."""
        if not len(self.path):
            return self.target[None]
        k = int(np.argmin(np.hypot(*(self.path - here).T)))
        return np.vstack([self.path[k:], self.target])


class BayesController(Controller):
    name = "bayes"
    Params = BayesParams

    def reset(self, task: TaskInfo, rng: np.random.Generator) -> None:
        super().reset(task, rng)
        if task.calibration is None:
            raise InputError("the bayes searcher needs the transmitter's calibration (P0 at d0)", key="controller")
        p = self.params
        self.model = link_model(p, task.calibration)
        self.map = LineMap(MappingConfig())
        self.evidence = Evidence(self.model)
        self.noise = NoiseEstimate()
        self.visited = Discs(p.visited_radius)
        self.seen_walls = True  # the seen walls close the grid until the belief has nowhere else to go
        self.window: Window | None = None
        self._frontier_box = None  # bounds (m) of the last decision's frontier cells
        self.belief = np.zeros(0)
        self.visits: list[np.ndarray] = []
        self.loops = self.restarts = self.given_up_count = 0
        self.decisions = 0
        self._var_own = p.sigma_fading ** 2
        self._plan: Plan | None = None
        self._progress = None  # (target xy, closest distance (m), decisions without progress)
        self._given_up: list[tuple[np.ndarray, int]] = []
        self._last: dict = {}

    def decide(self, obs: Observation) -> Decision:
        p = self.params
        here = obs.position
        self.decisions += 1
        if obs.scan is not None:
            self.map.update(obs.scan)
        window = self._window_for(here)
        layers, sight = self._layers(window, here)
        self._frontier_box = _cells_box(window, layers.frontier)
        self._observe(obs, window, sight)
        joint = posterior(self.evidence.scores, self.evidence.live, self._prior(window, layers))
        if joint is None:  # every cell the prior allows was dropped from the evidence: score them again
            self.evidence.evaluate(window, sight)
            joint = posterior(self.evidence.scores, self.evidence.live, self._prior(window, layers))
        if joint is None and self.visited.places:  # every place excluded: forget where the robot has been
            self.visited.forget()
            self.restarts += 1
            joint = posterior(self.evidence.scores, self.evidence.live, self._prior(window, layers))
        if joint is None and self.seen_walls:  # a seen wall may close a way no view has seen through yet
            self.seen_walls = False
            layers, sight = self._layers(window, here)
            self.evidence.evaluate(window, sight)
            joint = posterior(self.evidence.scores, self.evidence.live, self._prior(window, layers))
        if joint is None:
            return Decision(heading=obs.pose[2], step_length=0.0, mode="belief-empty", done=True, reason="belief_empty")
        self.belief = joint.sum(axis=0)
        if self._looping(here):
            self.loops += 1
            if self.loops >= p.max_loops:
                return Decision(heading=obs.pose[2], step_length=0.0, mode="looping", done=True, reason="looping",
                                info={"looping_at": here.tolist()})
            self._give_up()
            self.visits.clear()
        return self._move(here, window, layers, joint, sight)

    def _layers(self, window: Window, here: np.ndarray):
        """The map's layers on ``window`` (the seen walls while they are in use) and what they say
        about the paths from an observation."""
        layers = map_layers(window, self.map, here, self.params.clearance, self.seen_walls)
        return layers, Sight(lines=self.map.lines, seen=layers.known | layers.blocked)

    def _prior(self, window: Window, layers) -> np.ndarray:
        p = self.params
        return log_prior(window, layers, self.visited.on(window), p.margin, p.frontier_reach, p.unknown_prior,
                         p.frontier_decay)

    # -- observations -------------------------------------------------------------------------

    def _window_for(self, here: np.ndarray) -> Window:
        """The grid's window: the map and the robot with ``margin`` around them and the last
        decision's frontier cells with ``frontier_reach`` (at the first decision: the map with
        ``frontier_reach``), grown by ``GROW_M`` more whenever they come closer to its edge (it
        never shrinks)."""
        p = self.params
        area = self.map.detected
        x0, y0, x1, y1 = area.bounds if not area.is_empty else (here[0], here[1], here[0], here[1])
        box = (min(x0, here[0]), min(y0, here[1]), max(x1, here[0]), max(y1, here[1]))
        reach = p.frontier_reach if self.window is None else p.margin
        need = _grown(box, reach)
        if self._frontier_box is not None:
            need = _union(need, _grown(self._frontier_box, p.frontier_reach))
        if self.window is not None and self.window.covers(need):
            return self.window
        grown = window_around(need, p.cell_size, GROW_M)
        if self.window is not None:
            grown = grown.union(self.window)
        self.window = grown
        return grown

    def _observe(self, obs: Observation, window: Window, sight: Sight) -> None:
        """Remember where the robot has been and add the step's readings as one observation."""
        positions = np.vstack([np.asarray(obs.trail_positions, dtype=float).reshape(-1, 2), obs.position[None]])
        self.visited.add(positions[np.isfinite(positions).all(axis=1)])
        rows = [np.asarray(r, dtype=float) for r in obs.trail_rss] + [np.asarray(obs.rss, dtype=float)]
        for r in rows:
            self.noise.add(r)
        seen = aggregate(positions, rows, self.params.fading_length)
        if seen is None:
            return
        xy, z, count, spots = seen
        self._var_own = self._own_variance(count, spots)
        self.evidence.add(xy, z, self._var_own, window, sight)

    def _own_variance(self, count: int, spots: int) -> float:
        """Variance (dB^2) of an observation's own error: the fading of its ``spots`` and the
        receiver noise of its ``count`` readings."""
        return self.params.sigma_fading ** 2 / spots + self.noise.sd ** 2 / count

    # -- moves --------------------------------------------------------------------------------

    def _move(self, here: np.ndarray, window: Window, layers, joint: np.ndarray, sight: Sight) -> Decision:
        p = self.params
        belief = self.belief
        passable = layers.reachable
        capture = capture_mass(window, belief, self.task.success_radius)
        away = np.hypot(*(window.centres - here).T) >= 0.25
        open_cells = passable & away & ~self._given_up_mask(window)
        if not open_cells.any():
            return self._straight(here, window, capture, "straight")
        s = entropy(belief)
        best = int(np.argmax(np.where(open_cells, capture, -1.0)))
        info = {"entropy": s, "capture": float(capture[best]), **self._hypotheses(joint)}
        mode = "commit" if capture[best] >= p.commit_mass else "cover" if self._concentrated(window, best) \
            else "explore"
        plan = self._kept_plan(mode, here, window, passable, best)
        if plan is None:
            starts, offsets = self._starts(here, window, passable)
            if not len(starts):
                return self._straight(here, window, capture, "straight")
            cost = np.where(layers.known, 1.0, p.unknown_cost) * np.where(layers.roomy, 1.0, TIGHT_COST)
            dist, pred = distance_field(window, passable, cost, starts, offsets)
            open_cells &= np.isfinite(dist)
            if not open_cells.any():
                return self._straight(here, window, capture, "straight")
            target = best if mode == "commit" and math.isfinite(dist[best]) else \
                self._cover(window, dist, open_cells) if mode == "cover" else -1
            if target < 0:
                mode, target = "explore", self._explore(window, joint, capture, dist, open_cells, s, best, sight,
                                                        passable, cost)
            plan = Plan(mode, window.centres[target].copy(), window.centres[path_to(pred, target)], self.decisions)
        xy = plan.target
        self._plan = plan
        ahead = plan.ahead(here)
        left = _length(np.vstack([here, ahead]))
        self._track_progress(xy, left)
        heading = heading_along(ahead, here, self.map.visible_from, 2 * p.step_length)
        step = p.step_length if mode == "explore" else min(p.step_length, left)
        self._last = {"target": xy.tolist(), "mode": mode, "path": ahead, **info}
        return Decision(heading=heading, step_length=max(step, 0.05), target=(float(xy[0]), float(xy[1])), mode=mode,
                        info=info)

    def _kept_plan(self, mode: str, here: np.ndarray, window: Window, passable: np.ndarray, best: int):
        """The last plan if it still holds: the same mode; for ``commit`` the same target cell,
        for ``explore`` made less than ``replan_every`` decisions ago; its target not reached
        nor given up, every cell of its path still passable and the robot within a metre of it."""
        plan = self._plan
        if plan is None or plan.mode != mode or mode == "cover":
            return None
        if mode == "commit" and int(window.cell_of(plan.target[None])[0]) != best:
            return None
        if mode == "explore" and self.decisions - plan.decided >= self.params.replan_every:
            return None
        if math.dist(here, plan.target) < 0.5 * self.params.step_length:
            return None
        cells = window.cell_of(plan.path)
        if (cells < 0).any() or not passable[cells].all() or plan.gap(here) > 1.0:
            return None
        return plan

    def _concentrated(self, window: Window, best: int) -> bool:
        """Whether ``cover_share`` of the belief lies within ``cover_radius`` of the best place."""
        p = self.params
        if p.cover_share <= 0:
            return False
        held = window.centres[mass_cells(self.belief, p.cover_share)]
        return bool(np.hypot(*(held - window.centres[best]).T).max() <= p.cover_radius)

    def _cover(self, window: Window, dist: np.ndarray, open_cells: np.ndarray) -> int:
        """The first stop of a tour that passes within the success radius of every open cell
        among those holding ``cover_share`` of the belief (-1 without one)."""
        cells = mass_cells(self.belief, self.params.cover_share)
        cells = cells[open_cells[cells]]
        if not len(cells):
            return -1
        stops = cover_tour(window.centres[cells], dist[cells], self.task.success_radius)
        return int(cells[stops[0]])

    def _explore(self, window: Window, joint: np.ndarray, capture: np.ndarray, dist: np.ndarray,
                 open_cells: np.ndarray, s: float, best: int, sight: Sight, passable: np.ndarray,
                 cost: np.ndarray) -> int:
        """The candidate place of highest expected entropy drop per metre (the last target while
        it scores within ``hysteresis`` of the best); with ``tour_clusters``, among the candidates
        whose expected remaining path is within ``tour_slack`` of the least."""
        p = self.params
        lattice = max(1, round(p.candidate_spacing / window.size))
        i = np.repeat(np.arange(window.i0, window.i0 + window.ni), window.nj)
        j = np.tile(np.arange(window.j0, window.j0 + window.nj), window.ni)
        near = open_cells & (dist <= p.horizon) & (i % lattice == 0) & (j % lattice == 0)
        candidates = np.flatnonzero(near)
        if len(candidates) > p.max_candidates:
            by_distance = candidates[np.argsort(dist[candidates], kind="stable")]
            candidates = by_distance[np.linspace(0, len(by_distance) - 1, p.max_candidates).round().astype(int)]
        last = self._last_cell(window, open_cells)
        candidates = np.unique(np.concatenate([candidates, [best], [last] if last >= 0 else []]).astype(np.int64))
        belief = self.belief
        top = np.argpartition(-belief, p.belief_cells)[:p.belief_cells] if len(belief) > p.belief_cells else \
            np.arange(len(belief))
        top = np.sort(top[belief[top] > 0])
        sub = joint[:, top]
        sub = sub / sub.sum()
        # the readings taken on the way average the fading of every spot passed: the farther the
        # place, the closer the observation there comes to the local mean power
        if p.info_weight > 0:
            var_own = self._var_own * p.step_length / np.maximum(dist[candidates], p.step_length)
            taught = p.info_weight * self._information(sub, top, window.centres[candidates], sight, var_own)
        else:
            taught = np.zeros(len(candidates))
        gains = capture[candidates] * s + (1.0 - capture[candidates]) * taught
        scores = gains / (dist[candidates] + p.step_length)
        if p.tour_clusters > 0:
            remaining = self._remaining(window, dist, open_cells, passable, cost, candidates)
            scores = np.where(remaining <= remaining.min() + p.tour_slack, scores, -1.0)
        pick = int(np.argmax(scores))
        if last >= 0:
            k = int(np.searchsorted(candidates, last))
            if scores[k] * p.hysteresis >= scores[pick]:
                pick = k
        return int(candidates[pick])

    def _remaining(self, window: Window, dist: np.ndarray, open_cells: np.ndarray, passable: np.ndarray,
                   cost: np.ndarray, candidates: np.ndarray) -> np.ndarray:
        """Expected remaining path (m) to the source by way of each candidate: the path to it and
        the expected tour from it over the belief's clusters (:mod:`.tour`)."""
        p = self.params
        cells, mass = clusters(window, self.belief, open_cells & np.isfinite(dist), p.cluster_radius,
                               p.tour_clusters)
        if not len(cells):
            return np.zeros(len(candidates))
        fields = fields_from(window, passable, cost, cells)
        return dist[candidates] + expected_tour(fields[:, candidates].T, fields[:, cells], mass)

    def _last_cell(self, window: Window, open_cells: np.ndarray) -> int:
        """The cell of the last target, if it is still open (else -1)."""
        if self._plan is None:
            return -1
        k = int(window.cell_of(self._plan.target[None])[0])
        return k if k >= 0 and open_cells[k] else -1

    def _starts(self, here: np.ndarray, window: Window, passable: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Passable cells within a metre of the robot that it sees, and their distances (m)."""
        reach = int(math.ceil(1.0 / window.size))
        i, j = (int(v) for v in np.floor(here / window.size))
        di, dj = (a.ravel() for a in np.meshgrid(np.arange(-reach, reach + 1), np.arange(-reach, reach + 1),
                                                  indexing="ij"))
        flat = window.flat(i + di, j + dj)
        flat = flat[flat >= 0]
        flat = flat[passable[flat]]
        if not len(flat):
            return flat, np.empty(0)
        centres = window.centres[flat]
        gap = np.hypot(*(centres - here).T)
        ok = (gap <= 1.0) & self.map.visible_from(here, centres)
        return flat[ok], gap[ok]

    def _straight(self, here: np.ndarray, window: Window, capture: np.ndarray, mode: str) -> Decision:
        """A step straight toward the place of most capture mass (no path on the map)."""
        xy = window.centres[int(np.argmax(capture))]
        heading = math.atan2(xy[1] - here[1], xy[0] - here[0])
        self._last = {"target": xy.tolist(), "mode": mode, "path": np.empty((0, 2))}
        return Decision(heading=heading, step_length=self.params.step_length, target=(float(xy[0]), float(xy[1])),
                        mode=mode)

    def _information(self, joint: np.ndarray, cells: np.ndarray, targets: np.ndarray, sight: Sight,
                     var_own: np.ndarray) -> np.ndarray:
        """Mutual information (nats) of one observation at each of ``targets`` (:func:`.planner.information`)."""
        return information(self.evidence, joint, cells, targets, sight, var_own)

    def _hypotheses(self, joint: np.ndarray) -> dict:
        """What the belief says of the link model: its mean path-loss exponent."""
        return {"exponent": float(joint.sum(axis=1) @ np.asarray(self.model.exponents))}

    # -- remedies -----------------------------------------------------------------------------

    def _track_progress(self, target: np.ndarray, dist: float) -> None:
        """Give up a target the robot does not get 0.2 m closer to in ``patience`` decisions,
        ``dist`` (m) being what is left of the planned path: on a detour around a wall the
        straight-line distance grows while the robot gets closer."""
        same = self._progress is not None and np.hypot(*(target - self._progress[0])) <= 2 * self.params.step_length
        if not same or dist < self._progress[1] - 0.2:
            self._progress = (target, dist, 0)
            return
        self._progress = (self._progress[0], self._progress[1], self._progress[2] + 1)
        if self._progress[2] >= self.params.patience:
            self._give_up()

    def _give_up(self) -> None:
        """Give up the current target for ``forget_after`` decisions."""
        if self._plan is not None:
            self._given_up.append((self._plan.target.copy(), self.decisions))
            self.given_up_count += 1
        self._plan = None
        self._progress = None

    def _given_up_mask(self, window: Window) -> np.ndarray:
        """Cells within a step of a target given up less than ``forget_after`` decisions ago."""
        p = self.params
        self._given_up = [(xy, t) for xy, t in self._given_up if self.decisions - t < p.forget_after]
        near = Discs(p.step_length)
        near.add(np.array([xy for xy, _ in self._given_up]))
        return near.on(window)

    def _looping(self, here: np.ndarray) -> bool:
        p = self.params
        return looping(self.visits, here, p.loop_window, p.loop_visits, p.loop_radius)

    # -- reports ------------------------------------------------------------------------------

    def diagnose(self, source_position) -> dict:
        """How much belief was on the true source at the last decision (after the trial)."""
        out = {"loops": self.loops, "restarts": self.restarts, "given_up": self.given_up_count,
               "observations": len(self.evidence.readings), "seen_walls": self.seen_walls}
        if self.window is None or not len(self.belief):
            return out
        near = np.hypot(*(self.window.centres - np.asarray(source_position)).T) <= self.task.success_radius
        out["belief_at_source"] = float(self.belief[near].sum())
        return out

    def snapshot(self) -> dict:
        """The belief, the map and the target at the latest decision (for figures)."""
        if not self._last or self.window is None:
            return {}
        w = self.window
        return {"belief": self.belief.reshape(w.shape).astype(np.float32), "origin": list(w.origin),
                "cell_size": w.size, "lines": self.map.lines.copy(), **self._last}


def _grown(box, by: float):
    return box[0] - by, box[1] - by, box[2] + by, box[3] + by


def _union(a, b):
    return min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])


def _cells_box(window: Window, cells: np.ndarray):
    """Bounds (m) of the centres of ``cells`` (flat mask), None without any."""
    at = np.flatnonzero(cells)
    if not len(at):
        return None
    xy = window.centres[at]
    return float(xy[:, 0].min()), float(xy[:, 1].min()), float(xy[:, 0].max()), float(xy[:, 1].max())


def _length(points: np.ndarray) -> float:
    """Length (m) of a polyline (k, 2)."""
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0
