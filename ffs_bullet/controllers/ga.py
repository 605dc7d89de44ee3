"""Plain gradient ascent (GA): step along the RSS gradient, nothing else.

At each decision the robot remembers the mean RSS of its position (:class:`RssMemory`) and
estimates the gradient with the paper's eq. 7 over the visited positions within eta2; it steps
one step length along it. With no gradient (the first decision, no earlier position within
eta2, or every reading dropped out) it steps in a uniformly random direction. Eq. 7 only sees
the directions the neighbours lie in: when they lie on a line through the robot (spread across
it below ``probe_spread``, as after straight steps) it first probes one step across that line
(side drawn at random), so the estimate is two-dimensional; ``probe_spread = 0`` turns this
off. It has no way
out of a local basin: once its last ``loop_window`` positions all lie within ``loop_radius`` of
their mean it has converged and ends the trial with reason ``looping`` (at the source the
trial would already have ended in success). This is the trap that FFS is built to avoid.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..observation import Decision, Observation
from .base import Controller
from .memory import RssMemory
from .params import param


@dataclass(frozen=True)
class GAParams:
    eta2: float = param(1.0, 0.5, 3.0, help="neighbourhood radius of the RSS gradient estimate, eq. 7 (m)")
    loop_window: int = param(16, 4, 200, integer=True, help="decisions that must stay within loop_radius to stop")
    loop_radius: float = param(1.0, 0.2, 5.0, help="radius (m) around their mean of the last loop_window positions")
    probe_spread: float = param(0.1, 0.0, 0.5, help="probe across the line of the neighbours when their spread "
                                                    "across it is below this (m); 0: never")


class GradientAscentController(Controller):
    name = "ga"
    reads_scan = False
    Params = GAParams

    def reset(self, task, rng) -> None:
        super().reset(task, rng)
        self.memory = RssMemory()
        self.recent: deque = deque(maxlen=self.params.loop_window)

    def decide(self, obs: Observation) -> Decision:
        here = obs.position
        self.recent.append(here)
        self.memory.observe(obs)
        g = self.memory.gradient(self.params.eta2)
        info = {"gradient": [float(g[0]), float(g[1])]}
        if self._converged():
            return Decision(heading=obs.pose[2], step_length=0.0, mode="converged", info=info, done=True,
                            reason="looping")
        across = self._flat_direction(here) if (g[0] or g[1]) else None
        if across is not None:
            heading, mode = across + (math.pi if self.rng.random() < 0.5 else 0.0), "probe"
        elif g[0] or g[1]:
            heading, mode = math.atan2(g[1], g[0]), "gradient"
        else:
            heading, mode = float(self.rng.uniform(-math.pi, math.pi)), "random"
        return Decision(heading=heading, step_length=self.task.step_length, mode=mode, info=info)

    def _flat_direction(self, here: np.ndarray) -> float | None:
        """The direction (rad) across the neighbours within eta2 when they lie on a line through
        ``here`` (spread across it below ``probe_spread``), else None."""
        d = self.memory.positions[:-1] - here
        d = d[np.einsum("ij,ij->i", d, d) < self.params.eta2**2]
        if not len(d) or self.params.probe_spread <= 0:
            return None
        values, vectors = np.linalg.eigh(d.T @ d / len(d))
        if math.sqrt(max(values[0], 0.0)) >= self.params.probe_spread:
            return None
        return math.atan2(vectors[1, 0], vectors[0, 0])

    def _converged(self) -> bool:
        if len(self.recent) < self.params.loop_window:
            return False
        pts = np.asarray(self.recent)
        spread = np.hypot(*(pts - pts.mean(axis=0)).T)
        return bool(spread.max() <= self.params.loop_radius)
