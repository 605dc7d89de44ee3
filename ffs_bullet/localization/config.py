"""Settings of the robot's pose estimate: where it comes from, the encoders and the scan matcher.

Lengths in m, angles in rad; errors of the encoder model are fractions (0.01 = 1 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import check_number, did_you_mean
from ..errors import InputError

#: Where the pose a trial's controllers and motion layer use comes from.
MODES = ("truth", "odometry", "scan-matching")
#: The default of every trial: the simulator's pose. Scan matching is one flag away and meets
#: most of its targets, but not all (docs/localization.md), so it is not yet the default.
DEFAULT_MODE = "truth"


def _check(obj, limits: dict, prefix: str) -> None:
    """Each numeric field named in ``limits`` (name -> low, high, integer) within its limits."""
    for name, (low, high, integer) in limits.items():
        check_number(getattr(obj, name), None, f"{prefix}.{name}", low=low, high=high, integer=integer)


@dataclass(frozen=True)
class EncoderConfig:
    """The wheel encoders and what the odometry believes about the wheels.

    Each trial draws, from its localization stream, each wheel's radius error (normal, sigma
    ``scale_error``: the odometry takes the wheel to be that much larger than it is) and the
    track-width error (normal, sigma ``track_error``). The encoders count ``ticks_per_rev`` a
    wheel revolution."""

    ticks_per_rev: int = 2048
    scale_error: float = 0.01
    track_error: float = 0.005

    def __post_init__(self):
        _check(self, {"ticks_per_rev": (1, 10**7, True), "scale_error": (0.0, 0.2, False),
                      "track_error": (0.0, 0.2, False)}, "localization.encoder")


@dataclass(frozen=True)
class MatcherConfig:
    """Point-to-line scan matching against the robot's own grid map (:mod:`.icp`, :mod:`.gridmap`).

    Map: cells of ``cell`` m hold the moments of the laser points that fell in them; a cell's
    line is the total-least-squares fit of its 3 x 3 neighbourhood, used where that fit's RMS
    residual is at most ``line_residual`` (m). An accepted scan joins the map when the robot is
    ``keyframe_distance`` (m) or farther from where the last scan that joined was taken, or has
    turned by ``keyframe_angle`` (rad) since (a turn puts the beams on new spots of the walls;
    a scan from where the last one was taken adds only its matching error again). Matching:
    points pair with the line of the nearest cell within
    ``max_distance`` (m); up to ``rounds`` rounds of Gauss-Newton steps on their distances,
    the first on the pairs within ``max_distance``, the others within ``min_distance`` (m), with
    a Huber weight beyond ``huber`` (m) and the odometry's prediction as a prior, whose error
    grows by ``odometry_sigma`` (fraction of the wheel travel) in position and
    ``odometry_yaw_sigma`` (rad per m of wheel travel) in heading. Rejection: a match is refused
    (the prediction is kept and the scan stays out of the map) when fewer than ``min_matched``
    points or less than ``min_overlap`` of the scan's hits lie within ``min_distance`` of a
    line, when their RMS distance exceeds ``max_rms`` (m), or when the correction is beyond
    ``gate`` (squared Mahalanobis distance) under the prediction's covariance plus
    ``gate_floor_xy`` (m) and ``gate_floor_yaw`` (rad). ``reach`` (m) is how far the scans used
    for matching are cast. ``calibrate`` learns the odometry's systematic errors from the
    accepted matches (:mod:`.calibration`)."""

    cell: float = 0.05
    line_residual: float = 0.015
    rounds: int = 12
    max_distance: float = 0.3
    min_distance: float = 0.1
    huber: float = 0.02
    odometry_sigma: float = 0.02
    odometry_yaw_sigma: float = 0.25
    min_matched: int = 30
    min_overlap: float = 0.15
    max_rms: float = 0.03
    gate: float = 16.0
    gate_floor_xy: float = 0.05
    gate_floor_yaw: float = math.radians(2.0)
    reach: float = 10.0
    keyframe_distance: float = 0.05
    keyframe_angle: float = math.radians(0.5)
    calibrate: bool = True

    def __post_init__(self):
        _check(self, {
            "cell": (0.005, 1.0, False), "line_residual": (1e-4, 1.0, False), "rounds": (1, 100, True),
            "max_distance": (0.01, 5.0, False), "min_distance": (0.005, 5.0, False), "huber": (1e-4, 1.0, False),
            "odometry_sigma": (0.0, 1.0, False), "odometry_yaw_sigma": (0.0, 10.0, False),
            "min_matched": (3, 100_000, True), "min_overlap": (0.0, 1.0, False), "max_rms": (1e-4, 1.0, False),
            "gate": (0.1, 1e6, False), "gate_floor_xy": (0.0, 10.0, False), "gate_floor_yaw": (0.0, math.pi, False),
            "reach": (0.5, 100.0, False), "keyframe_distance": (0.0, 10.0, False),
            "keyframe_angle": (0.0, math.pi, False)}, "localization.matcher")
        if not isinstance(self.calibrate, bool):
            raise InputError(f"expected true or false, got {self.calibrate!r}", key="localization.matcher.calibrate")
        if self.min_distance > self.max_distance:
            raise InputError(f"expected min_distance <= max_distance ({self.max_distance:g}), got "
                             f"{self.min_distance:g}", key="localization.matcher.min_distance")


@dataclass(frozen=True)
class LocalizationConfig:
    """Where the believed pose comes from (``mode``, one of :data:`MODES`), with the encoder
    model of ``odometry`` and ``scan-matching`` and the matcher of ``scan-matching``."""

    mode: str = DEFAULT_MODE
    encoder: EncoderConfig = EncoderConfig()
    matcher: MatcherConfig = MatcherConfig()

    def __post_init__(self):
        check_mode(self.mode)


def check_mode(mode, key: str = "localization") -> str:
    """``mode`` if it is one of :data:`MODES`, else an :class:`InputError` with a hint."""
    if mode not in MODES:
        raise InputError(f"unknown localization '{mode}'{did_you_mean(str(mode), MODES)}; expected one of "
                         f"{', '.join(MODES)}", key=key)
    return mode
