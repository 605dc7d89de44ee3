"""Online calibration of the odometry's heading from the scan matcher's corrections.

A differential drive's heading drifts by two systematic errors of its wheel model: a difference
of the wheels' scales turns it while it drives straight, and a common scale error against the
track width over- or under-counts its turns. Between two accepted matches the wheels rolled
``L`` and ``R`` (m); the heading correction ``c`` (rad) the later match made is then, to first
order, ``c = (alpha (R + L) + beta (R - L)) / b`` for an axle ``b`` wide: ``alpha`` is the
heading the odometry misses while it drives straight (half the wheels' scale difference, with
the sign that corrects it) and ``beta`` the share of its turns it misses (the common scale error
against the track width's). A recursive least
squares estimate of (alpha, beta), with exponential forgetting, corrects each tick's travels:
the left wheel's by ``-d`` and the right one's by ``+d``, ``d = (alpha (r + l) + beta (r - l)) / 2``,
which turns the odometry's heading and leaves its mean travel as counted. The mean scale itself
is not estimated: along a corridor without features the matcher cannot see it.
"""

from __future__ import annotations

import math

import numpy as np

#: Sigma (rad) of a heading correction that the estimate does not explain (matching noise, slip).
CORRECTION_SIGMA = 0.002
#: Corrections beyond this many sigmas of what the estimate predicts do not update it (a slip).
OUTLIER_SIGMAS = 5.0
#: Forgetting factor per update (a memory of about 1 / (1 - FORGET) matches).
FORGET = 0.995


class HeadingCalibration:
    """(alpha, beta) of the module docstring, from a prior of sigmas ``alpha_sigma`` and
    ``beta_sigma`` (fractions) around zero, for an axle ``track`` (m) wide."""

    def __init__(self, alpha_sigma: float, beta_sigma: float, track: float):
        self.track = track
        self.estimate = np.zeros(2)
        self.covariance = np.diag([max(alpha_sigma, 1e-4) ** 2, max(beta_sigma, 1e-4) ** 2])
        self.updates = 0
        self.outliers = 0

    def apply(self, left: float, right: float) -> tuple[float, float]:
        """The travels (m) of one tick with the heading calibration applied."""
        alpha, beta = self.estimate
        d = 0.5 * (alpha * (right + left) + beta * (right - left))
        return left - d, right + d

    def update(self, left: float, right: float, correction: float) -> None:
        """Learn from a match's heading ``correction`` (rad) after the wheels rolled ``left``
        and ``right`` (m, as counted) since the previous accepted match."""
        h = np.array([right + left, right - left]) / self.track
        if not h.any():
            return
        p = self.covariance
        s = float(h @ p @ h) + CORRECTION_SIGMA ** 2
        if abs(correction) > OUTLIER_SIGMAS * math.sqrt(s):
            self.outliers += 1
            return
        gain = p @ h / s
        self.estimate = self.estimate + gain * correction
        self.covariance = (p - np.outer(gain, h @ p)) / FORGET
        self.updates += 1

    def summary(self) -> dict:
        return {"alpha": float(self.estimate[0]), "beta": float(self.estimate[1]), "updates": self.updates,
                "outliers": self.outliers}
