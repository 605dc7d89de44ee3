"""Starts that can reach their source: per-source regions, load-time checks, and names that can be
file names."""

import copy
import math

import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.world import load_world, sample_starts, start_summary

from helpers import box_world

#: Two 6 m x 5 m rooms with no door between them (the dividing wall's centre line at x = 6 m),
#: a source in each.
SEALED = {"name": "sealed",
          "walls": [{"polyline": [[0, 0], [12, 0], [12, 5], [0, 5]], "closed": True}, {"from": [6, 0], "to": [6, 5]}],
          "sources": [{"name": "A", "position": [1.5, 2.5]}, {"name": "B", "position": [10.5, 2.5]}]}


def sealed(**changes):
    doc = copy.deepcopy(SEALED)
    doc.update(changes)
    return doc


def test_each_source_draws_its_starts_in_its_own_room(make_world):
    plan = make_world(sealed())
    a = sample_starts(plan, plan.source("A"), 300, np.random.default_rng(1))
    b = sample_starts(plan, plan.source("B"), 300, np.random.default_rng(1))
    assert (a[:, 0] < 6.0).all() and (b[:, 0] > 6.0).all()
    assert (np.hypot(*(a - (1.5, 2.5)).T) >= 2.0 - 1e-3).all()
    # the robot centre keeps 0.22 m from the 0.12 m walls: each room's region is x in [0.28, 5.72] (A)
    minx, miny, maxx, maxy = plan.reachable(source="A").bounds
    assert (minx, miny, maxx, maxy) == pytest.approx((0.28, 0.28, 5.72, 4.72))
    assert plan.reachable(source="B").bounds[0] == pytest.approx(6.28)
    assert plan.reachable().area == pytest.approx(2 * 5.44 * 4.44)  # both rooms hold a source


def test_the_start_region_is_the_room_less_the_min_distance_disk(make_world):
    plan = make_world(sealed())
    room = 5.44 * 4.44
    d = 1.5 - 0.28  # the disk of radius 2 around A is cut by the region's edge at x = 0.28
    segment = 4 * math.acos(d / 2) - d * math.sqrt(4 - d * d)
    assert plan.start_region("A").area == pytest.approx(room - (4 * math.pi - segment), rel=1e-3)
    a = start_summary(plan)[0]
    assert a["reachable"] and a["start_area_m2"] == pytest.approx(room - (4 * math.pi - segment), rel=1e-3)
    assert a["start_distance_m"][0] == pytest.approx(2.0, abs=1e-3)
    assert a["start_distance_m"][1] == pytest.approx(math.hypot(5.72 - 1.5, 2.5 - 0.28))  # the far corner


def test_a_fixed_start_must_reach_every_source(make_world):
    with pytest.raises(InputError, match=r"bad.yaml: start.positions\[0\]: start \[3.0, 2.5\] cannot reach source 'B'"):
        make_world(sealed(start={"positions": [[3.0, 2.5]]}), "bad.yaml")


def test_every_source_needs_room_for_sampled_starts(make_world):
    # A's farthest reachable point is 4.77 m away; B (moved to x = 11.5) has one 5.67 m away
    doc = sealed(start={"min_distance": 5.0})
    doc["sources"][1]["position"] = [11.5, 2.5]
    with pytest.raises(InputError, match=r"bad.yaml: sources\[0\].position: source 'A' has no reachable free space "
                                         r"at least 5 m"):
        make_world(doc, "bad.yaml")
    doc["sources"][0]["position"] = [0.5, 2.5]
    make_world(doc)


def test_a_source_is_reachable_only_from_its_own_side(make_world):
    plan = make_world(sealed())
    assert plan.is_reachable((3.0, 2.5), source="A") and not plan.is_reachable((3.0, 2.5), source="B")
    assert plan.is_reachable((3.0, 2.5)) and plan.is_reachable((9.0, 2.5))
    with pytest.raises(InputError, match="unknown source 'Z'"):
        plan.reachable(source="Z")


@pytest.mark.parametrize("where,value,key", [
    ("world", "../../escaped", "name"),
    ("world", "a/b", "name"),
    ("world", "..", "name"),
    ("world", "two words", "name"),
    ("source", "A/B", r"sources\[0\].name"),
    ("source", ".", r"sources\[0\].name"),
    ("source", "..", r"sources\[0\].name"),
])
def test_names_that_are_no_file_names_are_refused(make_world, where, value, key):
    doc = box_world()
    if where == "world":
        doc["name"] = value
    else:
        doc["sources"][0]["name"] = value
    with pytest.raises(InputError, match=rf"^bad.yaml: {key}: expected a name of letters, digits") as err:
        make_world(doc, "bad.yaml")
    assert "\n" not in str(err.value)


def test_names_of_letters_digits_dashes_underscores_and_dots_are_kept(make_world):
    doc = box_world()
    doc["name"] = "Office-2_v1.3"
    doc["sources"][0]["name"] = 7
    plan = make_world(doc)
    assert plan.name == "Office-2_v1.3" and plan.source_names == ("7",)


@pytest.mark.parametrize("name", ["steinman6", "corridor", "office"])
def test_shipped_worlds_have_a_start_region_for_every_source(name):
    assert all(s["reachable"] for s in start_summary(load_world(name)))
