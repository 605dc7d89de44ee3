"""scripts/turn_world.py: a turned and moved copy of a world is the same floor plan."""

import importlib.util
import math
from pathlib import Path

import pytest
from shapely.geometry import Point

from ffs_bullet.world import load_world, resolve_world

SCRIPT = Path(__file__).parents[2] / "scripts" / "turn_world.py"


@pytest.fixture(scope="module")
def turn_world():
    spec = importlib.util.spec_from_file_location("turn_world", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_turned_copy_keeps_areas_and_distances(turn_world, tmp_path):
    out = tmp_path / "turned.yaml"
    assert turn_world.main([str(resolve_world("office")), str(out), "--degrees", "-121", "--shift=50,-20"]) == 0
    plan, copy = load_world("office"), load_world(str(out))
    assert copy.free_space.area == pytest.approx(plan.free_space.area, rel=1e-9)
    assert copy.wall_area.area == pytest.approx(plan.wall_area.area, rel=1e-9)
    for a, b in zip(plan.sources, copy.sources):
        assert a.name == b.name
        expected = plan.wall_area.distance(Point(a.position))
        assert copy.wall_area.distance(Point(b.position)) == pytest.approx(expected, abs=1e-9)
    c, s = math.cos(math.radians(-121)), math.sin(math.radians(-121))
    x, y = plan.sources[0].position
    assert copy.sources[0].position == pytest.approx((c * x - s * y + 50, s * x + c * y - 20))


def test_bad_arguments_exit_2(turn_world, tmp_path, capsys):
    assert turn_world.main([str(tmp_path / "none.yaml"), str(tmp_path / "out.yaml")]) == 2
    assert turn_world.main([str(resolve_world("office")), str(tmp_path / "out.yaml"), "--shift", "1"]) == 2
    assert "--shift: expected X,Y in metres, got '1'" in capsys.readouterr().err
