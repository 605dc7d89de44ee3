"""Pose estimators: the pose a trial's robot believes, from the simulator, its wheels or its laser.

The trial loop owns one and asks it three things: :meth:`~PoseEstimator.tick` after every
control period's physics (the believed pose now), :meth:`~PoseEstimator.correct` with every laser
scan (the scan placed at the pose the estimator makes of it) and
:meth:`~PoseEstimator.odometry` (the position by which the motion layer measures the length it
drove: the wheels' own dead reckoning, which never jumps).

- ``truth`` (:class:`TruthPose`): the simulator's pose, through the pose faults of a noisy pose
  sensor if any.
- ``odometry`` (:class:`Odometry`): dead reckoning from the wheel encoders (:mod:`.encoders`),
  from the start pose the robot was placed at.
- ``scan-matching`` (:class:`ScanMatching`): odometry as the prediction, corrected at every scan
  by registering it against the estimator's own map (:mod:`.icp`, :mod:`.gridmap`), which grows
  by every accepted scan at its corrected pose: a 2D laser SLAM front end.

Only :class:`TruthPose` reads the simulator's pose; the others see the wheel angles and the scans.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import replace
from typing import ClassVar

import numpy as np

from ..observation import LaserScan
from .config import LocalizationConfig, MatcherConfig
from ..motion.kinematics import wrap_angle
from .calibration import OdometryCalibration
from .encoders import Encoders, WheelFaults, integrate
from .gridmap import GridMap
from .icp import register, transform

Pose = tuple[float, float, float]
#: Uncertainty (m, rad) of a prediction that has not moved since its last accepted match.
PREDICTION_FLOOR_XY = 0.005
PREDICTION_FLOOR_YAW = 0.01
#: Shortest predicted displacement (m) whose correction calibrates the odometry's distances.
MIN_DISPLACEMENT = 0.05
_FLOOR = np.diag([PREDICTION_FLOOR_XY ** 2, PREDICTION_FLOOR_XY ** 2, PREDICTION_FLOOR_YAW ** 2])


class PoseEstimator(ABC):
    """The interface the trial loop uses (see the module docstring); ``pose`` is the latest estimate."""

    mode: ClassVar[str] = ""
    #: How far (m) the scans given to :meth:`correct` should reach (0: the estimator reads none).
    scan_reach: float = 0.0
    pose: Pose

    @abstractmethod
    def tick(self) -> Pose:
        """Update after a control period's physics; the believed pose now."""

    @abstractmethod
    def odometry(self) -> tuple[float, float]:
        """The position (m) by which driven length is measured."""

    def correct(self, scan: LaserScan) -> LaserScan:
        """A scan just taken (placed at the current estimate); the estimate may move with it, and
        the scan is returned placed at the estimate."""
        return scan

    def summary(self) -> dict:
        """What the estimator did, as plain data for the trial's result."""
        return {}


class TruthPose(PoseEstimator):
    """The simulator's pose (``read_pose``), through ``perturb`` (the pose faults) if given."""

    mode = "truth"

    def __init__(self, read_pose: Callable[[], Pose], perturb: Callable[[Pose], Pose] | None = None):
        self.read_pose, self.perturb = read_pose, perturb
        self.tick()

    def tick(self) -> Pose:
        self._true = self.read_pose()
        self.pose = self.perturb(self._true) if self.perturb else self._true
        return self.pose

    def odometry(self) -> tuple[float, float]:
        return self._true[:2]


