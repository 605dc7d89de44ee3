"""Hostile input: random and mutated world documents either load or fail with InputError."""

import copy
from datetime import timedelta

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ffs_bullet.errors import InputError
from ffs_bullet.world import WORLDS_DIR, parse_world

SHIPPED = [yaml.safe_load((WORLDS_DIR / f"{n}.yaml").read_text()) for n in ("steinman6", "corridor", "office")]

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                                         st.dictionaries(st.text(max_size=6), inner, max_size=5)),
                      max_leaves=20)


def loads_or_refuses(doc):
    try:
        plan = parse_world(doc, "fuzz.yaml")
    except InputError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("fuzz.yaml")
        return None
    assert plan.free_space.area > 0
    return plan


@settings(max_examples=150, deadline=timedelta(seconds=10), suppress_health_check=[HealthCheck.too_slow])
@given(values)
def test_random_documents(doc):
    loads_or_refuses(doc)


def paths_of(doc, prefix=()):
    """Every (path) to a value inside a nested document."""
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += paths_of(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += paths_of(v, prefix + (i,))
    return out


@settings(max_examples=200, deadline=timedelta(seconds=10), suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(range(len(SHIPPED))), st.data(), values)
def test_mutated_shipped_worlds(which, data, replacement):
    doc = copy.deepcopy(SHIPPED[which])
    path = data.draw(st.sampled_from(paths_of(doc)[1:]))
    target = doc
    for key in path[:-1]:
        target = target[key]
    if data.draw(st.booleans()):
        target[path[-1]] = replacement
    elif isinstance(target, dict):
        del target[path[-1]]
    else:
        target.pop(path[-1])
    loads_or_refuses(doc)


def test_degenerate_geometry_is_handled_or_refused(tmp_path):
    room = [[0, 0], [10, 0], [10, 4], [0, 4]]
    base = {"name": "d", "walls": [{"polyline": room, "closed": True}], "sources": [{"name": "A", "position": [5, 2]}]}
    overlapping = copy.deepcopy(base)
    overlapping["walls"] += [{"from": [0, 0], "to": [10, 0]}, {"from": [2, 0], "to": [8, 0], "thickness": 0.3}]
    # the 0.3 m wall reaches 0.09 m further in than the room wall, over 6.3 m (square caps)
    assert parse_world(overlapping, "o.yaml").free_space.area == pytest.approx(9.88 * 3.88 - 0.09 * 6.3, rel=0.001)
    tiny = copy.deepcopy(base)
    tiny["walls"].append({"from": [3, 3], "to": [3.000001, 3]})
    with pytest.raises(InputError, match="zero-length wall"):
        parse_world(tiny, "t.yaml")
    on_wall = copy.deepcopy(base)
    on_wall["sources"][0]["position"] = [10, 2]
    with pytest.raises(InputError, match="inside a wall"):
        parse_world(on_wall, "s.yaml")
    long = {"name": "km", "walls": [{"polyline": [[0, 0], [1000, 0], [1000, 2], [0, 2]], "closed": True}],
            "sources": [{"name": "A", "position": [999, 1]}]}
    assert parse_world(long, "km.yaml").free_space.area == pytest.approx(999.88 * 1.88, rel=0.001)
    many = {"name": "many", "walls": [{"polyline": room, "closed": True}] +
            [{"from": [0.5 + 0.004 * i, 1.0], "to": [0.5 + 0.004 * i, 1.5], "thickness": 0.002} for i in range(2000)],
            "sources": [{"name": "A", "position": [5, 3]}]}
    assert parse_world(many, "many.yaml").free_space.area > 30
    far = copy.deepcopy(base)
    far["walls"][0]["polyline"][1] = [1e9, 0]
    with pytest.raises(InputError, match="coordinates within"):
        parse_world(far, "far.yaml")
