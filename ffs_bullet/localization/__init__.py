"""The robot's pose estimate: the simulator's pose, wheel odometry, or odometry corrected by
scan matching against the robot's own map. Never reads the true pose for an estimate."""

from .config import DEFAULT_MODE, MODES, EncoderConfig, LocalizationConfig, MatcherConfig, check_mode
from .encoders import WheelFaults
from .estimators import PoseEstimator, make_estimator

__all__ = ["DEFAULT_MODE", "MODES", "EncoderConfig", "LocalizationConfig", "MatcherConfig", "PoseEstimator",
           "WheelFaults", "check_mode", "make_estimator"]
