"""Following a planned path: the heading toward the farthest cell in sight and in reach."""

import math

import numpy as np

from ffs_bullet.motion.paths import heading_along


def test_heading_pulls_the_string_to_the_farthest_visible_cell():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0]])
    visible = lambda p, cells: cells[:, 1] < 0.5  # noqa: E731 - a wall hides the cells with y > 0.5
    assert math.isclose(heading_along(path, np.zeros(2), visible, 10.0), 0.0)
    everything = lambda p, cells: np.ones(len(cells), bool)  # noqa: E731
    assert math.isclose(heading_along(path, np.zeros(2), everything, 10.0), math.atan2(2.0, 2.0))
    # within a 2.3 m reach the farthest cell is (2, 1), 2.24 m away
    assert math.isclose(heading_along(path, np.zeros(2), everything, 2.3), math.atan2(1.0, 2.0))
