import math

import numpy as np
import pytest

from ffs_bullet.sim.lidar import Lidar, LidarConfig
from ffs_bullet.sim.scene import LASER_GROUP, Scene


def analytic_corridor_ranges(x, y, yaw, angles, max_range):
    """Ranges from (x, y) in corridor.yaml: wall faces at x = 0.075, 29.925 and y = 0.075, 1.925."""
    a = angles + yaw
    c, s = np.cos(a), np.sin(a)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (29.925 - x) / c, np.where(c < 0, (0.075 - x) / c, np.inf))
        ty = np.where(s > 0, (1.925 - y) / s, np.where(s < 0, (0.075 - y) / s, np.inf))
    return np.minimum(np.minimum(tx, ty), max_range)


@pytest.mark.parametrize("pose", [(3.0, 1.0, 0.0), (12.3, 0.6, 0.7), (27.5, 1.4, -2.0)])
def test_ranges_match_analytic_distances_in_the_corridor(corridor, pose):
    sigma = 0.01
    with Scene(corridor, pose) as scene:
        lidar = Lidar(scene, LidarConfig(noise_sigma=sigma))
        x, y, yaw = scene.pose()
        lx, ly, _ = scene.link_position(scene.laser_link)
        scan = lidar.scan(np.random.default_rng(1))
    assert len(scan.ranges) == 360
    assert np.diff(scan.angles) == pytest.approx(np.full(359, math.radians(1.0)))
    expected = analytic_corridor_ranges(lx, ly, yaw, scan.angles, 10.0)
    err = scan.ranges[scan.hit] - expected[scan.hit]
    assert np.abs(err).max() < 5 * sigma
    assert abs(err.mean()) < 0.005
    assert not scan.hit[expected >= 10.0 - 1e-6].any()  # beyond range: no return, range reported as max
    assert (scan.ranges[~scan.hit] == 10.0).all()
    # world-frame points lie on the walls
    pts = scan.hit_points()
    on_wall = np.minimum.reduce([abs(pts[:, 0] - 0.075), abs(pts[:, 0] - 29.925), abs(pts[:, 1] - 0.075),
                                 abs(pts[:, 1] - 1.925)])
    assert on_wall.max() < 0.1


def test_noise_comes_from_the_generator(corridor):
    with Scene(corridor, (5.0, 1.0, 0.0)) as scene:
        lidar = Lidar(scene)
        a = lidar.scan(np.random.default_rng(7)).ranges
        b = lidar.scan(np.random.default_rng(7)).ranges
        c = lidar.scan(np.random.default_rng(8)).ranges
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_noiseless_ranges_are_exact_against_the_wall_mesh(corridor):
    with Scene(corridor, (12.3, 0.6, 0.7)) as scene:
        scan = Lidar(scene, LidarConfig(noise_sigma=0.0)).scan(np.random.default_rng(0))
        lx, ly, _ = scene.link_position(scene.laser_link)
        yaw = scene.pose()[2]
    expected = analytic_corridor_ranges(lx, ly, yaw, scan.angles, 10.0)
    assert np.abs(scan.ranges[scan.hit] - expected[scan.hit]).max() < 1e-9  # box shapes were off by ~1 mm


def test_a_shorter_scan_returns_what_a_full_scan_returns_within_its_reach(steinman6):
    start = steinman6.reachable().representative_point()
    with Scene(steinman6, (start.x, start.y, 0.4)) as scene:
        lidar = Lidar(scene)
        full = lidar.scan(np.random.default_rng(5))
        short = lidar.scan(np.random.default_rng(5), max_range=2.5)
    assert short.max_range == 2.5 and full.hit.sum() > short.hit.sum() > 0
    near = full.hit & (full.ranges < 2.45)
    assert np.array_equal(short.hit & (short.ranges < 2.45), near)
    assert np.allclose(short.ranges[near], full.ranges[near], atol=1e-9)
    assert (short.ranges[~short.hit] == 2.5).all()


def test_the_laser_sees_walls_and_added_obstacles_but_not_the_floor_or_the_robot(corridor):
    with Scene(corridor, (5.0, 1.0, 0.0)) as scene:
        lidar = Lidar(scene, LidarConfig(noise_sigma=0.0))
        before = lidar.scan(np.random.default_rng(0))
        lx = scene.link_position(scene.laser_link)[0]
        scene.add_box((lx + 2.0, 1.0), (0.1, 0.1))
        after = lidar.scan(np.random.default_rng(0))
        ahead = np.argmin(np.abs(after.angles))
        assert after.ranges[ahead] == pytest.approx(1.9, abs=1e-6)  # the box's near face
        assert not before.hit[ahead] and before.ranges[ahead] == 10.0  # the far wall is 25 m away
        # rays that pass through the robot's own links and down to the floor return nothing of theirs
        c = scene.client
        x, y, z = scene.link_position(scene.laser_link)
        own = c.rayTestBatch([[x, y, z]] * 2, [[x, y, 0.0], [x, y, -0.5]], collisionFilterMask=LASER_GROUP)
        assert all(hit[0] == -1 for hit in own)
        unfiltered = c.rayTestBatch([[x, y, z]], [[x, y, -0.5]])
        assert unfiltered[0][0] in (scene.robot_id, scene.floor_id)


def test_a_scan_in_two_legs_keeps_the_near_returns_of_a_short_scan_bit_for_bit(steinman6):
    start = steinman6.reachable().representative_point()
    with Scene(steinman6, (start.x, start.y, 0.4)) as scene:
        lidar = Lidar(scene)
        short = lidar.scan(np.random.default_rng(5), max_range=2.5)
        legs = lidar.scan(np.random.default_rng(5), near=2.5)
        full = lidar.scan(np.random.default_rng(5))
    assert legs.max_range == 10.0 and legs.hit.sum() > short.hit.sum() > 0
    inner = short.hit & (short.ranges < 2.45)  # clear of the short scan's clip at its reach
    assert np.array_equal(legs.ranges[inner], short.ranges[inner])  # exactly, not within a tolerance
    assert np.array_equal(legs.hit, full.hit)
    assert np.allclose(legs.ranges, full.ranges, rtol=0.0, atol=1e-9)
    far = legs.hit & ~short.hit
    assert far.any() and (legs.ranges[far] > 2.4).all()
