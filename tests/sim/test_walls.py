import numpy as np
import pytest

from ffs_bullet.sim.walls import wall_mesh
from ffs_bullet.world import Wall


def test_a_wall_is_a_closed_outward_box_over_its_footprint():
    vertices, triangles = wall_mesh([Wall((0.0, 0.0), (2.0, 0.0), thickness=0.2)], height=1.0)
    assert vertices.shape == (8, 3) and triangles.shape == (12, 3)
    expected = {(-0.1, -0.1), (2.1, -0.1), (2.1, 0.1), (-0.1, 0.1)}  # square caps: half the thickness beyond the ends
    assert {tuple(np.round(v[:2], 9)) for v in vertices} == expected
    assert sorted(set(vertices[:, 2])) == [0.0, 1.0]
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    centre = vertices.mean(axis=0)
    assert (np.einsum("ij,ij->i", normals, (a + b + c) / 3 - centre) > 0).all()  # every face points outward
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6  # divergence theorem: closed and consistent
    assert volume == pytest.approx(2.2 * 0.2 * 1.0)


def test_walls_are_placed_and_indexed_separately():
    walls = [Wall((0.0, 0.0), (0.0, 3.0), thickness=0.1), Wall((5.0, 5.0), (8.0, 9.0), thickness=0.3)]
    vertices, triangles = wall_mesh(walls, height=2.5)
    assert vertices.shape == (16, 3) and triangles.min() == 0 and triangles.max() == 15
    second = vertices[8:, :2]
    assert np.allclose(second.mean(axis=0), (6.5, 7.0))  # the footprint is centred on the midpoint
    direction = np.array([3.0, 4.0]) / 5.0
    along = (second - (6.5, 7.0)) @ direction
    assert np.allclose(np.abs(along), (5.0 + 0.3) / 2)  # rotated to the wall's direction
