import math

import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.localization import EncoderConfig, LocalizationConfig, MatcherConfig
from ffs_bullet.localization.encoders import Encoders, WheelFaults, integrate

R, B = 0.035, 0.23
EXACT = EncoderConfig(ticks_per_rev=2048, scale_error=0.0, track_error=0.0)


def test_counts_are_whole_ticks_of_the_wheel_angle():
    enc = Encoders(EXACT, R, B, (0.0, 0.0), np.random.default_rng(0))
    tick = 2 * math.pi / 2048
    assert enc.counts((0.5 * tick, -0.5 * tick)) == (0, -1)
    assert enc.counts((10.2 * tick, 2048 * tick)) == (10, 2048)


def test_one_revolution_reads_one_circumference_and_a_fraction_of_a_tick_reads_nothing():
    enc = Encoders(EXACT, R, B, (0.0, 0.0), np.random.default_rng(0))
    left, right = enc.read((2 * math.pi + 1e-9, -math.pi + 1e-9))
    assert left == pytest.approx(2 * math.pi * R, abs=1e-12)
    assert right == pytest.approx(-math.pi * R, abs=1e-12)
    assert enc.read((2 * math.pi + 0.4 * 2 * math.pi / 2048, -math.pi)) == (0.0, 0.0)


def test_the_trials_errors_are_drawn_from_its_stream():
    cfg = EncoderConfig(scale_error=0.01, track_error=0.005)
    enc = Encoders(cfg, R, B, (0.0, 0.0), np.random.default_rng(7))
    ref = np.random.default_rng(7)
    scale = 1 + ref.normal(0.0, 0.01, 2)
    track = B * (1 + ref.normal(0.0, 0.005))
    assert enc.track == pytest.approx(track, rel=1e-15)
    left, right = enc.read((2 * math.pi + 1e-9, 2 * math.pi + 1e-9))
    assert left == pytest.approx(2 * math.pi * R * scale[0], rel=1e-12)
    assert right == pytest.approx(2 * math.pi * R * scale[1], rel=1e-12)


def test_pose_drift_makes_the_left_encoder_read_long():
    enc = Encoders(EXACT, R, B, (0.0, 0.0), np.random.default_rng(0), WheelFaults(left_scale=0.02))
    left, right = enc.read((2 * math.pi + 1e-9, 2 * math.pi + 1e-9))
    assert left / right == pytest.approx(1.02, rel=1e-12)


def test_wheel_noise_grows_with_the_square_root_of_the_distance_rolled():
    faults = WheelFaults(travel_noise=0.05, heading_noise=0.02)
    rng = np.random.default_rng(3)
    finals = []
    for _ in range(400):
        enc = Encoders(EXACT, R, B, (0.0, 0.0), rng, faults)
        pose = (0.0, 0.0, 0.0)
        for k in range(1, 101):  # 100 reads of 1 cm each: 1 m straight
            angle = k * 0.01 / R
            pose = integrate(pose, *enc.read((angle, angle)), enc.track)
        finals.append(pose)
    x, _, yaw = np.array(finals).T
    assert np.std(x - 1.0) == pytest.approx(0.05, rel=0.15)  # sigma 5 cm per square-root metre
    assert np.std(yaw) == pytest.approx(0.02, rel=0.15)


def test_integrate_drives_straight_turns_in_place_and_follows_a_circle():
    assert integrate((1.0, 2.0, math.pi / 2), 0.5, 0.5, B) == pytest.approx((1.0, 2.5, math.pi / 2))
    x, y, yaw = integrate((1.0, 2.0, 0.0), -0.1, 0.1, B)
    assert (x, y) == (1.0, 2.0) and yaw == pytest.approx(0.2 / B)
    pose, radius, n = (0.0, 0.0, 0.0), 1.0, 2000
    for _ in range(n):  # a quarter circle of radius 1 m to the left, in small steps
        pose = integrate(pose, (radius - B / 2) * math.pi / 2 / n, (radius + B / 2) * math.pi / 2 / n, B)
    assert pose == pytest.approx((radius, radius, math.pi / 2), abs=1e-6)


@pytest.mark.parametrize("make,key", [
    (lambda: EncoderConfig(ticks_per_rev=0), "localization.encoder.ticks_per_rev"),
    (lambda: EncoderConfig(scale_error=-0.01), "localization.encoder.scale_error"),
    (lambda: MatcherConfig(min_distance=0.5, max_distance=0.2), "localization.matcher.min_distance"),
    (lambda: LocalizationConfig(mode="scanmatching"), "localization"),
])
def test_settings_are_validated(make, key):
    with pytest.raises(InputError, match=key):
        make()


def test_an_unknown_mode_gets_a_hint():
    with pytest.raises(InputError, match="did you mean 'scan-matching'"):
        LocalizationConfig(mode="scan_matching")


def test_the_pose_faults_become_wheel_faults():
    from ffs_bullet.experiments.faults import FaultSpec

    wheel = FaultSpec(pose_noise=0.05, pose_yaw_noise=0.02, pose_drift=0.01).wheel_faults(cruise_speed=0.5)
    assert wheel == WheelFaults(travel_noise=0.05, heading_noise=0.02, left_scale=0.02)
    assert not FaultSpec(wheel_slip=0.3).wheel_faults(0.5).noisy
