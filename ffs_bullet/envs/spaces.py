"""The environment's spaces and the conversion of the trial loop's observations into them.

Units: m, rad, dBm. Every array is float32 unless named otherwise; counts are int64.

Observation (a ``Dict``):

- ``laser`` (beams,): the decision's scan, ranges (m) in [0, laser range], the laser range where
  a beam saw nothing; beam k points at ``-pi + k * 2 pi / beams`` rad from the robot's heading.
- ``rss_mean`` (1,): mean (dBm) of this decision's readings that did not drop out; 0 when none did.
- ``rss_count`` (1,) int64: how many readings that mean is over (0 to readings per position).
- ``trail`` (trail_rows, 4): the readings taken while driving the last step, one row per reading
  position in order: believed x, y (m), mean RSS (dBm, 0 when all dropped out), reading count;
  rows past ``trail_count`` are zeros.
- ``trail_count`` (1,) int64: rows of ``trail`` in use.
- ``pose`` (3,): the believed pose, x, y (m, world frame) and yaw (rad, in [-pi, pi]).
- ``driven`` (1,): the path the robot drove in the last step (m, by wheel odometry).

Options add world-aligned images centred on the believed position, uint8 (0 or 255),
channel-first (C, H, W), row 0 at the top (largest y), column 0 at the left (smallest x):

- ``ffs_layers`` (5, H, W): FFS's own map of the robot's scans (:mod:`.layers`): detected area
  S_k, candidate cells C, discarded cells D, line map L_k, compensation lines B_k.
- ``occupancy`` (2, H, W): the decision's scan alone: pixels the beams crossed, pixels they hit.

Action: ``Box([-pi, 0], [pi, max_step_length], float64)``, the world-frame heading (rad) to
drive along and the step length (m) to drive; 0 m stays put and senses again.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from ..radio import RadioConfig

FFS_LAYERS = ("detected", "candidate", "discarded", "lines", "compensation")
OCCUPANCY_LAYERS = ("free", "hit")


def trail_rows(settings) -> int:
    """Rows enough for every reading one step can take while driving: a step lasts at most the
    motion layer's timeout, and the antenna reads every ``1 / rss_hz`` s of it."""
    return max(1, math.ceil(settings.motion.step_timeout * settings.rss_hz) + 2)


def action_space(max_step_length: float) -> spaces.Box:
    return spaces.Box(low=np.array([-math.pi, 0.0]), high=np.array([math.pi, max_step_length]), dtype=np.float64)


def observation_space(settings, maps: dict[str, int]) -> spaces.Dict:
    """The observation space for trial ``settings``; ``maps`` names the optional images and their
    side in pixels (``{"ffs_layers": 64}``)."""
    beams, reach = settings.lidar.beams, settings.lidar.max_range
    n = (settings.radio or RadioConfig()).readings_per_position
    rows = trail_rows(settings)
    inf = np.float32(np.inf)
    trail_low = np.tile(np.array([-inf, -inf, -inf, 0], np.float32), (rows, 1))
    trail_high = np.tile(np.array([inf, inf, inf, n], np.float32), (rows, 1))
    space = {
        "laser": spaces.Box(0.0, reach, (beams,), np.float32),
        "rss_mean": spaces.Box(-inf, inf, (1,), np.float32),
        "rss_count": spaces.Box(0, n, (1,), np.int64),
        "trail": spaces.Box(trail_low, trail_high, dtype=np.float32),
        "trail_count": spaces.Box(0, rows, (1,), np.int64),
        "pose": spaces.Box(np.array([-inf, -inf, -math.pi], np.float32), np.array([inf, inf, math.pi], np.float32),
                           dtype=np.float32),
        "driven": spaces.Box(0.0, inf, (1,), np.float32),
    }
    channels = {"ffs_layers": len(FFS_LAYERS), "occupancy": len(OCCUPANCY_LAYERS)}
    for name, pixels in maps.items():
        space[name] = spaces.Box(0, 255, (channels[name], pixels, pixels), np.uint8)
    return spaces.Dict(space)


def readings_summary(readings: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean (dBm, 0 where none) and count of the finite readings of each row of ``readings``."""
    readings = np.asarray(readings, dtype=float).reshape(len(readings), -1)
    finite = np.isfinite(readings)
    count = finite.sum(axis=1)
    total = np.where(finite, readings, 0.0).sum(axis=1)
    return np.divide(total, count, out=np.zeros(len(readings)), where=count > 0), count


def observation_dict(obs, driven: float, rows: int) -> dict[str, np.ndarray]:
    """The base observation (module docstring) of a loop observation ``obs`` after a step that
    drove ``driven`` m; ``rows`` is the trail's fixed size (the latest rows are kept)."""
    mean, count = readings_summary(np.asarray(obs.rss, dtype=float).reshape(1, -1))
    trail = np.zeros((rows, 4), np.float32)
    k = len(obs.trail_positions)
    if k:
        t_mean, t_count = readings_summary(obs.trail_rss)
        body = np.column_stack([obs.trail_positions, t_mean, t_count])[-rows:]
        trail[:len(body)] = body
    x, y, yaw = obs.pose
    return {
        "laser": obs.scan.ranges.astype(np.float32),
        "rss_mean": np.array([mean[0]], np.float32),
        "rss_count": np.array([count[0]], np.int64),
        "trail": trail,
        "trail_count": np.array([min(k, rows)], np.int64),
        "pose": np.array([x, y, math.remainder(yaw, 2 * math.pi)], np.float32),
        "driven": np.array([max(driven, 0.0)], np.float32),
    }
