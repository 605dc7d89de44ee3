"""What a controller sees and what it answers: pure data, no physics.

Units: metres, radians, seconds, dBm. Angles are in the world frame unless named otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def mean_dbm(readings) -> float:
    """The mean (dBm) of the finite ``readings`` (dBm) taken as powers: 10 log10 of their mean in
    mW, NaN when none is finite (every reading dropped out). Paper eq. (4) averages "power
    values"; every searcher, and the trajectory recorder, averages readings by this one rule, the
    readings at one position as well as those of the places around it."""
    r = np.asarray(readings, dtype=float).ravel()
    r = r[np.isfinite(r)]
    if not r.size:
        return math.nan
    top = float(r.max())
    return top + 10.0 * math.log10(float(np.mean(10.0 ** ((r - top) / 10.0))))


@dataclass(frozen=True)
class Calibration:
    """Transmitter calibration for the free-space law P(d) = P0 (d0 / d)^2 (paper eq. 1):
    ``p0_dbm`` is the received power (dBm) at ``d0`` (m). The radio sensor provides it; a
    searcher receives it with its task, like a robot told the transmitter's rating."""

    p0_dbm: float
    d0: float = 1.0


@dataclass(frozen=True)
class LaserScan:
    """One 2D laser scan taken at ``origin`` (x, y, yaw as the robot believes it).

    ``angles`` are beam directions in the sensor frame (rad), ``ranges`` the measured ranges
    (m; ``max_range`` where a beam saw nothing), ``hit`` whether a beam returned, and
    ``points`` the beam end points in the world frame (m), computed from the believed pose.
    """

    origin: tuple[float, float, float]
    angles: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray
    max_range: float
    time: float = 0.0

    @property
    def world_angles(self) -> np.ndarray:
        return self.angles + self.origin[2]

    @property
    def points(self) -> np.ndarray:
        a = self.world_angles
        return np.column_stack([self.origin[0] + self.ranges * np.cos(a), self.origin[1] + self.ranges * np.sin(a)])

    def hit_points(self) -> np.ndarray:
        """World-frame points (m) of the beams that returned."""
        return self.points[self.hit]


@dataclass(frozen=True)
class Observation:
    """The controller's input at one decision: time (s), believed pose, the latest scan and the
    RSS readings taken at this position (dBm; NaN marks a reading that dropped out).

    ``trail_positions`` (k, 2) and ``trail_rss`` (k, n) are the believed positions (m) and the
    readings (dBm) the antenna took while the robot drove since the previous decision."""

    time: float
    step: int
    pose: tuple[float, float, float]
    scan: LaserScan | None
    rss: np.ndarray = field(default_factory=lambda: np.empty(0))
    trail_positions: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    trail_rss: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))

    @property
    def position(self) -> np.ndarray:
        return np.array(self.pose[:2])


@dataclass(frozen=True)
class Decision:
    """A controller's answer: drive ``step_length`` (m) along world ``heading`` (rad).

    ``target`` is an optional point the heading was aimed at (for plots); ``mode`` names the
    rule that produced the decision (e.g. ``gradient``, ``random-turn``) and ``info`` carries
    small diagnostics that the recorder keeps. ``done`` ends the trial from the controller's
    side (e.g. FFS has discarded every candidate cell) with ``reason``.
    """

    heading: float
    step_length: float
    target: tuple[float, float] | None = None
    mode: str = ""
    info: dict = field(default_factory=dict)
    done: bool = False
    reason: str = ""

    def __post_init__(self):
        if not (math.isfinite(self.heading) and math.isfinite(self.step_length)) or self.step_length < 0:
            raise ValueError(f"invalid decision: heading {self.heading}, step {self.step_length}")
