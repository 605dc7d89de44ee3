"""Map images and observation conversion, against pixels and values worked out by hand."""

import math

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from ffs_bullet.envs.layers import Window, ffs_layers, occupancy, segment_points  # noqa: E402
from ffs_bullet.envs.spaces import readings_summary, trail_rows  # noqa: E402
from ffs_bullet.experiments.trial import TrialSettings  # noqa: E402
from ffs_bullet.observation import LaserScan  # noqa: E402


def lit(image):
    return {tuple(p) for p in np.argwhere(image == 255)}


def test_a_window_puts_points_in_rows_from_the_top_and_columns_from_the_left():
    w = Window((10.0, 5.0), 4, 0.5)  # covers x 9..11, y 4..6
    image = np.zeros((4, 4), np.uint8)
    w.mark(image, np.array([[9.1, 5.9], [10.9, 4.1], [10.2, 5.2], [12.0, 5.0], [8.9, 5.0]]))
    assert lit(image) == {(0, 0), (3, 3), (1, 2)}
    assert np.allclose(w.centres()[:4], [[9.25, 5.75], [9.75, 5.75], [10.25, 5.75], [10.75, 5.75]])


def test_cells_light_the_pixels_whose_centres_they_hold():
    w = Window((0.0, 0.0), 4, 0.1)  # pixel centres at -0.15, -0.05, 0.05, 0.15
    image = np.zeros((4, 4), np.uint8)
    w.mark_cells(image, np.array([[0.1, 0.1]]), 0.2)  # the cell [0, 0.2) x [0, 0.2)
    assert lit(image) == {(0, 2), (0, 3), (1, 2), (1, 3)}


def test_segments_are_sampled_end_to_end():
    pts = segment_points(np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0]]), 0.3)
    assert np.allclose(pts[:5, 0], [0.0, 0.25, 0.5, 0.75, 1.0]) and np.allclose(pts[:5, 1], 0.0)
    assert np.allclose(pts[5:], [[0.0, 0.0], [0.0, 0.0]])


def test_ffs_layers_come_from_the_snapshot():
    snapshot = {"candidate": np.array([[0.1, 0.1]]), "discarded": np.array([[-0.1, -0.1]]),
                "lines": np.array([[-0.2, 0.15, 0.2, 0.15]]), "compensation": np.empty((0, 4))}
    image = ffs_layers(snapshot, (0.0, 0.0), 4, 0.1, 0.2)
    assert lit(image[1]) == {(0, 2), (0, 3), (1, 2), (1, 3)}
    assert lit(image[2]) == {(2, 0), (2, 1), (3, 0), (3, 1)}
    assert lit(image[0]) == lit(image[1]) | lit(image[2])
    assert lit(image[3]) == {(0, 0), (0, 1), (0, 2), (0, 3)}  # y = 0.15 lies in row 0
    assert not image[4].any()
    assert not ffs_layers({}, (0.0, 0.0), 4, 0.1, 0.2).any()


def test_occupancy_lights_what_the_beams_crossed_and_where_they_returned():
    scan = LaserScan(origin=(0.0, 0.0, math.pi / 2), angles=np.array([-math.pi / 2, 0.0]),
                     ranges=np.array([1.0, 10.0]), hit=np.array([True, False]), max_range=10.0)
    image = occupancy(scan, 40, 0.1)  # 4 m window: beam 0 east to a return at 1 m, beam 1 north to the edge
    assert lit(image[1]) == {(20, 30)}
    free = lit(image[0])
    assert {(20, j) for j in range(20, 30)} <= free and (20, 30) not in free
    assert {(i, 20) for i in range(0, 20)} <= free
    assert len(free) == 10 + 20 + 1 - 1  # the two beams share the robot's own pixel


def test_readings_are_summarised_over_those_that_did_not_drop_out():
    mean, count = readings_summary(np.array([[-60.0, -62.0, np.nan], [np.nan, np.nan, np.nan]]))
    assert mean.tolist() == [-61.0, 0.0] and count.tolist() == [2, 0]


def test_the_trail_holds_every_reading_a_step_can_take():
    settings = TrialSettings()
    longest_step_s = settings.motion.step_timeout
    assert trail_rows(settings) >= longest_step_s * settings.rss_hz + 1
    assert trail_rows(TrialSettings(rss_hz=0.0)) == 2
