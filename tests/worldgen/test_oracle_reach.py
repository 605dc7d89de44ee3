"""The oracle, in the full trial loop, reaches every source of a generated world of each kind
(the reduced version of scripts/worldgen_oracle.py)."""

import pytest

from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.worldgen import generate, write_world


@pytest.mark.parametrize("kind,seed", [("hallway", 101), ("office", 102), ("hall", 103)])
def test_oracle_reaches_every_source(tmp_path, kind, seed):
    path = str(write_world(generate(kind, seed), tmp_path))
    for source in ("A", "B", "C"):
        r = run_trial(TrialSpec(world=path, source=source, controller="oracle", seed=0, trial=0))
        assert r.success, (kind, seed, source, r.reason)
        assert r.initial_distance_m >= 2.0 and r.cost_indicator >= 1.0
