"""The motion layer: drive one step along a commanded heading, going around obstacles like a bug.

A step is "drive ``length`` metres of path along world heading ``theta``". While the way ahead
is clear the driver turns toward ``theta`` (in place when the error is large) and drives,
braking so that it comes to rest where the step ends (the robot reads RSS there). When
an obstacle blocks the way it follows the obstacle's boundary (Lumelsky & Stepanov's bug
behaviour) on the side that turns least from ``theta``, and leaves the boundary as soon as the
heading is clear again and no longer points into the obstacle. Obstacles are the laser's
world-frame hit points; walls are static, so points from the latest scan stay valid while the
robot moves between scans.

Pure: (pose, obstacle points, dt) -> (v, omega). Units: m, s, rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .kinematics import wrap_angle
from .lanes import SIDE_MARGIN_M, lane_clearances

#: Obstacle points farther than this (m) from the robot when a scan arrives are ignored.
NEARBY_M = 2.0
#: How far (m) scans taken only for this layer need to reach: ``NEARBY_M`` plus a margin for the
#: laser's offset from the axle, its range noise and a pose estimate that moved between scan and use.
OBSTACLE_SCAN_RANGE_M = NEARBY_M + 0.5


@dataclass(frozen=True)
class MotionConfig:
    """Speed limits (m/s, rad/s), accelerations (m/s^2, rad/s^2) and avoidance distances (m,
    measured from the robot's centre)."""

    max_speed: float = 0.5
    max_turn_rate: float = 1.8
    max_accel: float = 1.0
    max_turn_accel: float = 6.0
    turn_in_place: float = 0.6
    heading_gain: float = 3.0
    robot_radius: float = 0.177
    side_margin: float = SIDE_MARGIN_M
    stop_distance: float = 0.30
    follow_distance: float = 0.36
    follow_gain: float = 2.5
    step_timeout: float = 20.0
    keep_following: float = 0.6

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"expected a positive number, got {value!r}", key=f"motion.{name}")
        if self.stop_distance <= self.robot_radius:
            raise InputError("expected stop_distance > robot_radius", key="motion.stop_distance")

    @property
    def half_width(self) -> float:
        """Half the width of the lane that must be free ahead of the robot (m)."""
        return self.robot_radius + self.side_margin


