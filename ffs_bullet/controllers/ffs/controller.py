"""Force Field Search (paper section 2.1), closed loop on the robot's own line map.

Each decision, at the robot's position x_n:

1. fuse the scan into the line map L_k, the compensation lines B_k and the detected area S_k
   (:mod:`ffs_bullet.mapping`);
2. remember the mean RSS here; average the readings of visited places within eta1 (eq. 4) and
   bound the distance to the source from below, d_hat (eq. 3);
3. discard the cells of S_k closer than d_hat that the robot sees (no line of L_k between:
   eqs. 5-6, Fig. 4); the candidate area C is S_k without the discarded area D;
4. estimate the RSS gradient at x_n over visited places within eta2 (eq. 7) and sum the attractions of
   the cells of C and of B, weighted by the gradient (eqs. 8-13), into the direction G (eq. 14);
5. pick the motion target x_m from C (eq. 15) and step toward it (section 2.1.5): the motion
   layer goes around obstacles like a bug and the robot never tries to reach x_m itself. When
   a wall of the map hides x_m, the step follows the shortest path to it through the detected
   area instead (the paper's "layout ... used in motion planning"), so a far target in another
   leg of the hallway is reached around the corners rather than by sliding along a wall.
   When C is empty but B is not (the map's candidates are all discarded and unexplored
   frontiers remain), eq. (15) picks the target among the cells of B instead (without
   ``frontier_targets``, the step follows G).

Failure modes the paper names are detected: looping between a few points (``looping``; the
paper's random kick is an option) and a map with nothing left to search (``all_discarded``,
unless ``restart`` forgets the discarded area and searches again: a missed frontier or an
overshooting d_hat need not end the trial);
after a failed trial, :meth:`diagnose` tells whether the true source had been discarded.

Our additions to the paper's rules are parameters, each on by default and off in the paper's
set (:data:`PAPER_RULES`, the controller ``ffs-paper``): ``commitment``, ``patience``,
``restart``, ``seen_readings``, ``compensation_floor_d_hat``, ``frontier_targets``,
``targets_with_room`` and ``plan_paths``. The readings of the printed equations that both sets
share are stated where they are made, and in docs/paper-readings.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...mapping import LineMap, MappingConfig, cell_indices
from ...mapping.cells import insert_sorted
from ...mapping.geometry import columns
from ...motion.paths import heading_along
from ...observation import Decision, Observation
from ...vectors import nearest_segment_distance, unit
from ..base import Controller, TaskInfo
from ..memory import RssMemory, mean_power
from ..motion_history import looping
from ..params import param, with_defaults
from .equations import attraction, distance_lower_bound, force_direction, target_scores
from .planning import grid_path

#: Cells whose room for the robot is checked at a time, in order of their eq. (15) score.
ROOM_CHECK_BATCH = 32


@dataclass(frozen=True)
class FFSParams:
    """FFS parameters; the paper's (section 4.2) by default, and our additions on (see
    :data:`PAPER_RULES` for the paper's rules alone)."""

    eps_hat: float = param(-0.65, -0.95, -0.05, help="assumed lower bound of the multipath factor (eq. 3)")
    eta1: float = param(1.0, 0.2, 3.0, help="radius (m) of the RSS average behind d_hat (eq. 4)")
    eta2: float = param(1.0, 0.3, 3.0, help="radius (m) of the RSS gradient estimate (eq. 7)")
    zeta_C: float = param(10.0, 0.1, 1000.0, scale="log",
                          help="attraction of a candidate cell of side zeta_cell (eq. 8)")
    zeta_B: float = param(100.0, 1.0, 10000.0, scale="log",
                          help="attraction of a compensation piece of length zeta_cell (eq. 11)")
    tau_C: float = param(0.5, 0.01, 1.0, help="gradient transfer parameter of candidate cells (eq. 9)")
    tau_B: float = param(0.5, 0.01, 1.0, help="gradient transfer parameter of compensation lines (eq. 12)")
    tau_G: float = param(0.1, 0.01, 1.0, scale="log", help="transfer parameter of the motion target (eq. 15)")
    step_length: float = param(0.488, 0.2, 1.0, help="length (m) of one step")
    cell_size: float = param(0.2, 0.05, 1.0, tunable=False, help="side (m) of the cells of C and pieces of B")
    zeta_cell: float = param(0.6096, 0.05, 2.0, tunable=False,
                             help="side (m) of the cells the zetas are given for: the paper's 2 ft survey cells")
    loop_window: int = param(24, 6, 500, integer=True, tunable=False, help="decisions looked back for looping")
    loop_visits: int = param(5, 2, 100, integer=True, tunable=False,
                             help="visits to one spot within the window that count as looping")
    loop_radius: float = param(0.2, 0.05, 1.0, tunable=False, help="radius (m) of a spot for looping")
    random_kick: bool = param(False, tunable=False, help="escape looping with random steps (the paper's kick)")
    kick_steps: int = param(3, 1, 20, integer=True, tunable=False, help="random steps of one kick")
    # Our additions (each off in PAPER_RULES).
    commitment: float = param(10.0, 1.0, 1000.0, scale="log", help="keep the last motion target while its eq. 15 "
                              "score is within this factor of the best (1: the paper's rule, re-chosen every step)")
    patience: int = param(4, 0, 100, integer=True, tunable=False,
                          help="decisions without getting 0.2 m closer to a target before it is given up "
                               "(0: never, the paper)")
    restart: bool = param(True, tunable=False, help="when no candidate cell and no frontier is left, forget the "
                          "discarded area and search again (the paper stops there: off gives all_discarded)")
    seen_readings: bool = param(True, tunable=False, help="eqs. 4 and 7 use only the visited places in line of "
                                "sight on the map (off: every place within eta1 / eta2, as printed)")
    compensation_floor_d_hat: bool = param(True, tunable=False, help="a piece of B pulls as if no nearer than d_hat "
                                           "(eq. 3: what it hides is that far at least; off: no nearer than a cell)")
    frontier_targets: bool = param(True, tunable=False, help="with every candidate cell discarded, pick the motion "
                                   "target among B's pieces (off: eq. 15 picks from C only; with C empty the step "
                                   "follows G)")
    targets_with_room: bool = param(True, tunable=False, help="pick the motion target among the cells with room for "
                                    "the robot (its radius clear of the mapped lines; off: any cell of eq. 15)")
    plan_paths: bool = param(True, tunable=False, help="when a mapped wall hides the target, step along the shortest "
                             "path to it through the detected area (off: straight at it, the bug layer goes around)")


