"""Simplified bacterial chemotaxis (after Nurzaman et al. 2009): a biased random walk of runs
and tumbles.

The robot runs along its current heading one step at a time. After each step it remembers the
mean RSS of its position (:class:`RssMemory`) and reads whether the RSS rose on that step from
the eq. 7 gradient g projected on the direction u of the step actually driven (the last
commanded heading if the robot did not move): s = g . u (dB/m). If s > 0 it tumbles with
probability ``tumble_rising``, otherwise (the RSS fell or stayed, or every reading dropped out)
with probability ``tumble_falling``. A tumble picks a new heading uniformly on [-pi, pi); without
one the run goes on along the same heading. The first heading is the robot's yaw. Chemotaxis
uses neither the map nor the laser, and never the direction of g, only its sign along the run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..observation import Decision, Observation
from .base import Controller
from .memory import RssMemory
from .motion_history import motion_direction
from .params import param


@dataclass(frozen=True)
class ChemotaxisParams:
    tumble_rising: float = param(0.1, 0.0, 1.0, help="probability of a tumble after a step on which the RSS rose (1)")
    tumble_falling: float = param(1.0, 0.0, 1.0,
                                  help="probability of a tumble after a step on which the RSS did not rise (1)")
    eta2: float = param(1.0, 0.5, 3.0, help="neighbourhood radius of the RSS gradient estimate, eq. 7 (m)")


class ChemotaxisController(Controller):
    name = "chemotaxis"
    reads_scan = False
    Params = ChemotaxisParams

    def reset(self, task, rng) -> None:
        super().reset(task, rng)
        self.memory = RssMemory()
        self.last_position: np.ndarray | None = None
        self.heading: float | None = None

    def decide(self, obs: Observation) -> Decision:
        here = obs.position
        heading = obs.pose[2] if self.heading is None else self.heading
        step = motion_direction(self.last_position, here, heading)
        self.memory.observe(obs)
        g = self.memory.gradient(self.params.eta2)
        rate = float(g[0] * math.cos(step) + g[1] * math.sin(step))
        p = self.params.tumble_rising if rate > 0 else self.params.tumble_falling
        mode = "run"
        if self.rng.random() < p:
            heading, mode = float(self.rng.uniform(-math.pi, math.pi)), "tumble"
        self.last_position, self.heading = here, heading
        return Decision(heading=heading, step_length=self.task.step_length, mode=mode, info={"rate": rate})
