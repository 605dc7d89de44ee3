"""Trial starts: each source of a world has a start stream of its own, and a given start must be
able to reach the chosen source and keep the world's min_distance from it."""

import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.experiments.starts import choose_start, trial_streams
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.world import load_world, parse_world

SEALED = {"name": "sealed",
          "walls": [{"polyline": [[0, 0], [12, 0], [12, 5], [0, 5]], "closed": True}, {"from": [6, 0], "to": [6, 5]}],
          "sources": [{"name": "A", "position": [1.5, 2.5]}, {"name": "B", "position": [10.5, 2.5]}]}


def start_of(plan, source, seed, trial, given=None):
    spec = TrialSpec(world=plan.name, source=source, seed=seed, trial=trial, start=given)
    return choose_start(plan, plan.source(source), spec, trial_streams(seed, trial, source)["start"])


def test_sources_of_one_world_get_starts_of_their_own():
    office = load_world("office")
    for trial in range(5):
        b, c = start_of(office, "B", 0, trial), start_of(office, "C", 0, trial)
        assert b[:2] != c[:2] and b[2] != c[2]  # neither the place nor the heading is shared
        assert start_of(office, "B", 0, trial) == b  # and each is the same every time it is drawn


def test_only_the_start_stream_depends_on_the_source():
    b, c = trial_streams(4, 2, "B"), trial_streams(4, 2, "C")
    assert b["start"].random() != c["start"].random()
    for name in ("laser", "controller", "faults", "radio", "localization"):
        assert b[name].random() == c[name].random()
    # the other streams are the children of SeedSequence([seed, trial]) as before
    laser = np.random.Generator(np.random.PCG64(np.random.SeedSequence([4, 2]).spawn(6)[1]))
    assert trial_streams(4, 2, "B")["laser"].random() == laser.random()


def test_sealed_rooms_start_each_source_in_its_room():
    plan = parse_world(SEALED, "sealed.yaml")
    for trial in range(20):
        assert start_of(plan, "A", 3, trial)[0] < 6.0 < start_of(plan, "B", 3, trial)[0]


def test_a_given_start_in_the_other_room_is_refused():
    plan = parse_world(SEALED, "sealed.yaml")
    with pytest.raises(InputError, match=r"--start: start \[9.0, 2.5\] cannot reach source 'A' of world 'sealed'"):
        start_of(plan, "A", 0, 0, given=(9.0, 2.5))
    assert start_of(plan, "B", 0, 0, given=(8.0, 2.5))[:2] == (8.0, 2.5)


def test_a_given_start_closer_than_min_distance_is_refused():
    with pytest.raises(InputError, match=r"--start: start \[25.0, 1.0\] is 1.00 m from source 'A' of world 'corridor': "
                                         r"expected at least its start.min_distance, 2 m"):
        run_trial(TrialSpec(world="corridor", source="A", controller="oracle", start=(25.0, 1.0)))
    plan = load_world("corridor")
    assert start_of(plan, "A", 0, 0, given=(24.0, 1.0))[:2] == (24.0, 1.0)  # exactly min_distance is allowed
