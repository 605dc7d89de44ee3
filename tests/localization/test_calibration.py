import numpy as np
import pytest

from ffs_bullet.localization.calibration import OdometryCalibration

B = 0.23


def test_the_heading_errors_of_driving_straight_and_turning_are_learnt():
    alpha, beta = 0.012, -0.006  # what the odometry misses, per the module's model
    cal = OdometryCalibration((0.01, 0.01), 0.01, B)
    rng = np.random.default_rng(0)
    for k in range(200):
        if k % 3:  # drive straight 25 cm, or turn in place by 0.9 rad
            left = right = 0.25
        else:
            left, right = -0.9 * B / 2, 0.9 * B / 2
        applied = cal.apply(left, right)
        predicted = (applied[1] - applied[0]) / B
        true = (right - left) / B + (alpha * (right + left) + beta * (right - left)) / B
        cal.update_heading(left, right, true - predicted + rng.normal(0.0, 0.0005))
    assert cal.heading == pytest.approx([alpha, beta], abs=5e-4)


def test_applying_it_turns_the_heading_and_keeps_the_mean_travel():
    cal = OdometryCalibration((0.01, 0.01), 0.01, B)
    cal.heading = np.array([0.01, 0.02])
    left, right = cal.apply(0.3, 0.1)
    assert left + right == pytest.approx(0.4)
    assert (right - left) - (0.1 - 0.3) == pytest.approx(0.01 * 0.4 + 0.02 * -0.2)


def test_a_slip_far_beyond_the_estimate_is_ignored():
    cal = OdometryCalibration((0.01, 0.01), 0.01, B)
    cal.update_heading(0.25, 0.25, 0.3)  # 17 degrees after 25 cm: a slip, not a scale error
    assert cal.updates == {"heading": 0, "distance": 0, "outliers": 1} and not cal.heading.any()
