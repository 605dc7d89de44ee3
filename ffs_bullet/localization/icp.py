"""Point-to-line ICP of one scan against the grid map, with the odometry's prediction as a prior.

:func:`register` moves the pose (x, y, yaw) so that the scan's points lie on the map's lines:
Gauss-Newton on the point-to-line distances, each point paired with the line of the nearest
straight cell (:meth:`GridMap.nearest`) within a distance that shrinks from ``max_distance`` to
``min_distance``, with a Huber weight (scale ``huber`` m, also the distances' sigma) and the
prediction's Gaussian prior added to the normal equations. The prior keeps the directions the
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
    rad), whether it is ``accepted`` and, if not, the ``reason``; ``matched`` points on lines out
    of ``points``, their ``rms`` distance (m) and the Gauss-Newton ``iterations`` run."""

    pose: tuple[float, float, float]
    covariance: np.ndarray
    accepted: bool
    reason: str
    matched: int
    points: int
    rms: float
    iterations: int


def transform(points: np.ndarray, pose) -> np.ndarray:
    """Robot-frame points (n, 2) in the world frame of ``pose`` (x, y, yaw)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return points @ np.array([[c, s], [-s, c]]) + (pose[0], pose[1])


def register(points: np.ndarray, prior, prior_cov: np.ndarray, grid: GridMap, cfg: MatcherConfig) -> Match:
    """Register robot-frame ``points`` (n, 2) in m against ``grid``, starting from and regularised
    by the predicted pose ``prior`` with covariance ``prior_cov`` (see the module docstring).

    Points are paired with lines (one KD-tree query) within a distance that starts at
    ``max_distance``, and the Gauss-Newton steps run on those pairs (up to three, until a step moves the pose by less
    than a hundredth of a cell); then the pairs are made again at half the distance, until a pairing at
    ``min_distance`` no longer moves the pose (by a tenth of a cell, a point at the scan's median
    range included). That last pairing's distances judge the match."""
    prior = np.asarray(prior, dtype=float)
    info_prior = np.linalg.inv(prior_cov)
    pose = prior.copy()
    typical = float(np.median(np.hypot(points[:, 0], points[:, 1]))) if len(points) else 0.0
    reach = cfg.max_distance
    hessian, steps, e = info_prior, 0, np.empty(0)
    for _ in range(cfg.iterations):
        pairs = _pair(points, pose, grid, reach)
        start = pose.copy()
        for _ in range(3):
            steps += 1
            step, hessian, e = _gauss_newton(pairs, pose, prior, info_prior, reach, cfg.huber)
            pose += step
            pose[2] = wrap_angle(pose[2])
            if math.hypot(step[0], step[1]) + typical * abs(step[2]) < 0.01 * grid.cell:
                break
        moved = math.hypot(pose[0] - start[0], pose[1] - start[1]) + typical * abs(wrap_angle(pose[2] - start[2]))
        if reach <= cfg.min_distance and moved < 0.1 * grid.cell:
            break
        reach = max(cfg.min_distance, 0.5 * reach)
    matched = len(e)
    rms = float(np.sqrt(np.mean(e * e))) if matched else math.inf
    reason = _judge(pose - prior, prior_cov, matched, len(points), rms, cfg)
    return Match(pose=(float(pose[0]), float(pose[1]), float(pose[2])), covariance=np.linalg.inv(hessian),
                 accepted=not reason, reason=reason, matched=matched, points=len(points), rms=rms, iterations=steps)


def _pair(points: np.ndarray, pose, grid: GridMap, reach: float):
    """The points (robot frame) that have a straight cell within ``reach`` (m) at ``pose``, with
    that cell's line (normal, offset)."""
    idx = grid.nearest(transform(points, pose), reach)
    ok = idx >= 0
    return points[ok], grid.normals[idx[ok]], grid.offsets[idx[ok]]


def _gauss_newton(pairs, pose, prior, info_prior, reach: float, huber: float):
    """One Gauss-Newton step of the point-to-line distances of ``pairs`` within ``reach`` (m)
    and the prior; returns the step, the normal equations' matrix and the distances used (m)."""
    points, n, offsets = pairs
    q = transform(points, pose)
    e = np.einsum("ij,ij->i", n, q) - offsets
    near = np.abs(e) <= reach
    q, n, e = q[near], n[near], e[near]
    rel = q - pose[:2]
    jac = np.column_stack([n, n[:, 1] * rel[:, 0] - n[:, 0] * rel[:, 1]])
    w = np.minimum(1.0, huber / np.maximum(np.abs(e), 1e-12)) / huber ** 2
    off = pose - prior
    off[2] = wrap_angle(off[2])
    hessian = (jac * w[:, None]).T @ jac + info_prior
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
