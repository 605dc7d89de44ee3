"""GACRW: gradient ascent with correlated random walks (paper 2.2, Algorithm 1).

At each decision the robot remembers the mean RSS of its position (:class:`RssMemory`) and
estimates the gradient g with eq. 7. Let m be the previous motion: the displacement since the
previous decision, or the last commanded heading when the robot did not move (at the first
decision, the robot's yaw). If g . m > 0 the robot steps along g (gradient ascent); otherwise it
turns the direction of m by an angle drawn from N(0, sigma^2) truncated to [-pi, pi] (eq. 19)
and steps (the correlated random walk). A position whose readings all dropped out gives no
gradient, so it takes the random turn. GACRW uses neither the map nor the laser.

sigma = pi/2: the paper's extracted text prints it as "2 .pi", which is how the extraction
renders the fraction pi/2 (see docs/study.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

from ..motion.kinematics import wrap_angle
from ..observation import Decision, Observation
from .base import Controller
from .memory import RssMemory
from .params import param

#: Displacement (m) below which a step counts as no motion.
MIN_MOTION = 0.02


def truncated_normal(rng: np.random.Generator, sigma: float, bound: float = math.pi) -> float:
    """One draw (rad) of N(0, sigma^2) truncated to [-bound, bound] (eq. 19), by inverting the
    normal CDF at a uniform draw: exact, one random number, no rejection loop."""
    dist = NormalDist(0.0, sigma)
    lo, hi = dist.cdf(-bound), dist.cdf(bound)
    return dist.inv_cdf(lo + (hi - lo) * rng.random())


def motion_direction(previous: np.ndarray | None, here: np.ndarray, fallback: float) -> float:
    """Direction (rad) of the displacement from ``previous`` to ``here`` (m), or ``fallback``
    (rad) when there is no previous position or the robot moved less than :data:`MIN_MOTION`."""
    if previous is not None:
        d = here - previous
        if math.hypot(d[0], d[1]) > MIN_MOTION:
            return math.atan2(d[1], d[0])
    return fallback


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
        reading = self.memory.observe(obs)
        g = self.memory.gradient(self.params.eta2) if reading is not None else np.zeros(2)
        if g[0] * math.cos(motion) + g[1] * math.sin(motion) > 0:
            heading, mode = math.atan2(g[1], g[0]), "gradient"
        else:
            heading, mode = wrap_angle(motion + truncated_normal(self.rng, self.params.sigma)), "random-turn"
        self.last_position, self.heading = here, heading
        return Decision(heading=heading, step_length=self.task.step_length, mode=mode,
                        info={"gradient": [float(g[0]), float(g[1])]})
