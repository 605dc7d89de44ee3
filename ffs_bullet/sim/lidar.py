"""The 2D laser: one ``rayTestBatch`` per scan from the robot's laser link."""

from __future__ import annotations

import math
from dataclasses import dataclass
from operator import itemgetter

import numpy as np

from ..errors import InputError
from ..observation import LaserScan
from .scene import LASER_GROUP

_BODY, _FRACTION = itemgetter(0), itemgetter(2)  # fields of a rayTestBatch result


@dataclass(frozen=True)
class LidarConfig:
    """Beams spread evenly over ``fov`` (rad), ``max_range`` (m), Gaussian range noise (m)."""

    beams: int = 360
    fov: float = 2 * math.pi
    max_range: float = 10.0
    noise_sigma: float = 0.01

    def __post_init__(self):
        if not isinstance(self.beams, int) or not 1 <= self.beams <= 16384:
            raise InputError(f"expected an integer from 1 to 16384, got {self.beams!r}", key="lidar.beams")
        if not 0 < self.fov <= 2 * math.pi:
            raise InputError(f"expected a field of view in (0, 2 pi] rad, got {self.fov!r}", key="lidar.fov")
        if not 0 < self.max_range <= 100:
            raise InputError(f"expected a range in (0, 100] m, got {self.max_range!r}", key="lidar.max_range")
        if not 0 <= self.noise_sigma <= 1:
            raise InputError(f"expected a noise sigma in [0, 1] m, got {self.noise_sigma!r}", key="lidar.noise_sigma")

    def angles(self) -> np.ndarray:
        """Beam angles in the sensor frame (rad): 1 degree apart for the default 360 beams."""
        full = math.isclose(self.fov, 2 * math.pi)
        step = self.fov / (self.beams if full else max(self.beams - 1, 1))
        return -self.fov / 2 * (not full) + step * np.arange(self.beams) - (math.pi if full else 0.0)


class Lidar:
    """Casts the scan's rays in a scene's client; the scene owns the physics, this owns the rays."""

    def __init__(self, scene, config: LidarConfig = LidarConfig()):
        self.scene = scene
        self.config = config
        self._angles = config.angles()
        self._cos = np.cos(self._angles)
        self._sin = np.sin(self._angles)
        self._ray_from = np.zeros((config.beams, 3))
        self._ray_to = np.zeros((config.beams, 3))
        self._ray_test = scene.client.rayTestBatch

    def scan(self, rng: np.random.Generator, believed_pose: tuple[float, float, float] | None = None,
             max_range: float | None = None, near: float | None = None) -> LaserScan:
        """Cast all beams from the laser link; ranges get N(0, sigma^2) noise from ``rng``.

        ``max_range`` (m, at most the configured range) shortens the rays for a caller that
        looks no farther (the motion layer between decisions): a ray's cost grows with its
        length, and the noise draws are the same. With ``near`` (m) shorter than the reach, each
        ray is cast in two legs, to ``near`` and, if it met nothing there, on from ``near`` to
        the reach: the returns within ``near`` are then those of a scan of reach ``near`` bit for
        bit, however far the scan goes (one ray cast to another length would differ in the last
        bits of its hit fraction). Returns beyond ``near`` are those of a full scan."""
        cfg = self.config
        reach = cfg.max_range if max_range is None else min(max_range, cfg.max_range)
        x, y, z = self.scene.link_position(self.scene.laser_link)
        _, _, yaw = self.scene.pose()
        c, s = math.cos(yaw), math.sin(yaw)
        dx = c * self._cos - s * self._sin
        dy = s * self._cos + c * self._sin
        first = reach if near is None or near >= reach else near
        hit, ranges = self._cast((x, y, z), dx, dy, 0.0, first)
        if first < reach and not hit.all():
            far = ~hit
            far_hit, far_ranges = self._cast((x, y, z), dx[far], dy[far], first, reach)
            hit[far], ranges[far] = far_hit, far_ranges
        if cfg.noise_sigma > 0:
            noisy = ranges + rng.normal(0.0, cfg.noise_sigma, cfg.beams)
            ranges = np.where(hit, np.minimum(np.maximum(noisy, 0.0), reach), ranges)
        bx, by, byaw = believed_pose if believed_pose is not None else (x, y, yaw)
        return LaserScan(origin=(bx, by, byaw), angles=self._angles, ranges=ranges, hit=hit,
                         max_range=reach, time=self.scene.time)

    def _cast(self, origin, dx: np.ndarray, dy: np.ndarray, start: float, end: float):
        """Whether each ray from ``start`` to ``end`` (m along (dx, dy) from ``origin``) met a
        surface, and its range from ``origin`` (m; ``end`` where it met nothing)."""
        x, y, z = origin
        n = len(dx)
        ray_from, ray_to = self._ray_from[:n], self._ray_to[:n]
        ray_from[:, 0], ray_from[:, 1], ray_from[:, 2] = x + start * dx, y + start * dy, z
        ray_to[:, 0], ray_to[:, 1], ray_to[:, 2] = x + end * dx, y + end * dy, z
        results = self._ray_test(ray_from, ray_to, numThreads=1, collisionFilterMask=LASER_GROUP)
        hit = np.fromiter(map(_BODY, results), dtype=np.int64, count=n) >= 0
        fraction = np.fromiter(map(_FRACTION, results), dtype=float, count=n)
        return hit, np.where(hit, start + fraction * (end - start), end)
