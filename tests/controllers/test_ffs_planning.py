import numpy as np

from ffs_bullet.controllers.ffs.planning import grid_path


def l_shape():
    """An L of free cells: a row y in [0, 3) for x in [0, 20), a column x in [17, 20) up to y = 20."""
    return np.array([(i, j) for i in range(20) for j in range(3)]
                    + [(i, j) for i in range(17, 20) for j in range(3, 20)])


def test_path_goes_around_the_corner_with_the_fewest_moves():
    free = l_shape()
    path = grid_path(free, (1, 1), (18, 18))
    assert tuple(path[0]) == (1, 1) and tuple(path[-1]) == (18, 18)
    # 15 moves to (16, 2), a diagonal into the column at (17, 3), 15 moves up: 31 in all
    assert len(path) - 1 == 31
    cells = {tuple(c) for c in free.tolist()}
    assert all(tuple(c) in cells for c in path.tolist())
    assert (np.abs(np.diff(path, axis=0)) <= 1).all()


def test_unreachable_goal_gives_an_empty_path():
    free = np.array([(i, 0) for i in range(5)] + [(i, 0) for i in range(7, 10)])
    assert len(grid_path(free, (0, 0), (9, 0))) == 0
