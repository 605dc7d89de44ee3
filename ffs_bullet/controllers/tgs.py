"""TGS, the Theseus gradient guide (after Zhang et al., ICRA 2011): a gradient-guided
self-avoiding walk that goes back along its own thread to the most promising place it left.

The plane is divided into square *places* of side ``cell``. The robot remembers each place it
visited: where it first stood there, the mean RSS it read there, and the place it came from.
These links form the *thread* (a tree rooted at the start), along which every visited place can
be reached again. At each decision, at place p:

1. It tries ``directions`` headings spread evenly around the eq. 7 gradient g (around the
   previous heading while g is zero), in order of their turn from g (0, then +-1, +-2, ...
   spacings; the sign tried first is drawn at random). A heading is a *way out* of p if the
   current laser scan shows a free lane for one step plus ``margin`` beyond the robot's front
   and it leads to an unvisited place one step away. Places with ways out are the *frontier*.
2. If p has a way out and p's RSS is no more than ``switch_db`` below that of the best (highest
   RSS) frontier place, it takes p's first way out: the gradient guides, unvisited places are
   preferred, so a local maximum does not hold it.
3. Otherwise (every way out of p visited, or p clearly worse) it backtracks: one step along the
   thread toward the best frontier place.
4. With no frontier left it forgets the visited places and starts afresh where it stands.

TGS uses the laser only to tell which headings are open right around the robot, never the map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..motion.kinematics import wrap_angle
from ..motion.lanes import SIDE_MARGIN_M, lane_clearance
from ..observation import Decision, Observation, mean_dbm
from .base import Controller
from .memory import RssMemory
from .params import param

#: Shortest backtracking step (m), so that a place just across a boundary is still reached.
MIN_BACKTRACK = 0.05

Cell = tuple[int, int]


@dataclass(frozen=True)
class TGSParams:
    cell: float = param(0.488, 0.2, 1.5, scale="log", help="side of the square places marked visited (m)")
    directions: int = param(8, 4, 16, integer=True, help="headings tried at each place, evenly spread (count)")
    margin: float = param(0.1, 0.0, 0.6, help="free room the laser must show beyond the robot's front "
                                              "at the end of a step for a heading to be open (m)")
    switch_db: float = param(6.0, 0.0, 30.0, help="how far the current place's RSS may fall below the best "
                                                  "frontier place's before the robot goes back to it (dB)")
    eta2: float = param(1.0, 0.5, 3.0, help="neighbourhood radius of the RSS gradient estimate, eq. 7 (m)")


@dataclass
class Place:
    """A visited place: first position (m), the mean readings of its visits (dBm), the place it
    was entered from, and the unvisited places its ways out led to when last seen."""

    position: np.ndarray
    parent: Cell | None
    visit_readings: list = field(default_factory=list)
    exits: set = field(default_factory=set)
    #: The mean RSS of the place (dBm), averaged as powers like every reading; -inf before one.
    rss: float = -math.inf

    def add_reading(self, z: float) -> None:
        """Add one visit's mean reading (dBm) to the place's mean
        (:func:`~ffs_bullet.observation.mean_dbm`)."""
        self.visit_readings.append(z)
        self.rss = mean_dbm(self.visit_readings)


class TGSController(Controller):
    name = "tgs"
    Params = TGSParams

    def reset(self, task, rng) -> None:
        super().reset(task, rng)
        self.memory = RssMemory()
        self.places: dict[Cell, Place] = {}
        self.frontier: set[Cell] = set()
        self.awaiting: dict[Cell, set[Cell]] = {}  # unvisited place -> places with a way out to it
        self.current: Cell | None = None
        self.heading: float | None = None

    def place(self, xy) -> Cell:
        return int(math.floor(xy[0] / self.params.cell)), int(math.floor(xy[1] / self.params.cell))

    def arrive(self, here: np.ndarray, reading: float | None) -> Cell:
        """Record the visit at ``here``; new places are tied to the thread at the last place."""
        cell = self.place(here)
        if cell not in self.places:
            self.places[cell] = Place(here.copy(), self.current if self.current in self.places else None)
            for p in self.awaiting.pop(cell, ()):
                if not self.places[p].exits - self.places.keys():
                    self.frontier.discard(p)
        if reading is not None:
            self.places[cell].add_reading(reading)
        self.current = cell
        return cell

    def headings(self, g: np.ndarray, fallback: float) -> list[float]:
        """Candidate headings (rad), in the order they are tried."""
        base = math.atan2(g[1], g[0]) if np.any(g) else fallback
        n = self.params.directions
        sign = 1 if self.rng.random() < 0.5 else -1
        offsets = [0]
        for k in range(1, n // 2 + 1):
            offsets += [sign * k, -sign * k] if 2 * k < n else [k]
        return [wrap_angle(base + k * 2 * math.pi / n) for k in offsets]

    def scan_reach(self) -> float:
        """TGS looks one step plus the margin beyond the robot's front (:meth:`ways_out`)."""
        return self.task.step_length + self.task.robot_radius + self.params.margin

    def ways_out(self, here: np.ndarray, g: np.ndarray, points: np.ndarray, fallback: float) -> list:
        """(heading, place) of every way out of ``here``, in the order of :meth:`headings`."""
        step = self.task.step_length
        reach = step + self.task.robot_radius + self.params.margin
        out = []
        for h in self.headings(g, fallback):
            target = self.place((here[0] + step * math.cos(h), here[1] + step * math.sin(h)))
            if target not in self.places and \
                    lane_clearance(here, h, points, self.task.robot_radius + SIDE_MARGIN_M) > reach:
                out.append((h, target))
        return out

    def set_exits(self, cell: Cell, exits: list) -> None:
        self.places[cell].exits = {t for _, t in exits}
        for t in self.places[cell].exits:
            self.awaiting.setdefault(t, set()).add(cell)
        if exits:
            self.frontier.add(cell)
        else:
            self.frontier.discard(cell)

    def route_step(self, start: Cell, goal: Cell) -> Cell:
        """The next place after ``start`` on the thread from ``start`` to ``goal``."""
        up = [goal]
        while self.places[up[-1]].parent is not None:
            up.append(self.places[up[-1]].parent)
        on_goal_side = {c: i for i, c in enumerate(up)}
        if start in on_goal_side:  # goal lies below start: step down toward it
            return up[on_goal_side[start] - 1]
        return self.places[start].parent

    def decide(self, obs: Observation) -> Decision:
        here = obs.position
        fallback = obs.pose[2] if self.heading is None else self.heading
        reading = self.memory.observe(obs)
        g = self.memory.gradient(self.params.eta2)
        cell = self.arrive(here, reading)
        points = obs.scan.hit_points() if obs.scan is not None else np.empty((0, 2))
        exits = self.ways_out(here, g, points, fallback)
        self.set_exits(cell, exits)
        info = {"gradient": [float(g[0]), float(g[1])], "places": len(self.places), "frontier": len(self.frontier)}
        if not self.frontier:
            kept = self.places[cell]
            self.places = {cell: Place(kept.position, None, kept.visit_readings, rss=kept.rss)}
            self.awaiting = {}
            exits = self.ways_out(here, g, points, fallback)
            self.set_exits(cell, exits)
            self.heading = exits[0][0] if exits else fallback
            return Decision(heading=self.heading, step_length=self.task.step_length, mode="restart", info=info)
        best = max(self.frontier, key=lambda c: (self.places[c].rss, c == cell, c))
        if exits and self.places[cell].rss >= self.places[best].rss - self.params.switch_db:
            self.heading = exits[0][0]
            return Decision(heading=self.heading, step_length=self.task.step_length, mode="explore", info=info)
        hop = self.places[self.route_step(cell, best)].position
        gap = hop - here
        self.heading = math.atan2(gap[1], gap[0])
        return Decision(heading=self.heading, step_length=max(float(math.hypot(*gap)), MIN_BACKTRACK),
                        target=(float(hop[0]), float(hop[1])), mode="backtrack", info=info)
