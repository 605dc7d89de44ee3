"""GACRW: gradient ascent with correlated random walks (paper 2.2, Algorithm 1).

At each decision the robot remembers the mean RSS of its position (:class:`RssMemory`) and
estimates the gradient g with eq. 7. Let m be the previous motion: the displacement since the
previous decision, or the last commanded heading when the robot did not move (at the first
decision, the robot's yaw). If g . m > 0 the robot steps along g (gradient ascent); otherwise it
turns the direction of m by an angle drawn from N(0, sigma^2) truncated to [-pi, pi] (eq. 19)
and steps (the correlated random walk). A position whose readings all dropped out gives no
gradient, so it takes the random turn. GACRW uses neither the map nor the laser.

sigma = pi/2: the paper's extracted text prints it as "2 .pi", which is how the extraction
renders the fraction pi/2 (see docs/study.md). The turn is drawn by the sampler of the turning
law that the gradient-field analysis uses (:func:`ffs_bullet.analysis.crw.sample_turning`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.crw import sample_turning
from ..motion.kinematics import wrap_angle
from ..observation import Decision, Observation
from .base import Controller
from .memory import RssMemory
from .motion_history import motion_direction
from .params import param


@dataclass(frozen=True)
class GACRWParams:
    sigma: float = param(math.pi / 2, 0.1, 2 * math.pi, scale="log",
                         help="standard deviation of the random turn before truncation to [-pi, pi] (rad)")
    eta2: float = param(1.0, 0.5, 3.0, help="neighbourhood radius of the RSS gradient estimate, eq. 7 (m)")


class GACRWController(Controller):
    name = "gacrw"
    reads_scan = False
    Params = GACRWParams

    def reset(self, task, rng) -> None:
        super().reset(task, rng)
        self.memory = RssMemory()
        self.last_position: np.ndarray | None = None
        self.heading: float | None = None

    def decide(self, obs: Observation) -> Decision:
        here = obs.position
        motion = motion_direction(self.last_position, here, obs.pose[2] if self.heading is None else self.heading)
        self.memory.observe(obs)
        g = self.memory.gradient(self.params.eta2)
        if g[0] * math.cos(motion) + g[1] * math.sin(motion) > 0:
            heading, mode = math.atan2(g[1], g[0]), "gradient"
        else:
            heading, mode = wrap_angle(motion + float(sample_turning(self.rng, 1, self.params.sigma)[0])), "random-turn"
        self.last_position, self.heading = here, heading
        return Decision(heading=heading, step_length=self.task.step_length, mode=mode,
                        info={"gradient": [float(g[0]), float(g[1])]})
