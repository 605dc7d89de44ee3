"""Batch figures against hand-computed values: a failed trial never scores well."""

import random

import pytest

from ffs_bullet.experiments.metrics import RATIO_PENALTY, figures, ratio_figures, spl_of, summarize


def row(controller, trial, success, ci, path=10.0, geodesic=8.0, reason=None):
    return {"world": "w", "source": "A", "trial": trial, "controller": controller, "success": success,
            "reason": reason or ("success" if success else "travel_budget"), "cost_indicator": ci,
            "path_length_m": path, "geodesic_m": geodesic}


# The oracle succeeds from starts 0-2 and fails from start 3.
ORACLE = [row("oracle", 0, True, 1.0), row("oracle", 1, True, 2.0), row("oracle", 2, True, 1.0),
          row("oracle", 3, False, 5.0)]
# x: a success at twice the oracle's cost, a failure that stopped at once (cost 1), a success at
# three times, a success where the oracle failed.
X = [row("x", 0, True, 2.0, path=10.0, geodesic=8.0), row("x", 1, False, 1.0, path=0.0, reason="gave_up"),
     row("x", 2, True, 3.0, path=12.0, geodesic=6.0), row("x", 3, True, 4.0, path=4.0, geodesic=5.0)]
GIVE_UP = [row("giveup", t, False, 1.0, path=0.0, reason="gave_up") for t in range(4)]
ERROR = {"world": "w", "source": "A", "trial": 0, "controller": "x", "success": False, "reason": "error",
         "cost_indicator": None, "status": "error"}


def test_cost_figures_are_over_the_successful_trials_only():
    f = figures(X)
    assert f["cost_indicator_median"] == 3.0 and f["cost_indicator_mean"] == 3.0
    assert f["cost_indicator_p90"] == pytest.approx(3.8)  # 3 + 0.8 x (4 - 3), linear between order statistics
    assert f["share_1_5"] == 0.75 and f["success_rate"] == 0.75


def test_a_controller_that_gives_up_at_once_gets_no_cost_figure_and_spl_0():
    f = figures(GIVE_UP)
    assert f["cost_indicator_median"] is None and f["cost_indicator_mean"] is None
    assert f["cost_indicator_p90"] is None
    assert f["spl"] == 0.0 and f["share_1_5"] == 0.0 and f["failures"] == {"gave_up": 4}


def test_spl_is_the_mean_of_success_times_geodesic_over_the_longer_of_path_and_geodesic():
    # 8/10, 0 (failed), 6/12, 5/max(4, 5)
    assert [spl_of(r) for r in X] == [0.8, 0.0, 0.5, 1.0]
    assert figures(X)["spl"] == pytest.approx((0.8 + 0.5 + 1.0) / 4)
    assert spl_of(ERROR) == 0.0
    assert figures(X[:1] + [ERROR])["spl"] == pytest.approx(0.4)  # an error counts 0


def test_a_failed_trial_counts_at_the_penalty_in_the_ratios_and_failed_oracle_pairs_are_left_out():
    f = ratio_figures(X, ORACLE)
    # paired ratios: 2/1, penalty (x failed), 3/1; start 3 is left out (the oracle failed)
    assert f["ci_ratio_oracle_mean"] == pytest.approx((2 + 10 + 3) / 3)
    assert f["ci_ratio_oracle_median"] == 3.0
    assert f["ci_ratio_oracle_p90"] == pytest.approx(3 + 0.8 * 7)
    assert (f["ci_ratio_oracle_pairs"], f["ci_ratio_oracle_penalized"], f["ci_ratio_oracle_excluded"]) == (3, 1, 1)
    assert ratio_figures(GIVE_UP, ORACLE)["ci_ratio_oracle_mean"] == RATIO_PENALTY
    g = ratio_figures(X, ORACLE, penalty=20.0)
    assert g["ci_ratio_oracle_mean"] == pytest.approx((2 + 20 + 3) / 3)
    assert ratio_figures([ERROR], ORACLE)["ci_ratio_oracle_mean"] == RATIO_PENALTY


def test_the_summary_has_the_ratios_and_intervals_only_with_the_oracle():
    s = summarize(ORACLE + X + GIVE_UP, ["oracle", "x", "giveup"], ratio_penalty=5.0)
    assert s["giveup"]["ci_ratio_oracle_mean"] == 5.0 and s["oracle"]["ci_ratio_oracle_mean"] == 1.0
    assert s["oracle"]["ci_ratio_oracle_excluded"] == 1
    assert s["giveup"]["success_rate_ci95"] == [0.0, 0.0] and s["giveup"]["cost_indicator_median_ci95"] is None
    alone = summarize(X, ["x"])["x"]
    assert "ci_ratio_oracle_mean" not in alone and "ci_ratio_oracle_mean_ci95" not in alone
    assert alone["success_rate_ci95"] is not None


def test_the_summary_does_not_depend_on_the_order_of_the_rows():
    rng = random.Random(4)
    rows = [row(c, t, rng.random() < 0.7, rng.uniform(1, 9), path=rng.uniform(5, 20)) for c in ("oracle", "x")
            for t in range(30)]
    shuffled = rows[:]
    rng.shuffle(shuffled)
    assert summarize(rows, ["oracle", "x"]) == summarize(shuffled, ["oracle", "x"])
