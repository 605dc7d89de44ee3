import math

import numpy as np
import pytest

from ffs_bullet.motion.driver import MotionConfig, StepDriver
from ffs_bullet.motion.lanes import lane_clearance
from ffs_bullet.motion.kinematics import integrate_pose


def test_lane_clearance_hand_values():
    pts = np.array([[2.0, 0.1], [1.0, 0.5], [3.0, -0.2], [-1.0, 0.0]])
    # lane of half-width 0.3 along +x: points (2, 0.1) and (3, -0.2) are in it; nearest ahead is 2 m.
    assert lane_clearance(np.zeros(2), 0.0, pts, 0.3) == pytest.approx(2.0)
    # along +y the point (1, 0.5) is 1 m to the side: nothing in the lane.
    assert lane_clearance(np.zeros(2), math.pi / 2, pts, 0.3) == math.inf
    assert lane_clearance(np.zeros(2), 0.0, np.empty((0, 2)), 0.3) == math.inf


def drive(driver, pose, points, steps=400, dt=0.05):
    """Integrate the driver's commands; every tick brings a fresh scan of ``points``."""
    poses = [pose]
    for _ in range(steps):
        v, w = driver.update(pose, points.copy(), dt)
        pose = integrate_pose(pose, v, w, dt)
        poses.append(pose)
        if not driver.active and abs(driver.v) < 1e-9:
            break
    return np.array(poses)


def test_step_in_free_space_drives_its_length_along_the_heading():
    d = StepDriver()
    d.start(math.pi / 4, 0.488, (0.0, 0.0, math.pi / 4))
    path = drive(d, (0.0, 0.0, math.pi / 4), np.empty((0, 2)))
    travelled = np.hypot(*np.diff(path[:, :2], axis=0).T).sum()
    assert 0.488 <= travelled < 0.488 + 0.1  # stops after its length (plus braking)
    end = path[-1]
    assert math.atan2(end[1], end[0]) == pytest.approx(math.pi / 4, abs=1e-6)


def test_turns_in_place_when_heading_error_is_large():
    d = StepDriver()
    d.start(math.pi, 0.5, (0.0, 0.0, 0.0))
    path = drive(d, (0.0, 0.0, 0.0), np.empty((0, 2)), steps=10)
    assert np.hypot(path[:, 0], path[:, 1]).max() < 1e-9  # still on the spot while the error is large


def test_bug_follows_a_wall_instead_of_hitting_it():
    cfg = MotionConfig()
    wall = np.column_stack([np.full(200, 1.0), np.linspace(-5, 5, 200)])  # a wall at x = 1
    d = StepDriver(cfg)
    pose = (0.0, 0.0, 0.0)
    d.start(0.1, 3.0, pose)  # into the wall, slightly to the left
    path = drive(d, pose, wall, steps=600)
    assert path[:, 0].max() < 1.0 - cfg.robot_radius  # never touched
    assert path[-1, 1] > 1.5  # slid along the wall on the side closer to the heading


def test_only_points_near_the_robot_when_a_scan_arrives_count():
    d = StepDriver()
    far = np.array([[0.6, 0.0], [5.0, 0.0]])
    d.start(0.0, 0.4, (0.0, 0.0, 0.0))
    d.update((0.0, 0.0, 0.0), far, 0.05)
    assert [a.tolist() for a in d._near] == [[0.6], [0.0]]  # x and y of the near points


def test_a_jittering_pose_estimate_does_not_end_a_step_that_odometry_says_was_not_driven():
    rng = np.random.default_rng(0)
    driver = StepDriver()
    driver.start(0.0, 0.488, (0.0, 0.0, 0.0), odometry=(0.0, 0.0))
    for _ in range(40):  # 2 s: the believed position jumps by ~5 cm a tick, the wheels have not moved
        noisy = (*rng.normal(0.0, 0.05, 2), 0.0)
        driver.update(noisy, np.empty((0, 2)), 0.05, odometry=(0.0, 0.0))
    assert driver.active and driver.remaining == pytest.approx(0.488)
    # measured by the jittering pose instead, the same 2 s would have "driven" the step
    blind = StepDriver()
    blind.start(0.0, 0.488, (0.0, 0.0, 0.0))
    for _ in range(40):
        blind.update((*rng.normal(0.0, 0.05, 2), 0.0), np.empty((0, 2)), 0.05)
    assert not blind.active
    # and the odometry's own path ends the step where it should
    for k in range(1, 40):
        driver.update((0.0, 0.0, 0.0), np.empty((0, 2)), 0.05, odometry=(0.02 * k, 0.0))
        if not driver.active:
            break
    assert 0.488 <= 0.02 * k < 0.488 + 0.02
