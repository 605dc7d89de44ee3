import math

import pytest

from ffs_bullet.paths import geodesic_distance, visibility_graph

from helpers import box_world


def test_straight_line_when_visible(corridor):
    assert geodesic_distance(corridor, (3.0, 1.0), (26.0, 1.0)) == pytest.approx(23.0)


def test_path_bends_around_an_l_corner(make_world):
    # An L-shaped corridor 2 m wide: legs x in [0, 10] x y in [0, 2] and x in [8, 10] x y in [0, 10].
    doc = box_world()
    doc["walls"] = [{"polyline": [[0, 0], [10, 0], [10, 10], [8, 10], [8, 2], [0, 2]], "closed": True,
                     "thickness": 0.1}]
    doc["sources"] = [{"name": "A", "position": [9.0, 8.0]}]
    plan = make_world(doc)
    clearance = 0.3
    # Shortest path from (1, 1) to (9, 8) wraps the inner wall corner, whose face corner is at
    # (8.05, 1.95) (half the 0.1 m thickness in); it passes the corner at the clearance, near
    # the point 0.3 m from it to the south-east.
    corner = (8.05 + clearance / math.sqrt(2), 1.95 - clearance / math.sqrt(2))
    expected = math.dist((1, 1), corner) + math.dist(corner, (9, 8))
    d = geodesic_distance(plan, (1.0, 1.0), (9.0, 8.0), clearance=clearance)
    assert d == pytest.approx(expected, rel=0.01)
    assert d > math.dist((1, 1), (9, 8))


def test_graph_is_shared_by_plans_of_the_same_content(steinman6):
    from ffs_bullet.world import load_world

    assert visibility_graph(steinman6, 0.3) is visibility_graph(load_world("steinman6"), 0.3)
    assert visibility_graph(steinman6, 0.3) is not visibility_graph(steinman6, 0.4)