class Odometry(PoseEstimator):
    """Dead reckoning from the encoders of the wheel angles ``read_wheels`` returns (rad), from
    ``start`` (x, y, yaw in m, m, rad): the pose the robot was placed at."""

    mode = "odometry"

    def __init__(self, read_wheels: Callable[[], tuple[float, float]], start: Pose, wheel_radius: float, track: float,
                 config: LocalizationConfig, rng: np.random.Generator, wheel_faults: WheelFaults = WheelFaults()):
        self.read_wheels, self.config = read_wheels, config
        self.encoders = Encoders(config.encoder, wheel_radius, track, read_wheels(), rng, wheel_faults)
        self.pose = self.dead_reckoning = tuple(float(v) for v in start)
        self.travel = 0.0  # wheel travel (m), the mean of both wheels' absolute travel

    def tick(self) -> Pose:
        left, right = self.encoders.read(self.read_wheels())
        track = self.encoders.track
        self.travel += 0.5 * (abs(left) + abs(right))
        self.dead_reckoning = integrate(self.dead_reckoning, left, right, track)
        self.pose = integrate(self.pose, *self._calibrated(left, right), track)
        return self.pose

    def _calibrated(self, left: float, right: float) -> tuple[float, float]:
        """The travels (m) the estimate integrates: as counted."""
        return left, right

    def odometry(self) -> tuple[float, float]:
        return self.dead_reckoning[:2]

    def summary(self) -> dict:
        return {"encoder_errors": self.encoders.errors, "wheel_travel_m": self.travel}


