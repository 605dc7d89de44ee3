"""Wheel encoders and dead reckoning: the pose the wheels' measured rotation tells.

:class:`Encoders` turns the wheel joints' angles (rad, as the simulator measures them) into
whole encoder counts and the counts into each wheel's travel (m) as the odometry believes it:
with the radius and track width it takes the robot to have, each off by the trial's drawn
error, and with the faults that act at the wheels (:class:`WheelFaults`). :func:`integrate`
is the differential-drive dead reckoning of one pair of travels. Slip in the physics (a wheel
that spins on a slippery floor, the scrub of turning in place) is not in the counts' model:
it shows up as drift by itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..motion.kinematics import wrap_angle
from .config import EncoderConfig


@dataclass(frozen=True)
class WheelFaults:
    """Faults of the wheels' measurement (all off by default).

    ``travel_noise`` (m per square-root metre): both wheels' travel gets one common random
    error, of variance ``travel_noise**2`` per metre the wheels roll (a bumpy floor, tyres that
    compress); ``heading_noise`` (rad per square-root metre): the wheels' travels get opposite
    random errors that turn the odometry's heading with variance ``heading_noise**2`` per metre
    rolled; ``left_scale``: the left encoder reads that fraction long (a worn tyre, a wrong
    gear ratio), a systematic drift on top of the drawn scale error."""

    travel_noise: float = 0.0
    heading_noise: float = 0.0
    left_scale: float = 0.0

    @property
    def noisy(self) -> bool:
        return bool(self.travel_noise or self.heading_noise)


class Encoders:
    """One trial's encoders. The radius errors (left, right) and the track-width error are drawn
    from ``rng`` (normal, sigmas of ``config``), then ``rng`` drives only the noise faults."""

    def __init__(self, config: EncoderConfig, wheel_radius: float, track: float, angles,
                 rng: np.random.Generator, faults: WheelFaults = WheelFaults()):
        self.config, self.faults, self.rng = config, faults, rng
        scale = 1.0 + rng.normal(0.0, config.scale_error, 2)
        self.track = track * (1.0 + float(rng.normal(0.0, config.track_error)))
        scale[0] *= 1.0 + faults.left_scale
        self.per_count = (2.0 * math.pi / config.ticks_per_rev) * wheel_radius * scale  # m of travel per count
        self.errors = {"left_scale": float(scale[0] - 1.0), "right_scale": float(scale[1] - 1.0),
                       "track": self.track / track - 1.0}
        self._per_rad = config.ticks_per_rev / (2.0 * math.pi)
        self._counts = self.counts(angles)

    def counts(self, angles) -> tuple[int, int]:
        """Encoder counts (whole ticks) of wheel angles (rad)."""
        return math.floor(angles[0] * self._per_rad), math.floor(angles[1] * self._per_rad)

    def read(self, angles) -> tuple[float, float]:
        """The (left, right) travel (m) the odometry makes of the counts since the last read."""
        counts = self.counts(angles)
        left = (counts[0] - self._counts[0]) * self.per_count[0]
        right = (counts[1] - self._counts[1]) * self.per_count[1]
        self._counts = counts
        f = self.faults
        if f.noisy:
            rolled = 0.5 * (abs(left) + abs(right))
            common, turn = self.rng.normal(0.0, 1.0, 2) * math.sqrt(rolled)
            common *= f.travel_noise
            turn *= f.heading_noise * self.track / 2.0
            left, right = left + common - turn, right + common + turn
        return left, right


def integrate(pose: tuple[float, float, float], left: float, right: float, track: float) -> tuple[float, float, float]:
    """The pose (x, y in m, yaw in rad) after the wheels travelled ``left`` and ``right`` (m) on
    a ``track`` (m) wide axle: the midpoint rule of the unicycle (exact on straight lines)."""
    x, y, yaw = pose
    ds = 0.5 * (left + right)
    dyaw = (right - left) / track
    mid = yaw + 0.5 * dyaw
    return x + ds * math.cos(mid), y + ds * math.sin(mid), wrap_angle(yaw + dyaw)
