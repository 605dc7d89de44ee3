"""Paired percentile bootstrap intervals over starts, against brute force."""

import statistics
import time

import numpy as np
import pytest

from ffs_bullet.experiments.bootstrap import interval, resample_counts, weighted_means, weighted_medians
from ffs_bullet.experiments.metrics import summarize


def row(controller, trial, success, ci, source="A"):
    return {"world": "w", "source": source, "trial": trial, "controller": controller, "success": success,
            "reason": "success" if success else "stuck", "cost_indicator": ci, "path_length_m": 10.0 * ci,
            "geodesic_m": 9.0}


def test_resample_counts_draw_n_starts_each_time_the_same_way():
    counts = resample_counts(7, resamples=50)
    assert counts.shape == (50, 7) and (counts.sum(axis=1) == 7).all() and (counts >= 0).all()
    assert np.array_equal(counts, resample_counts(7, resamples=50))


def test_weighted_medians_and_means_are_those_of_the_expanded_samples():
    rng = np.random.default_rng(1)
    values = rng.uniform(1, 10, 9)
    counts = rng.integers(0, 3, size=(200, 9))
    counts[0] = 0
    medians, means = weighted_medians(values, counts), weighted_means(values, counts)
    assert np.isnan(medians[0]) and np.isnan(means[0])
    for c, m, mean in zip(counts[1:], medians[1:], means[1:]):
        expanded = np.repeat(values, c)
        if len(expanded):
            assert m == pytest.approx(statistics.median(expanded)) and mean == pytest.approx(expanded.mean())


def test_interval_is_the_central_95_percent_of_the_finite_estimates():
    estimates = np.concatenate([np.arange(1001.0), [np.nan]])
    assert interval(estimates) == pytest.approx([25.0, 975.0])
    assert interval(np.array([np.nan])) is None


def _rows(n=60):
    rng = np.random.default_rng(3)
    a = rng.random(n) < 0.6
    rows = []
    for t in range(n):
        rows.append(row("a", t, bool(a[t]), float(rng.uniform(1, 8))))
        rows.append(row("b", t, not a[t], float(rng.uniform(1, 8))))  # succeeds exactly where a fails
        rows.append(row("oracle", t, True, float(rng.uniform(1, 1.5))))
    return rows


def test_intervals_contain_the_estimate_and_are_deterministic():
    s = summarize(_rows(), ["a", "b", "oracle"])
    for c in ("a", "b"):
        f = s[c]
        for key in ("success_rate", "cost_indicator_median", "ci_ratio_oracle_mean"):
            low, high = f[f"{key}_ci95"]
            assert low <= f[key] <= high and low < high, (c, key)
    assert summarize(_rows(), ["a", "b", "oracle"]) == s


def test_intervals_are_paired_every_controller_sees_the_same_resampled_starts():
    s = summarize(_rows(), ["a", "b", "oracle"])
    # b succeeds exactly where a fails: in every resample of the same starts their rates sum to 1
    (lo_a, hi_a), (lo_b, hi_b) = s["a"]["success_rate_ci95"], s["b"]["success_rate_ci95"]
    assert lo_a + hi_b == pytest.approx(1.0) and hi_a + lo_b == pytest.approx(1.0)
    assert s["a"]["success_rate"] + s["b"]["success_rate"] == pytest.approx(1.0)


def test_a_batch_of_150_starts_and_three_controllers_is_summarised_well_under_a_second():
    rows = [row(c, t, t % 4 != 0, 1.0 + (7 * t % 11), source=s) for c in ("a", "b", "oracle") for s in "ABC"
            for t in range(50)]
    t0 = time.perf_counter()
    summarize(rows, ["a", "b", "oracle"], ["A", "B", "C"])
    assert time.perf_counter() - t0 < 1.0
