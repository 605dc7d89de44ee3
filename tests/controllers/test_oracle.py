
import pytest

from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.paths import geodesic_distance
from ffs_bullet.world import load_world


@pytest.mark.parametrize("world", ["steinman6", "corridor", "office"])
def test_oracle_reaches_every_source_at_the_geodesic_cost(world):
    plan = load_world(world)
    for trial in range(5):
        source = plan.sources[trial % len(plan.sources)]
        result = run_trial(TrialSpec(world=world, source=source.name, controller="oracle", seed=11, trial=trial),
                           plan=plan)
        assert result.success, (trial, result.reason)
        ratio = geodesic_distance(plan, tuple(result.start[:2]), source.position) / result.initial_distance_m
        assert result.cost_indicator == pytest.approx(ratio, rel=0.05), (trial, source.name)
        assert result.collisions == 0
        assert result.cost_indicator >= 1.0 - 1e-9