#: The paper's rules alone: every addition of ours off (the controller ``ffs-paper``).
PAPER_RULES = {"commitment": 1.0, "patience": 0, "restart": False, "seen_readings": False,
               "compensation_floor_d_hat": False, "frontier_targets": False, "targets_with_room": False,
               "plan_paths": False}
FFSPaperParams = with_defaults(FFSParams, "FFSPaperParams", PAPER_RULES)


class FFSController(Controller):
    name = "ffs"
    Params = FFSParams

    def reset(self, task: TaskInfo, rng: np.random.Generator) -> None:
        super().reset(task, rng)
        if task.calibration is None:
            raise InputError("FFS needs the transmitter's calibration (P0 at d0) from the radio", key="controller")
        self.map = LineMap(MappingConfig())
        self.memory = RssMemory()
        self.discarded = np.empty(0, dtype=np.int64)
        self.visits: list[np.ndarray] = []
        self.kicks_left = 0
        self.kicks = 0
        self.restarts = 0
        self._last: dict = {}
        self._room_cells = (-1, np.empty((0, 2), dtype=np.int64))  # (map version, grid indices with room)
        self._target = None
        self._progress = None  # (target, closest distance so far (m), decisions without progress)
        self._given_up: list[np.ndarray] = []

    def decide(self, obs: Observation) -> Decision:
        p = self.params
        here = obs.position
        if obs.scan is not None:
            self.map.update(obs.scan)
        self.memory.observe(obs)
        if self._looping(here):
            if not p.random_kick:
                return Decision(heading=obs.pose[2], step_length=0.0, mode="looping", done=True, reason="looping",
                                info={"looping_at": here.tolist()})
            self.kicks_left, self.kicks = p.kick_steps, self.kicks + 1
            self.visits.clear()
        if self.kicks_left:
            self.kicks_left -= 1
            return Decision(heading=float(self.rng.uniform(-math.pi, math.pi)), step_length=p.step_length, mode="kick")

        cal = self.task.calibration
        places = self._places_around(here, max(p.eta1, p.eta2))
        p_star = mean_power(here, self.memory.positions.take(places, axis=0), self.memory.readings[places], p.eta1)
        g_hat = unit(self.memory.gradient(p.eta2, among=places))
        d_hat = distance_lower_bound(p_star, cal.p0_dbm, cal.d0, p.eps_hat)
        centres, ids = self.map.detected_cells(p.cell_size)
        in_d = self._discard(here, centres, ids, d_hat)
        decision = self._force_step(here, centres.compress(~in_d, axis=0), ids, d_hat, g_hat)
        if decision is None and p.restart and len(self.discarded):
            self.discarded = np.empty(0, dtype=np.int64)  # nothing left: forget D and search again
            self._given_up.clear()
            self.restarts += 1
            decision = self._force_step(here, centres, ids, d_hat, g_hat)  # every cell a candidate again
        if decision is None:
            return Decision(heading=obs.pose[2], step_length=0.0, mode="all-discarded", done=True,
                            reason="all_discarded", info={"d_hat": d_hat})
        return decision

    def _places_around(self, here: np.ndarray, radius: float) -> np.ndarray:
        """Indices (in visiting order) of the remembered places within ``radius`` (m) that eqs. (4)
        and (7) average: with ``seen_readings``, only those the map shows in line of sight of the
        robot. The equations average "a small area centred at the current location"; a reading
        taken behind a wall (through a doorway, in the next room) tells about another
        propagation path, and it would drag P* down and d_hat past the true distance, or bend
        the gradient."""
        xy = self.memory.positions
        dx, dy = xy[:, 0] - here[0], xy[:, 1] - here[1]
        near = (dx * dx + dy * dy < radius * radius).nonzero()[0]
        if not self.params.seen_readings:
            return near
        return near[self.map.visible_from(here, xy.take(near, axis=0))]

    def _force_step(self, here: np.ndarray, candidate: np.ndarray, ids: np.ndarray, d_hat: float,
                    g_hat: np.ndarray) -> Decision | None:
        """Steps 3-5 of the module docstring: forces, motion target, heading; None when neither a
        candidate cell nor a frontier is left. With C empty, ``frontier_targets`` picks the target
        among B's pieces; without it the step follows G itself (the paper picks x_m from C only
        and says nothing of an empty C; G of eq. 14 is still defined by B's pull).

        Readings taken: each cell's pull is scaled by its measure in units of the paper's 2 ft
        survey cells (``zeta_cell``), and a cell of C pulls as if no nearer than one cell side: the
        printed 1 / r^2 of eq. (8) is unbounded for the cell under the robot. With
        ``compensation_floor_d_hat`` a piece of B pulls as if no nearer than d_hat: what a
        compensation line hides lies at least d_hat away (eq. 3), so a nearby pocket the laser has
        not seen into cannot outweigh the open frontiers beyond d_hat."""
        p = self.params
        b_centres, b_lengths = self.map.compensation_cells(p.cell_size)
        f_c = attraction(candidate, (p.cell_size / p.zeta_cell) ** 2, here, g_hat, p.zeta_C, p.tau_C, p.cell_size)
        b_min_distance = max(p.cell_size, d_hat) if p.compensation_floor_d_hat else p.cell_size
        f_b = attraction(b_centres, b_lengths / p.zeta_cell, here, g_hat, p.zeta_B, p.tau_B, b_min_distance)
        g = force_direction(f_b, f_c)
        self._last = {"here": here, "candidate": candidate, "g": g, "d_hat": d_hat}
        info = {"d_hat": d_hat, "gradient": [float(g_hat[0]), float(g_hat[1])], "candidate_cells": int(len(candidate)),
                "discarded_cells": int(len(self.discarded))}
        mode, choices, floor = "force", candidate, 0.0
        if not len(candidate):  # every mapped candidate discarded: the frontiers are left
            if not p.frontier_targets:
                # eq. (15) has no cell to choose, but G (eq. 14) still points at what B hides
                if not g.any():
                    return None
                return Decision(heading=math.atan2(g[1], g[0]), step_length=p.step_length, mode="force-direction",
                                info=info)
            mode, choices, floor = "frontier", b_centres, b_min_distance
        target = self._choose_target(choices, here, g, floor, mode)
        if target is None:
            return None
        heading, planned = self._heading_to(here, target, ids)
        return Decision(heading=heading, step_length=p.step_length, target=(float(target[0]), float(target[1])),
                        mode=mode + ("-planned" if planned else ""), info=info)

    def _choose_target(self, choices: np.ndarray, here: np.ndarray, g: np.ndarray, floor: float, mode: str):
        """Eq. (15)'s best of the cells ``choices`` (with ``targets_with_room``, among those the
        robot fits in: its radius clear of every mapped line, for a sliver of S_k in a corner is
        no place to head for), unless the last target still scores within ``commitment`` of the
        best: a target is kept rather than re-chosen when nearly equal choices would make the
        robot dither between them. The last target lives on as the cell of ``choices`` nearest to
        it, within two steps (frontiers recede as the robot sees further). A target the robot has
        not come 0.2 m closer to in ``patience`` decisions is given up for good (it cannot be
        reached). Cells within one cell side of the robot are never chosen (eq. 15's 1 / r would
        pick the robot's own cell, and the robot would not move)."""
        p = self.params
        scores = target_scores(choices, here, g, p.tau_G, p.cell_size, floor)
        if len(self._given_up) and len(choices):
            gx, gy = np.asarray(self._given_up).T
            near = np.hypot(choices[:, 0, None] - gx, choices[:, 1, None] - gy).min(axis=1)
            scores[near < 2 * p.cell_size] = -np.inf
        if not len(scores) or not np.isfinite(scores).any():
            self._target = None
            return None
        best = self._best_with_room(choices, scores) if p.targets_with_room else int(scores.argmax())
        last = self._target
        if last is not None and last[0] == mode:
            gap = np.hypot(choices[:, 0] - last[1][0], choices[:, 1] - last[1][1])
            k = int(gap.argmin())
            if gap[k] <= 2 * p.step_length and np.isfinite(scores[k]) and scores[k] * p.commitment >= scores[best]:
                best = k
        target = choices[best].copy()
        if p.patience:
            self._track_progress(target, here)
        self._target = (mode, target)
        self._last["target"] = target
        return target

    def _track_progress(self, target: np.ndarray, here: np.ndarray) -> None:
        """Give up a target the robot does not get closer to (see :meth:`_choose_target`)."""
        p = self.params
        dist = float(np.hypot(*(target - here)))
        same = self._progress is not None and np.hypot(*(target - self._progress[0])) <= 2 * p.step_length
        if not same or dist < self._progress[1] - 0.2:
            self._progress = (target, dist, 0)
            return
        self._progress = (self._progress[0], self._progress[1], self._progress[2] + 1)
        if self._progress[2] >= p.patience:
            self._given_up.append(self._progress[0])
            self._progress = None

    def _best_with_room(self, choices: np.ndarray, scores: np.ndarray) -> int:
        """Index of the highest-scoring cell of ``choices`` with room for the robot (the best
        overall if none has). Cells are checked in order of their score, ``ROOM_CHECK_BATCH`` at
        a time, so the usual case costs one small distance computation (and no full sort)."""
        k = ROOM_CHECK_BATCH
        if len(scores) > 4 * k:
            # the first batch of the order below: the k best, ties by index
            key = np.where(np.isfinite(scores), -scores, np.inf)
            best = (key <= np.partition(key, k - 1)[k - 1]).nonzero()[0]
            batch = best[key[best].argsort(kind="stable")][:k]
            batch = batch[np.isfinite(scores[batch])]
            room = nearest_segment_distance(choices.take(batch, axis=0), self.map.lines) >= self.task.robot_radius
            if room.any():
                return int(batch[room.argmax()])
        order = (-scores).argsort(kind="stable")
        order = order[np.isfinite(scores[order])]
        for start in range(0, len(order), ROOM_CHECK_BATCH):
            batch = order[start:start + ROOM_CHECK_BATCH]
            room = nearest_segment_distance(choices.take(batch, axis=0), self.map.lines) >= self.task.robot_radius
            if room.any():
                return int(batch[room.argmax()])
        return int(order[0])

    def _heading_to(self, here: np.ndarray, target: np.ndarray, ids: np.ndarray) -> tuple[float, bool]:
        """Heading (rad) straight to ``target`` when the map shows no wall between (or without
        ``plan_paths``), else along the shortest path through the detected cells with room for
        the robot, to the cell with room nearest the target (a target cell against a wall is no
        place to drive into); and whether a path was planned."""
        straight = math.atan2(target[1] - here[1], target[0] - here[0])
        if not self.params.plan_paths or self.map.visible_from(here, target[None])[0]:
            return straight, False
        size = self.params.cell_size
        free = self._cells_with_room(ids)
        if not len(free):
            return straight, False
        goal = free[int(np.hypot(*((free + 0.5) * size - target).T).argmin())]
        path = grid_path(free, tuple(np.floor(here / size).astype(int)), tuple(goal))
        if len(path) < 2:
            return straight, False
        return heading_along((path + 0.5) * size, here, self.map.visible_from, 2 * self.params.step_length), True

    def _cells_with_room(self, ids: np.ndarray) -> np.ndarray:
        """Grid indices of the detected cells whose centres keep the robot's radius from every
        mapped line: where planned paths may run (cached per map version)."""
        if self._room_cells[0] != self.map.version:
            size, radius, lines = self.params.cell_size, self.task.robot_radius, self.map.lines
            ij = np.column_stack(cell_indices(ids))
            centres = (ij + 0.5) * size
            # a centre outside every line's bounding box grown by the radius keeps it from all; the
            # centres run by x (ids ascend by i), so a box's x range is a slice of them
            lo, hi = np.minimum(lines[:, :2], lines[:, 2:]) - radius, np.maximum(lines[:, :2], lines[:, 2:]) + radius
            x, y = centres[:, 0], centres[:, 1]
            first, last = x.searchsorted(lo[:, 0], side="left"), x.searchsorted(hi[:, 0], side="right")
            near = np.zeros(len(ij), dtype=bool)
            for a, b, y0, y1 in zip(first.tolist(), last.tolist(), lo[:, 1].tolist(), hi[:, 1].tolist()):
                if a < b:
                    near[a:b] |= (y[a:b] >= y0) & (y[a:b] <= y1)
            clear = ~near
            clear[near] = nearest_segment_distance(centres[near], lines) >= radius
            self._room_cells = (self.map.version, ij[clear])
        return self._room_cells[1]

    def _discard(self, here: np.ndarray, centres: np.ndarray, ids: np.ndarray, d_hat: float) -> np.ndarray:
        """Eqs. (5)-(6): add the cells within d_hat (m) that the robot sees to D; return which of
        the cells ``ids`` are in D.

        Reading taken: a cell is seen when its side nearest the robot is, i.e. the line of sight
        is tested to the point half a cell short of the centre. A cell that a mapped wall cuts
        (its centre between the fitted line and the laser's hits, where a grid not aligned with
        the walls puts centres) would otherwise never be seen and stay a candidate for good,
        one the robot cannot reach either."""
        in_d = in_sorted(ids, self.discarded)
        if d_hat <= 0 or len(ids) == 0:
            return in_d
        dx, dy = centres[:, 0] - here[0], centres[:, 1] - here[1]
        r2 = dx * dx + dy * dy
        near = ((r2 < d_hat * d_hat) & ~in_d).nonzero()[0]
        if not len(near):
            return in_d
        short = np.maximum(0.0, 1.0 - 0.5 * self.params.cell_size / np.sqrt(r2[near]))
        points = columns(here[0] + dx[near] * short, here[1] + dy[near] * short)
        seen = near[self.map.visible_from(here, points, max_distance=d_hat)]
        if len(seen):
            self.discarded = insert_sorted(self.discarded, ids[seen])[0]  # ascending, none in D yet
            in_d[seen] = True
        return in_d

    def _looping(self, here: np.ndarray) -> bool:
        p = self.params
        return looping(self.visits, here, p.loop_window, p.loop_visits, p.loop_radius)

    def diagnose(self, source_position) -> dict:
        """Whether the cell holding the true source was discarded (for the trial's result)."""
        centres, ids = self.map.detected_cells(self.params.cell_size)
        if not len(ids):
            return {"source_discarded": False, "kicks": self.kicks, "restarts": self.restarts}
        gap = np.abs(centres - np.asarray(source_position)).max(axis=1)
        own = gap <= self.params.cell_size / 2
        discarded = bool(own.any() and in_sorted(ids[own], self.discarded).any())
        return {"source_discarded": discarded, "kicks": self.kicks, "restarts": self.restarts}

    def snapshot(self) -> dict:
        """The map, D, C and the force at the latest decision (for figures)."""
        if not self._last:
            return {}
        centres, ids = self.map.detected_cells(self.params.cell_size)
        return {"lines": self.map.lines.copy(), "compensation": self.map.compensation.copy(),
                "discarded": centres[in_sorted(ids, self.discarded)], "candidate": self._last["candidate"].copy(),
                "force": self._last["g"].tolist(),
                "target": np.asarray(self._last.get("target", [np.nan] * 2)).tolist(),
                "d_hat": self._last["d_hat"]}


def in_sorted(values: np.ndarray, sorted_array: np.ndarray) -> np.ndarray:
    """Whether each of ``values`` occurs in the ascending ``sorted_array`` (a binary search,
    cheaper than np.isin's sort for the discarded set)."""
    if not len(sorted_array):
        return np.zeros(len(values), dtype=bool)
    at = np.minimum(sorted_array.searchsorted(values), len(sorted_array) - 1)
    return sorted_array[at] == values


class FFSPaperController(FFSController):
    """FFS with the paper's rules alone (:data:`PAPER_RULES`): every addition of ours off."""

    name = "ffs-paper"
    Params = FFSPaperParams
