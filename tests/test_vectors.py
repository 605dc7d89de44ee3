import math

import numpy as np
import pytest

from ffs_bullet.vectors import nearest_segment_distance, point_segment_distances, unit, unit_vectors


def test_unit_of_a_vector_and_of_rows():
    assert unit(np.array([3.0, 4.0])) == pytest.approx([0.6, 0.8])
    assert unit(np.zeros(2)).tolist() == [0.0, 0.0]
    rows = unit(np.array([[0.0, -2.0], [0.0, 0.0], [1.0, 1.0]]))
    assert rows == pytest.approx(np.array([[0.0, -1.0], [0.0, 0.0], [math.sqrt(0.5), math.sqrt(0.5)]]))


def test_unit_vectors_from_an_origin():
    u, r = unit_vectors(np.array([[4.0, 5.0], [1.0, 1.0], [1.0, -1.0]]), np.array([1.0, 1.0]))
    assert r == pytest.approx([5.0, 0.0, 2.0])
    assert u == pytest.approx(np.array([[0.6, 0.8], [0.0, 0.0], [0.0, -1.0]]))


def test_point_segment_distances_by_hand():
    segs = np.array([[0.0, 0.0, 2.0, 0.0], [3.0, -1.0, 3.0, 1.0], [5.0, 5.0, 5.0, 5.0]])
    pts = np.array([[1.0, 1.0], [-1.0, 0.0], [2.5, 0.5]])
    # to a segment's interior, to its nearer end, and to a zero-length segment (a point)
    expected = [[1.0, 2.0, math.hypot(4, 4)],
                [1.0, 4.0, math.hypot(6, 5)],
                [math.hypot(0.5, 0.5), 0.5, math.hypot(2.5, 4.5)]]
    assert point_segment_distances(pts, segs) == pytest.approx(np.array(expected))
    assert nearest_segment_distance(pts, segs) == pytest.approx([1.0, 1.0, 0.5])
    assert nearest_segment_distance(pts, np.empty((0, 4))).tolist() == [np.inf] * 3
