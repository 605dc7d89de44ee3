"""Realism statistics: the building blocks by hand, and steinman6 within its documented ranges."""

import math

import numpy as np
import pytest

from ffs_bullet.radio import RadioConfig, model_for
from ffs_bullet.radio.stats import averaged_field, basins, grid_cells, log_distance_fit, prominences, realism_stats

#: docs/radio.md, "Realism statistics": the ranges steinman6's default model must stay in.
RANGES = {
    "A": {"path_loss_exponent": (1.2, 2.2), "shadow_sigma_db": (1.5, 4.0), "eps_p01": (-0.85, -0.45),
          "local_maxima": (3, 25), "rician_k_db": (6.0, 10.0)},
    "B": {"path_loss_exponent": (1.2, 2.2), "shadow_sigma_db": (0.5, 4.0), "eps_p01": (-0.85, -0.15),
          "local_maxima": (3, 25), "rician_k_db": (6.0, 10.0)},
    "C": {"path_loss_exponent": (1.2, 2.2), "shadow_sigma_db": (0.5, 4.0), "eps_p01": (-0.85, -0.15),
          "local_maxima": (3, 25), "rician_k_db": (6.0, 10.0)},
}


@pytest.mark.parametrize("name", sorted(RANGES))
def test_steinman6_statistics_stay_in_their_documented_ranges(steinman6, name):
    source = steinman6.source(name)
    stats = realism_stats(model_for(steinman6, source, RadioConfig()), steinman6, source)
    for key, (lo, hi) in RANGES[name].items():
        assert lo <= stats[key] <= hi, f"{name} {key} = {stats[key]:.3f} outside [{lo}, {hi}]"
    assert stats["rician_k_nlos_db"] < stats["rician_k_db"] - 3  # fading deepens out of sight
    assert len(stats["basin_sizes_m2"]) == stats["local_maxima"] == len(stats["local_maxima_xy"])
    assert stats["prominent_maxima"] == sum(p >= 1.0 for p in stats["prominence_db"]) >= 1
    assert stats["cells"] == len(grid_cells(steinman6))


def test_grid_cells_of_a_box_by_hand(make_world):
    from helpers import box_world

    plan = make_world(box_world(8.0, 2.0))  # walls 0.12 m thick: free space 0.06..7.94 x 0.06..1.94
    cells = grid_cells(plan)
    assert len(cells) == 13 * 3
    assert cells[0] == pytest.approx([-0.06 + 0.3048, -0.06 + 0.3048])


def test_basins_on_a_lattice_by_hand():
    # a 10 x 2 strip: a low peak at column 2, the high one at column 8
    xs = np.arange(10) * 0.6096
    cells = np.array([[x, y] for y in (0.0, 0.6096) for x in xs])
    profile = np.array([0, 2, 3, 1, 0, 1, 2, 4, 6, 5], float)
    values = np.concatenate([profile, profile - 0.5])
    maxima, label = basins(cells, values)
    assert sorted(maxima) == [2, 8]
    assert np.all(label[[0, 1, 2, 3, 10, 11, 12, 13]] == 2)
    assert np.all(label[[5, 6, 7, 8, 9, 15, 16, 17, 18, 19]] == 8)
    # from the low peak (3) one must go down to 0 (column 4) before climbing to the high one
    assert prominences(cells, values) == {2: 3.0, 8: math.inf}


def test_log_distance_fit_recovers_the_exponent():
    d = np.linspace(1, 30, 80)
    noise = np.random.default_rng(0).normal(0, 2.0, len(d))
    a, n, sigma = log_distance_fit(d, -40 - 16 * np.log10(d) + noise)
    assert n == pytest.approx(1.6, abs=0.15) and a == pytest.approx(-40, abs=1.0)
    assert sigma == pytest.approx(2.0, abs=0.4)


def test_disc_average_of_a_constant_field_is_that_constant_up_to_the_walls(steinman6):
    class Flat:  # a model of -50 dBm everywhere
        def power_dbm(self, xy):
            return np.full(len(xy), -50.0)

    field = averaged_field(Flat(), steinman6, radius=1.0, step=0.1)
    inside = field.dbm[field.inside]
    assert np.allclose(inside, -50.0, atol=1e-6)


def test_averaging_smooths_the_point_field(steinman6):
    model = model_for(steinman6, steinman6.source("A"), RadioConfig())
    cells = grid_cells(steinman6)
    point, smooth = model.power_dbm(cells), averaged_field(model, steinman6).at(cells)
    neighbours = np.hypot(*(cells[1:] - cells[:-1]).T) < 0.61

    def roughness(v):
        return np.std(np.diff(v)[neighbours])

    assert roughness(smooth) < 0.6 * roughness(point)
    assert math.isfinite(smooth.mean())