class StepDriver:
    """Turns (heading, step length) decisions into (v, omega) commands, one control tick at a time."""

    def __init__(self, config: MotionConfig = MotionConfig()):
        self.config = config
        self.heading = 0.0
        self.remaining = 0.0
        self.active = False
        self.following = 0  # 0: heading mode; +1: obstacle kept on the left; -1: on the right
        self.elapsed = 0.0
        self.v = 0.0
        self.omega = 0.0
        self._last = None
        self._points_from = None
        self._near = (np.empty(0), np.empty(0))

    def start(self, heading: float, length: float, pose: tuple[float, float, float],
              odometry: tuple[float, float] | None = None) -> None:
        """Begin a step of ``length`` (m) along world ``heading`` (rad) from ``pose``. A boundary
        being followed is kept while the new heading is within ``keep_following`` of the last
        one, as a bug keeps to the wall while its goal direction holds. ``odometry`` is the
        position (m) by which the step's driven length is measured (see :meth:`update`)."""
        if abs(wrap_angle(heading - self.heading)) > self.config.keep_following:
            self.following = 0
        self.heading = wrap_angle(heading)
        self.remaining = float(length)
        self.active = length > 0
        self.elapsed = 0.0
        self._last = tuple(odometry) if odometry is not None else pose[:2]

    def stop(self) -> None:
        self.active = False
        self.v = self.omega = 0.0

    def update(self, pose: tuple[float, float, float], points: np.ndarray, dt: float,
               odometry: tuple[float, float] | None = None) -> tuple[float, float]:
        """The command for the next ``dt`` seconds; marks the step done once its length is driven
        (or it timed out). ``points`` are obstacle points in the world frame (m). The driven
        length is the path of ``odometry`` (m; the robot's wheel odometry) when given, else of
        the pose's position: a pose estimate that jitters would otherwise add its noise to the
        path and end steps the robot never drove."""
        cfg = self.config
        x, y, yaw = pose
        ox, oy = odometry if odometry is not None else (x, y)
        if self._last is not None:
            self.remaining -= math.hypot(ox - self._last[0], oy - self._last[1])
        self._last = (ox, oy)
        self.elapsed += dt
        if self.active and (self.remaining <= 0 or self.elapsed > cfg.step_timeout):
            self.active = False
        if not self.active:
            return self._ramp(0.0, 0.0, dt)
        near_x, near_y = self._nearby(x, y, points)
        dx, dy = near_x - x, near_y - y  # offsets (m) of the nearby obstacle points from the robot
        # the lane clearances along the commanded heading and along the robot's own, at once
        clear_heading, clear_ahead = lane_clearances(dx, dy, (self.heading, yaw), cfg.half_width)
        desired = self._desired_heading(dx, dy, clear_heading)
        err = wrap_angle(desired - yaw)
        omega = max(-cfg.max_turn_rate, min(cfg.max_turn_rate, cfg.heading_gain * err))
        if abs(err) > cfg.turn_in_place:
            v = 0.0
        else:
            room = max(0.0, min(clear_ahead - cfg.robot_radius - 0.03, self.remaining))
            v = min(cfg.max_speed * math.cos(err), math.sqrt(2 * cfg.max_accel * room) + 0.02)
        return self._ramp(max(v, 0.0), omega, dt)

    def _nearby(self, x: float, y: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The x and y coordinates (m) of the obstacle points within ``NEARBY_M`` of where the
        robot (at ``x``, ``y``) was when they came (a new scan is a new array): nothing farther
        matters to a step, and the robot moves well under a metre between scans."""
        if points is not self._points_from:
            self._points_from = points
            d = points - np.array([x, y])
            near = points[np.einsum("ij,ij->i", d, d) < NEARBY_M ** 2]
            self._near = (near[:, 0].copy(), near[:, 1].copy())
        return self._near

    def _desired_heading(self, dx: np.ndarray, dy: np.ndarray, clear_heading: float) -> float:
        """The heading (rad) to drive now, given the nearby obstacle points as offsets ``dx``,
        ``dy`` (m) from the robot and the lane clearance along the commanded heading (m): the
        commanded one, or along the boundary being followed."""
        cfg = self.config
        if len(dx) == 0:
            self.following = 0
            return self.heading
        blocked = clear_heading < cfg.stop_distance
        dist = np.hypot(dx, dy)
        i = int(dist.argmin())
        normal = math.atan2(-dy[i], -dx[i])  # from the nearest obstacle point to the robot
        into_obstacle = math.cos(self.heading - normal) < -0.05
        if self.following and not blocked and not into_obstacle:
            self.following = 0
        if not self.following and blocked:
            # Follow along the boundary tangent closer to the commanded heading.
            ccw, cw = normal + math.pi / 2, normal - math.pi / 2
            self.following = 1 if abs(wrap_angle(ccw - self.heading)) <= abs(wrap_angle(cw - self.heading)) else -1
        if not self.following:
            return self.heading
        tangent = normal + self.following * math.pi / 2
        correction = cfg.follow_gain * (dist[i] - cfg.follow_distance)
        correction = max(-0.8, min(0.8, correction))
        return wrap_angle(tangent + self.following * correction)

    def _ramp(self, v: float, omega: float, dt: float) -> tuple[float, float]:
        cfg = self.config
        dv = cfg.max_accel * dt
        dw = cfg.max_turn_accel * dt
        self.v += max(-dv, min(dv, v - self.v))
        self.omega += max(-dw, min(dw, omega - self.omega))
        return self.v, self.omega