class ScanMatching(Odometry):
    """Odometry corrected at every scan by point-to-line ICP against the estimator's own grid map
    (:mod:`.icp`, :mod:`.gridmap`), its errors calibrated from the corrections (:mod:`.calibration`).

    The prediction's covariance is the last accepted match's plus the odometry's error over the
    wheel travel since (``odometry_sigma``, ``odometry_yaw_sigma``) and a floor
    (``PREDICTION_FLOOR_XY``, ``PREDICTION_FLOOR_YAW``: the physics slips a little even where the
    wheels barely turn, as when the robot stops turning). A rejected match keeps the prediction;
    before a first match is accepted, a scan the map has no lines for joins it at the prediction
    (:meth:`_unmapped`)."""

    mode = "scan-matching"

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cfg: MatcherConfig = self.config.matcher
        self.scan_reach = self.cfg.reach
        self.map = GridMap(self.cfg.cell, self.cfg.line_residual)
        self.covariance = _FLOOR
        self._travel_at_fix = 0.0
        enc = self.config.encoder
        half = enc.scale_error / math.sqrt(2.0)  # sigma of a half difference and of a mean of two errors
        self.calibration = OdometryCalibration((half, math.hypot(half, enc.track_error)), half, self.encoders.track)
        self._rolled = [0.0, 0.0]  # (left, right) travel (m, as counted) since the last accepted match
        self._fix = self.pose  # the pose of the last accepted match
        self._keyframe = self.pose  # the pose of the last scan added to the map
        self.rejected: dict[str, int] = {}
        self.accepted = 0
        self.unmapped = 0  # scans rejected before a first match that joined the map (:meth:`_unmapped`)
        self.match_seconds: list[float] = []  # CPU time of each registration (s)
        self.correct_seconds: list[float] = []  # and of each whole correction, the map's update included

    def _calibrated(self, left: float, right: float) -> tuple[float, float]:
        """The travels (m) with the calibration learnt from the matches applied (none learnt
        unless ``calibrate``)."""
        self._rolled[0] += left
        self._rolled[1] += right
        return self.calibration.apply(left, right)

    def prediction_covariance(self) -> np.ndarray:
        """The covariance of the current prediction: the last fix's plus the odometry's error
        over the wheel travel since (m, rad)."""
        d = self.travel - self._travel_at_fix
        cfg = self.cfg
        grow = np.array([(cfg.odometry_sigma * d) ** 2] * 2 + [(cfg.odometry_yaw_sigma * d) ** 2])
        return self.covariance + np.diag(grow)

    def correct(self, scan: LaserScan) -> LaserScan:
        hit = scan.hit
        r, a = scan.ranges[hit], scan.angles[hit]
        points = np.column_stack([r * np.cos(a), r * np.sin(a)])
        if not len(self.map):
            self._add_to_map(points)
            return replace(scan, origin=self.pose)
        t0 = time.thread_time()
        predicted = self.prediction_covariance()
        match = register(points, self.pose, predicted, self.map, self.cfg)
        self.match_seconds.append(time.thread_time() - t0)
        if match.accepted:
            self.accepted += 1
            if self.cfg.calibrate:
                self._calibrate(match, predicted)
            self._rolled = [0.0, 0.0]
            self.pose = self._fix = match.pose
            self.covariance = match.covariance + _FLOOR
            self._travel_at_fix = self.travel
            self._add_keyframe(points)
        else:
            self.rejected[match.reason] = self.rejected.get(match.reason, 0) + 1
            if not self.accepted and self._unmapped(points):
                self.unmapped += 1
                self._add_keyframe(points)
        self.correct_seconds.append(time.thread_time() - t0)
        return replace(scan, origin=self.pose)

    def _unmapped(self, points: np.ndarray) -> bool:
        """Whether the map has no lines where the scan's robot-frame ``points`` fall at the
        current pose: fewer than ``min_matched`` of them (or less than ``min_overlap``) have a
        straight cell within ``max_distance``. Until a first match is accepted, such a scan joins
        the map at the prediction: where the walls are so far that one scan's returns are too
        sparse to make lines (across a large hall) the map would otherwise never grow."""
        cfg = self.cfg
        near = int((self.map.nearest(transform(points, self.pose), cfg.max_distance) >= 0).sum())
        return near < cfg.min_matched or near < cfg.min_overlap * len(points)

    def _add_keyframe(self, points: np.ndarray) -> None:
        """Add the scan to the map if the robot has moved ``keyframe_distance`` or turned
        ``keyframe_angle`` since the last scan that joined it."""
        last = self._keyframe
        if (math.dist(self.pose[:2], last[:2]) >= self.cfg.keyframe_distance
                or abs(wrap_angle(self.pose[2] - last[2])) >= self.cfg.keyframe_angle):
            self._add_to_map(points)

    def _add_to_map(self, points: np.ndarray) -> None:
        """Add a scan's robot-frame points at the current pose to the map."""
        self.map.add(transform(points, self.pose), self.pose)
        self._keyframe = self.pose

    def _calibrate(self, match, predicted: np.ndarray) -> None:
        """Learn the odometry's errors from the correction ``match`` makes to the prediction
        (of covariance ``predicted``); the distance only if the scan pinned the position along
        the predicted displacement ten times better than the prediction did."""
        self.calibration.update_heading(*self._rolled, wrap_angle(match.pose[2] - self.pose[2]))
        moved = np.subtract(self.pose[:2], self._fix[:2])
        length = math.hypot(*moved)
        if length < MIN_DISPLACEMENT:
            return
        u = moved / length
        seen = float(u @ match.information[:2, :2] @ u)
        if seen > 10.0 * float(u @ np.linalg.inv(predicted)[:2, :2] @ u):
            correction = float(np.subtract(match.pose[:2], self.pose[:2]) @ u)
            self.calibration.update_distance(length, correction, 1.0 / math.sqrt(seen) + PREDICTION_FLOOR_XY)

    def summary(self) -> dict:
        ms = 1000.0 * np.array(self.match_seconds)
        return {**super().summary(), "calibration": self.calibration.summary(), "matches": len(ms),
                "accepted": self.accepted, "rejected": dict(self.rejected), "unmapped": self.unmapped,
                "map_cells": len(self.map),
                "match_ms_p50": float(np.median(ms)) if len(ms) else math.nan,
                "match_ms_max": float(ms.max()) if len(ms) else math.nan}


#: The estimators that read the wheels, by mode.
WHEELED = {cls.mode: cls for cls in (Odometry, ScanMatching)}


def make_estimator(config: LocalizationConfig, scene, start: Pose, rng: np.random.Generator, *,
                   perturb: Callable[[Pose], Pose] | None = None,
                   wheel_faults: WheelFaults = WheelFaults()) -> PoseEstimator:
    """The estimator of ``config.mode`` for a robot in ``scene`` placed at ``start``: ``truth``
    reads the scene's pose through ``perturb``; the others read its wheel angles, their encoder
    errors and noise drawn from ``rng`` and the ``wheel_faults``."""
    if config.mode == "truth":
        return TruthPose(scene.pose, perturb)
    robot = scene.robot
    return WHEELED[config.mode](scene.wheel_angles, start, robot.wheel_radius, robot.wheel_separation, config, rng,
                                wheel_faults)
