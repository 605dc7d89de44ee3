"""Point-to-line ICP of one scan against the grid map, with the odometry's prediction as a prior.

:func:`register` moves the pose (x, y, yaw) so that the scan's points lie on the map's lines:
Gauss-Newton on the point-to-line distances, each point paired with the line of the nearest
straight cell (:meth:`GridMap.nearest`), on the pairs within ``max_distance`` first and then
within ``min_distance``, with a Huber weight (scale ``huber`` m, also the distances' sigma) and
the prediction's Gaussian prior added to the normal equations. The prior keeps the directions the
scan cannot see where the odometry put them (along a corridor without features the match
would otherwise slide), and is negligible where hundreds of points constrain the pose.

The match is judged before it is used (:class:`Match`): too few points on lines, too small a
share of the scan on the map, too large an RMS distance, or a correction the prediction's
uncertainty does not explain (squared Mahalanobis distance above ``gate``) rejects it. A
rejected match leaves the prediction in place: the estimate never jumps to a poor fit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..motion.kinematics import wrap_angle
from .config import MatcherConfig
from .gridmap import GridMap


@dataclass(frozen=True)
class Match:
    """The outcome of one registration: the fitted ``pose`` and its ``covariance`` (3 x 3, m and
    rad), the ``information`` (3 x 3) the scan alone gave, whether it is ``accepted`` and, if
    not, the ``reason``; ``matched`` points on lines out of ``points``, their ``rms`` distance
    (m) and the Gauss-Newton ``steps`` taken."""

    pose: tuple[float, float, float]
    covariance: np.ndarray
    information: np.ndarray
    accepted: bool
    reason: str
    matched: int
    points: int
    rms: float
    steps: int


def transform(points: np.ndarray, pose) -> np.ndarray:
    """Robot-frame points (n, 2) in the world frame of ``pose`` (x, y, yaw)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return points @ np.array([[c, s], [-s, c]]) + (pose[0], pose[1])


def register(points: np.ndarray, prior, prior_cov: np.ndarray, grid: GridMap, cfg: MatcherConfig) -> Match:
    """Register robot-frame ``points`` (n, 2) in m against ``grid``, starting from and regularised
    by the predicted pose ``prior`` with covariance ``prior_cov`` (see the module docstring).

    Points are paired with lines (one KD-tree query) within ``max_distance``; a round of up to
    three Gauss-Newton steps runs on the pairs whose distance is within ``max_distance``, the
    following rounds on those within ``min_distance``. The pairs are made again whenever the
    pose has moved a point of the scan by half a cell since they were made, and the matching
    ends once a round at ``min_distance`` moved the pose by less than a hundredth of a cell (a
    point at the scan's median range included); that round's distances judge the match."""
    prior = np.asarray(prior, dtype=float)
    info_prior = np.linalg.inv(prior_cov)
    pose = prior.copy()
    ranges = np.hypot(points[:, 0], points[:, 1])
    typical = float(np.median(ranges)) if len(points) else 0.0
    far = float(ranges.max()) if len(points) else 0.0

    def moved(a, b, lever: float = typical) -> float:
        return math.hypot(a[0] - b[0], a[1] - b[1]) + lever * abs(wrap_angle(a[2] - b[2]))

    reach = cfg.max_distance
    pairs, paired_at = _Pairs(points, pose, grid, reach), pose.copy()
    hessian, steps, e = info_prior, 0, np.empty(0)
    for _ in range(cfg.rounds):
        start = pose.copy()
        for _ in range(3):
            steps += 1
            step, hessian, e = pairs.step(pose, prior, info_prior, reach, cfg.huber)
            pose += step
            pose[2] = wrap_angle(pose[2])
            if moved(step, (0.0, 0.0, 0.0)) < 0.01 * grid.cell:
                break
        if reach <= cfg.min_distance and moved(pose, start) < 0.01 * grid.cell:
            break
        reach = cfg.min_distance
        if moved(pose, paired_at, far) > 0.5 * grid.cell:
            pairs, paired_at = _Pairs(points, pose, grid, reach), pose.copy()
    matched = len(e)
    rms = float(np.sqrt(np.mean(e * e))) if matched else math.inf
    reason = _judge(pose - prior, prior_cov, matched, len(points), rms, cfg)
    return Match(pose=(float(pose[0]), float(pose[1]), float(pose[2])), covariance=np.linalg.inv(hessian),
                 information=hessian - info_prior, accepted=not reason, reason=reason, matched=matched,
                 points=len(points), rms=rms, steps=steps)


class _Pairs:
    """The points (robot frame) that have a straight cell within ``reach`` (m) at ``pose`` whose
    line faces the laser, each with that cell's line n . p = c; a point's distance to its line at
    pose (x, y, yaw) is ``cos(yaw) a + sin(yaw) b + n . (x, y) - c``, with ``a = n . p`` and
    ``b = n x p``. The line faces the laser when its normal (towards the side the map saw it
    from) is against the beam, ``n . R(yaw) p < 0``: a point on the far face of a thin wall
    does not pair with the near face."""

    def __init__(self, points: np.ndarray, pose, grid: GridMap, reach: float):
        idx = grid.nearest(transform(points, pose), reach)
        ok = idx >= 0
        p, n, c = points[ok], grid.normals[idx[ok]], grid.offsets[idx[ok]]
        a = n[:, 0] * p[:, 0] + n[:, 1] * p[:, 1]
        b = n[:, 1] * p[:, 0] - n[:, 0] * p[:, 1]
        facing = math.cos(pose[2]) * a + math.sin(pose[2]) * b < 0
        self.n, self.c, self.a, self.b = n[facing], c[facing], a[facing], b[facing]

    def step(self, pose, prior, info_prior, reach: float, huber: float):
        """One Gauss-Newton step of the distances within ``reach`` (m) and the prior; returns the
        step, the normal equations' matrix and the distances used (m)."""
        cos, sin = math.cos(pose[2]), math.sin(pose[2])
        e = cos * self.a + sin * self.b + self.n @ pose[:2] - self.c
        near = np.abs(e) <= reach
        e = e[near]
        jac = np.column_stack([self.n[near], cos * self.b[near] - sin * self.a[near]])
        w = np.minimum(1.0, huber / np.maximum(np.abs(e), 1e-12)) / huber ** 2
        off = pose - prior
        off[2] = wrap_angle(off[2])
        hessian = (jac.T * w) @ jac + info_prior
        gradient = jac.T @ (w * e) + info_prior @ off
        return -np.linalg.solve(hessian, gradient), hessian, e


def _judge(correction: np.ndarray, prior_cov: np.ndarray, matched: int, points: int, rms: float,
           cfg: MatcherConfig) -> str:
    """Why the match is rejected ('' if it is not)."""
    if matched < cfg.min_matched:
        return "few_points"
    if matched < cfg.min_overlap * points:
        return "low_overlap"
    if rms > cfg.max_rms:
        return "high_rms"
    correction = correction.copy()
    correction[2] = wrap_angle(correction[2])
    spread = prior_cov + np.diag([cfg.gate_floor_xy ** 2, cfg.gate_floor_xy ** 2, cfg.gate_floor_yaw ** 2])
    if float(correction @ np.linalg.solve(spread, correction)) > cfg.gate:
        return "gate"
    return ""
