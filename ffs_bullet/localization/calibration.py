"""Online calibration of the odometry from the scan matcher's corrections.

A differential drive's odometry drifts by three systematic errors of its wheel model: a
difference of the wheels' scales turns it while it drives straight, a common scale error against
the track width over- or under-counts its turns, and the common scale error itself stretches
the distances it drives. Each accepted match corrects the prediction the odometry made since
the previous one, and those corrections measure the errors:

- heading: the wheels rolled ``L`` and ``R`` (m) in the interval, and the match turned the
  heading by ``c = (alpha (R + L) + beta (R - L)) / b`` (rad; to first order, for an axle ``b``
  wide): ``alpha`` is the heading the odometry misses while it drives straight (half the wheels'
  scale difference, with the sign that corrects it) and ``beta`` the share of its turns it
  misses (the common scale error against the track width's);
- distance: the predicted displacement was ``D`` (m) and the match moved the position along it
  by ``s = gamma D``, where ``gamma`` is the share of the distance the odometry misses. Along a
  corridor without features the scan cannot see this, so it is learnt only from matches whose
  scan pinned the position along the displacement (:meth:`OdometryCalibration.update_distance`).

Recursive least squares with exponential forgetting estimates (alpha, beta) and gamma, and each
tick's travels are corrected: ``d = (alpha (r + l) + beta (r - l)) / 2`` turns them (the left
wheel's ``-d``, the right one's ``+d``) and ``gamma (l + r) / 2`` is added to both.
"""

from __future__ import annotations

import math

import numpy as np

#: Sigma (rad) of a heading correction that the estimate does not explain (matching noise, slip).
HEADING_SIGMA = 0.002
#: Corrections beyond this many sigmas of what the estimate predicts do not update it (a slip).
OUTLIER_SIGMAS = 5.0
#: Forgetting factor per update (a memory of about 1 / (1 - FORGET) matches).
FORGET = 0.995


class OdometryCalibration:
    """(alpha, beta, gamma) of the module docstring, from priors of sigmas ``heading_sigmas``
    (alpha, beta) and ``distance_sigma`` (gamma) around zero, for an axle ``track`` (m) wide."""

    def __init__(self, heading_sigmas: tuple[float, float], distance_sigma: float, track: float):
        self.track = track
        self.heading = np.zeros(2)
        self.heading_cov = np.diag([max(s, 1e-4) ** 2 for s in heading_sigmas])
        self.distance = 0.0
        self.distance_var = max(distance_sigma, 1e-4) ** 2
        self.updates = {"heading": 0, "distance": 0, "outliers": 0}

    def apply(self, left: float, right: float) -> tuple[float, float]:
        """The travels (m) of one tick with the calibration applied."""
        alpha, beta = self.heading
        d = 0.5 * (alpha * (right + left) + beta * (right - left))
        stretch = 0.5 * self.distance * (left + right)
        return left - d + stretch, right + d + stretch

    def update_heading(self, left: float, right: float, correction: float) -> None:
        """Learn from a match's heading ``correction`` (rad) after the wheels rolled ``left``
        and ``right`` (m, as counted) since the previous accepted match."""
        h = np.array([right + left, right - left]) / self.track
        if not h.any():
            return
        p = self.heading_cov
        s = float(h @ p @ h) + HEADING_SIGMA ** 2
        if abs(correction) > OUTLIER_SIGMAS * math.sqrt(s):
            self.updates["outliers"] += 1
            return
        gain = p @ h / s
        self.heading = self.heading + gain * correction
        self.heading_cov = (p - np.outer(gain, h @ p)) / FORGET
        self.updates["heading"] += 1

    def update_distance(self, predicted: float, correction: float, sigma: float) -> None:
        """Learn from a match that moved the position by ``correction`` (m) along a predicted
        displacement of ``predicted`` (m) since the previous accepted match, known to ``sigma`` (m)."""
        s = predicted * predicted * self.distance_var + sigma * sigma
        if abs(correction) > OUTLIER_SIGMAS * math.sqrt(s):
            self.updates["outliers"] += 1
            return
        gain = self.distance_var * predicted / s
        self.distance += gain * correction
        self.distance_var = (1.0 - gain * predicted) * self.distance_var / FORGET
        self.updates["distance"] += 1

    def summary(self) -> dict:
        return {"alpha": float(self.heading[0]), "beta": float(self.heading[1]), "gamma": self.distance,
                **self.updates}
