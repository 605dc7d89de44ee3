import copy

import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.world import load_world, resolve_world, sample_starts, world_names

from helpers import box_world


@pytest.mark.parametrize("name", ["steinman6", "corridor", "office"])
def test_shipped_worlds_load(name):
    plan = load_world(name)
    assert plan.name == name
    assert plan.free_space.area > 20
    for s in plan.sources:
        assert plan.free_space.covers(__import__("shapely").geometry.Point(s.position))


def test_world_registry_lists_shipped_worlds():
    assert {"steinman6", "corridor", "office"} <= set(world_names())
    with pytest.raises(InputError, match="did you mean 'steinman6'"):
        load_world("steinman7")


def test_steinman6_matches_the_paper_description(steinman6):
    # 343 cells of 2 ft x 2 ft = 127.4 m2 of corridor floor; three sources; concrete and drywall.
    assert steinman6.free_space.area == pytest.approx(127.4, rel=0.05)
    assert steinman6.source_names == ("A", "B", "C")
    materials = {w.material for w in steinman6.walls}
    assert {"concrete", "drywall"} <= materials
    assert "reconstruction" in steinman6.description


def test_corridor_is_a_straight_30_m_corridor(corridor):
    minx, miny, maxx, maxy = corridor.bounds
    assert maxx - minx == pytest.approx(30.15)
    assert corridor.free_space.area == pytest.approx(29.85 * 1.85)


def test_free_space_excludes_rooms_without_a_source(make_world):
    doc = box_world()
    doc["walls"].append({"polyline": [[20, 0], [22, 0], [22, 2], [20, 2]], "closed": True})  # a closed room, no source
    plan = make_world(doc)
    assert plan.free_space.area == pytest.approx(7.88 * 1.88)


def invalid_cases():
    def mutate(fn):
        doc = box_world()
        fn(doc)
        return doc

    yield "unknown key", mutate(lambda d: d.update(sorces=[])), r"sorces: unknown key \(did you mean 'sources'\?\)"
    yield "zero-length wall", mutate(lambda d: d["walls"].append({"from": [1, 1], "to": [1, 1]})), \
        r"walls\[1\]: zero-length wall"
    yield "unknown material", mutate(lambda d: d["walls"][0].update(material="concret")), \
        r"walls\[0\].material: unknown value 'concret' \(did you mean 'concrete'\?\)"
    yield "source inside a wall", mutate(lambda d: d["sources"][0].update(position=[0.02, 1.0])), \
        r"sources\[0\].position: .* inside a wall"
    yield "source outside", mutate(lambda d: d["sources"][0].update(position=[20.0, 1.0])), \
        r"sources\[0\].position: .* outside the free space"
    yield "start inside a wall", mutate(lambda d: d.update(start={"positions": [[8.0, 1.0]]})), \
        r"start.positions\[0\]: .* inside a wall"
    yield "start unreachable", mutate(lambda d: d.update(start={"positions": [[0.15, 1.0]]})), \
        r"start.positions\[0\]: .* unreachable"
    yield "start outside", mutate(lambda d: d.update(start={"positions": [[30.0, 1.0]]})), \
        r"start.positions\[0\]: .* outside the free space"
    yield "no enclosed space", mutate(lambda d: d.update(walls=[{"from": [0, 0], "to": [5, 0]}])), \
        r"walls: no enclosed free space"
    yield "missing to", mutate(lambda d: d["walls"].append({"from": [1, 1]})), r"walls\[1\].to: missing required key"
    yield "string thickness", mutate(lambda d: d["walls"][0].update(thickness="thick")), \
        r"walls\[0\].thickness: expected a number"
    yield "duplicate source", mutate(lambda d: d["sources"].append({"name": "A", "position": [2, 1]})), \
        r"sources\[1\].name: duplicate source name"
    yield "no sources", mutate(lambda d: d.update(sources=[])), r"sources: expected at least 1 entry"
    yield "bad point", mutate(lambda d: d["sources"][0].update(position=[1, "x"])), \
        r"sources\[0\].position\[1\]: expected a number"
    yield "not a mapping", ["walls"], r"expected a mapping"


@pytest.mark.parametrize("label,doc,pattern", list(invalid_cases()), ids=[c[0] for c in invalid_cases()])
def test_invalid_worlds_give_one_line_errors(make_world, label, doc, pattern):
    with pytest.raises(InputError, match=pattern) as err:
        make_world(copy.deepcopy(doc), "bad.yaml")
    message = str(err.value)
    assert message.startswith("bad.yaml: ") and "\n" not in message


def test_yaml_syntax_error_names_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\nwalls: [\n")
    with pytest.raises(InputError, match="broken.yaml: line"):
        load_world(path)


def test_sampled_starts_are_reachable_and_far_enough(steinman6):
    src = steinman6.source("B")
    starts = sample_starts(steinman6, src, 200, np.random.default_rng(3))
    assert starts.shape == (200, 2)
    assert (np.hypot(*(starts - src.position).T) >= 2.0).all()
    assert all(steinman6.is_reachable(tuple(p)) for p in starts[:50])
    again = sample_starts(steinman6, src, 200, np.random.default_rng(3))
    assert np.array_equal(starts, again)


def test_a_world_file_is_loaded_once_until_it_changes(tmp_path):
    import os

    path = tmp_path / "w.yaml"
    path.write_text(resolve_world("corridor").read_text())
    first = load_world(path)
    assert load_world(str(path)) is first
    text = path.read_text().replace("name: corridor", "name: corridor-edited")
    path.write_text(text)
    later = path.stat().st_mtime_ns + 10**9  # a second later, whatever the file system's clock resolution
    os.utime(path, ns=(later, later))
    assert load_world(path).name == "corridor-edited"
