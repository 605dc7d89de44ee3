"""A controller written outside the package, as a user would (docs/controllers.md): keep going
while the RSS rises, turn around (by pi plus a random angle) when it falls. The plugin tests
load it by import path and by an entry point."""

import math
from dataclasses import dataclass

import numpy as np

from ffs_bullet.controllers import Controller
from ffs_bullet.controllers.params import param
from ffs_bullet.observation import Decision

#: Added to every heading; the tests change it to make a replay diverge.
BIAS = 0.0


@dataclass(frozen=True)
class ClimberParams:
    spread: float = param(0.4, 0.0, math.pi, help="standard deviation of the random part of a turn (rad)")


class Climber(Controller):
    name = "climber"
    Params = ClimberParams
    reads_scan = False

    def reset(self, task, rng) -> None:
        super().reset(task, rng)
        self.heading = None
        self.last = -math.inf

    def decide(self, obs) -> Decision:
        finite = obs.rss[np.isfinite(obs.rss)]
        rss = float(finite.mean()) if finite.size else -math.inf
        if self.heading is None:
            self.heading = obs.pose[2]
        elif rss < self.last:
            self.heading += math.pi + self.rng.normal(0.0, self.params.spread)
        self.last = rss
        return Decision(heading=self.heading + BIAS, step_length=self.task.step_length, mode="climb")


class NotAController:
    """Has a decide method but is no Controller subclass."""

    def decide(self, obs):
        return None
