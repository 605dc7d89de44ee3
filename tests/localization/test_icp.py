import math

import numpy as np

from ffs_bullet.localization import MatcherConfig
from ffs_bullet.localization.gridmap import GridMap
from ffs_bullet.localization.icp import register

from localization.rooms import CORRIDOR, ROOM, scan_points, world_points

CFG = MatcherConfig()


def room_map(faces=ROOM, poses=((1.5, 2.0, 0.0), (3.0, 3.0, 1.0), (5.0, 2.5, -2.0))):
    grid = GridMap(CFG.cell, CFG.line_residual)
    for k, pose in enumerate(poses):
        grid.add(world_points(faces, pose, sigma=0.01, seed=k), pose)
    return grid


def loose(xy=0.1, yaw=0.05):
    return np.diag([xy ** 2, xy ** 2, yaw ** 2])


def test_a_scan_is_registered_from_an_offset_prediction():
    grid = room_map()
    true = (2.5, 2.2, 0.4)
    points = scan_points(ROOM, true, sigma=0.01, seed=9)
    match = register(points, (true[0] + 0.06, true[1] - 0.04, true[2] + math.radians(2.0)), loose(), grid, CFG)
    assert match.accepted, match.reason
    assert math.dist(match.pose[:2], true[:2]) < 0.005
    assert abs(match.pose[2] - true[2]) < math.radians(0.1)
    assert match.rms < 0.02 and match.matched > 0.8 * len(points)


def test_along_a_featureless_corridor_the_prediction_holds_and_across_it_the_scan_corrects():
    grid = GridMap(CFG.cell, CFG.line_residual)
    for k, x in enumerate((17.0, 20.0, 23.0)):
        grid.add(world_points(CORRIDOR, (x, 1.0, 0.0), sigma=0.01, seed=k), (x, 1.0))
    true = (20.0, 1.0, 0.0)
    points = scan_points(CORRIDOR, true, sigma=0.01, seed=5)
    prior = (20.3, 1.05, 0.02)
    match = register(points, prior, np.diag([0.05 ** 2, 0.05 ** 2, 0.03 ** 2]), grid, CFG)
    assert match.accepted, match.reason
    assert abs(match.pose[0] - prior[0]) < 0.01  # no slide along the corridor
    assert abs(match.pose[1] - true[1]) < 0.005 and abs(match.pose[2]) < math.radians(0.1)
    along = np.linalg.eigh(match.covariance)[0].max()
    assert along > 100 * np.linalg.eigh(match.covariance)[0].min()  # it knows what it did not see


def test_a_scan_of_another_place_is_rejected():
    grid = room_map()
    match = register(scan_points(CORRIDOR, (20.0, 1.0, 0.0), sigma=0.01), (2.5, 2.2, 0.4), loose(), grid, CFG)
    assert not match.accepted and match.reason in ("low_overlap", "high_rms", "few_points")


def test_a_prediction_too_far_off_to_recover_is_rejected():
    grid = room_map()
    true = (2.5, 2.2, 0.4)
    points = scan_points(ROOM, true, sigma=0.01, seed=9)
    match = register(points, (true[0], true[1], true[2] + math.radians(30.0)), loose(0.1, 0.3), grid, CFG)
    assert not match.accepted and match.reason in ("low_overlap", "high_rms", "few_points")


def test_a_good_fit_far_from_a_confident_prediction_is_rejected_rather_than_jumped_to():
    grid = room_map()
    true = (2.5, 2.2, 0.4)
    points = scan_points(ROOM, true, sigma=0.01, seed=9)
    prior = (true[0] + 0.25, true[1], true[2])  # within the matcher's reach, beyond the gate's floor
    trusted = np.diag([0.02 ** 2, 0.02 ** 2, 0.005 ** 2])
    match = register(points, prior, trusted, grid, CFG)
    assert not match.accepted and match.reason == "gate"
    assert math.dist(match.pose[:2], true[:2]) < 0.01  # it found the fit, and refused it
    assert register(points, prior, loose(0.2), grid, CFG).accepted


def test_a_scan_with_too_few_points_on_the_map_is_rejected():
    grid = room_map()
    points = scan_points(ROOM, (2.5, 2.2, 0.4))[:20]
    assert register(points, (2.5, 2.2, 0.4), loose(), grid, CFG).reason == "few_points"


def test_the_far_face_of_a_thin_wall_does_not_pull_the_match_onto_the_near_one():
    box = np.array([[0, 0, 6, 0], [6, 0, 6, 4], [6, 4, 0, 4], [0, 4, 0, 0]], dtype=float)
    outside = np.array([[-0.12, -0.12, 6.12, -0.12], [6.12, -0.12, 6.12, 4.12], [6.12, 4.12, -0.12, 4.12],
                        [-0.12, 4.12, -0.12, -0.12]])  # the walls' outer faces, 0.12 m thick
    grid = room_map(box, poses=((2.0, 2.0, 0.0), (4.0, 2.0, 1.0)))  # the room seen from inside
    true = (7.5, 2.0, math.pi)  # outside, facing the wall's outer face 0.12 m behind the inner one
    points = scan_points(outside, true, sigma=0.01)
    match = register(points, true, loose(0.1, 0.05), grid, CFG)
    assert match.matched == 0 and not match.accepted
    assert math.dist(match.pose[:2], true[:2]) < 0.01  # not dragged 12 cm onto the inner face
