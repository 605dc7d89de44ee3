import numpy as np

from ffs_bullet.localization.gridmap import GridMap

from localization.rooms import ROOM, world_points


def wall(y=1.0, x0=0.0, x1=2.0, n=400):
    return np.column_stack([np.linspace(x0, x1, n), np.full(n, y)])


def test_points_along_a_wall_give_lines_through_the_wall_facing_the_laser():
    grid = GridMap(0.05, 0.015)
    grid.add(wall(), origin=(1.0, 0.0))
    s = grid.straight
    assert s.sum() >= 30  # the 2 m wall: about 40 cells, the two at its ends may not fit
    assert np.allclose(grid.normals[s], [0.0, -1.0], atol=1e-9)  # towards the laser below it
    assert np.allclose(grid.offsets[s], -1.0, atol=1e-9)
    above = GridMap(0.05, 0.015)
    above.add(wall(), origin=(1.0, 3.0))
    assert np.allclose(above.normals[above.straight], [0.0, 1.0], atol=1e-9)


def test_a_corner_has_no_line_and_its_walls_have():
    grid = GridMap(0.05, 0.015)
    c = 2.025  # the corner at a cell's centre: its neighbourhood holds as much of either wall
    grid.add(np.concatenate([wall(y=c, x1=c), np.column_stack([np.full(200, c), np.linspace(c, 3.0, 200)])]),
             origin=(1.0, 2.5))
    cell = grid.nearest(np.array([[c, c], [1.0, c], [c, 2.5]]), 0.05)
    assert cell[0] == -1 and cell[1] >= 0 and cell[2] >= 0
    assert abs(grid.normals[cell[2]] @ [c, 2.5] - grid.offsets[cell[2]]) < 1e-9


def test_nearest_is_the_nearest_cell_centre_within_reach():
    grid = GridMap(0.05, 0.015)
    rng = np.random.default_rng(1)
    for k in range(12):  # many small adds: the cells land in several trees
        pose = (1.0 + 0.3 * k, 2.0, 0.1 * k)
        grid.add(world_points(ROOM, pose, sigma=0.005, seed=k), pose)
    assert len(grid._trees) == 2
    queries = rng.uniform([-0.5, -0.5], [6.5, 4.5], (300, 2))
    got = grid.nearest(queries, 0.2)
    centres = grid._centres(0, len(grid))
    dist = np.hypot(*(queries[:, None, :] - centres[None, :, :]).transpose(2, 0, 1))
    best = dist.argmin(axis=1)
    expect = np.where((dist.min(axis=1) <= 0.2) & grid.straight[best], best, -1)
    assert np.array_equal(got, expect)


def test_adding_in_parts_gives_the_lines_of_adding_at_once():
    pose = (2.0, 1.0, 0.3)
    points = world_points(ROOM, pose, sigma=0.01)
    whole, parts = GridMap(0.05, 0.015), GridMap(0.05, 0.015)
    whole.add(points, pose)
    for chunk in np.array_split(points, 5):
        parts.add(chunk, pose)
    order_w, order_p = np.argsort(whole.keys), np.argsort(parts.keys)
    assert np.array_equal(whole.keys[order_w], parts.keys[order_p])
    assert np.allclose(whole.moments[order_w], parts.moments[order_p])
    assert np.array_equal(whole.straight[order_w], parts.straight[order_p])
    s = whole.straight[order_w]
    assert np.allclose(whole.offsets[order_w][s], parts.offsets[order_p][s], atol=1e-9)
    assert np.allclose(whole.normals[order_w][s], parts.normals[order_p][s], atol=1e-9)


def test_an_empty_map_matches_nothing():
    grid = GridMap(0.05, 0.015)
    assert len(grid) == 0
    assert np.array_equal(grid.nearest(np.zeros((3, 2)), 1.0), [-1, -1, -1])
