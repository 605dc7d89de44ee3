"""The RSS bench times the model on what it claims: that many points of the free space, each
evaluated to the model's value there (the 20 000 points/s target is `ffs-bullet bench`'s)."""

import numpy as np
import shapely

from ffs_bullet.radio import RadioConfig, model_for
from ffs_bullet.radio.bench import bench_run
from ffs_bullet.world import load_world


def test_the_bench_times_the_models_values_at_free_space_points():
    run = bench_run("corridor", points=500, repeats=2)
    plan = load_world("corridor")
    assert run.xy.shape == (500, 2) and len(np.unique(run.xy, axis=0)) == 500
    assert shapely.contains_xy(plan.free_space, run.xy[:, 0], run.xy[:, 1]).all()
    model = model_for(plan, plan.source("A"), RadioConfig())
    one_by_one = np.array([model.power_dbm(p[None])[0] for p in run.xy[::25]])
    assert np.allclose(run.power_dbm[::25], one_by_one, rtol=0, atol=1e-9)
    assert run.points_per_second == 500 / run.seconds
