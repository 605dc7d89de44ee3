"""The belief searcher's radio model: the path-loss law, the aggregation of readings, the
correlated Student-t evidence, checked against values computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffs_bullet.controllers.bayes.grid import Window
from ffs_bullet.controllers.bayes.likelihood import Evidence, LinkModel, NoiseEstimate, Sight, aggregate


def model(**kw) -> LinkModel:
    base = dict(p0_dbm=-40.0, d0=1.0, exponents=(2.0, 3.0), wall_losses=(5.0, 5.0), height=0.0, wall_spacing=4.0,
                sigma_shadow=4.0, corr_length=2.0, sigma_fading=3.0, dof=4.0)
    base.update(kw)
    return LinkModel(**base)


def test_mean_follows_the_log_distance_law_with_walls():
    m = model(height=0.5, wall_loss_cap=20.0)
    mean = m.mean_dbm(np.array([3.0, 0.0, 3.0]), np.array([1.0, 0.0, 20.0]))
    r = math.hypot(3.0, 0.5)
    one_wall = 20.0 * (1 - math.exp(-5.0 / 20.0))  # 4.42 dB: the loss of a few walls adds up nearly linearly ...
    assert mean[0, 0] == pytest.approx(-40.0 - 20 * math.log10(r) - one_wall)
    assert mean[1, 0] == pytest.approx(-40.0 - 30 * math.log10(r) - one_wall)
    assert mean[0, 1] == pytest.approx(-40.0 - 20 * math.log10(0.5))  # never closer than the antennas' height
    assert mean[0, 2] == pytest.approx(-40.0 - 20 * math.log10(r) - 20.0, abs=0.2)  # ... and levels off at the cap
    assert m.walls(np.array([2]), np.array([6.0]))[0] == pytest.approx(2 + 6.0 / 4.0)


def test_student_t_log_density():
    m = model()
    x = np.array([0.0, 3.0, -12.0], dtype=np.float32)
    got = m.log_density(x.copy(), 2.0)
    want = -2.5 * np.log1p((x / 2.0) ** 2 / 4.0)
    assert np.allclose(got, want, rtol=1e-6)
    # heavy tails: a 6-sigma miss costs far less than a Gaussian's 18 nats
    assert -m.log_density(np.array([12.0]), 2.0)[0] < 6.0


def test_aggregate_takes_medians_per_place_and_averages_powers():
    positions = np.array([[0.0, 0.0], [0.5, 0.0], [0.52, 0.0]])
    readings = [np.array([-50.0, -50.0, -30.0]),  # a spike: the median ignores it
                np.array([-60.0, np.nan]),  # one reading dropped out
                np.array([np.nan, np.nan])]  # every reading dropped out: the place is left out
    xy, z, count, spots = aggregate(positions, readings, fading_length=0.1)
    assert count == 4 and spots == 2
    assert xy == pytest.approx([(3 * 0.0 + 1 * 0.5) / 4, 0.0])
    assert z == pytest.approx(10 * math.log10((3 * 1e-5 + 1 * 1e-6) / 4))
    assert aggregate(positions[:1], [np.array([np.nan])], 0.1) is None


def test_noise_estimate_pools_the_spread_at_one_place():
    est = NoiseEstimate(prior_sd=1.0, prior_dof=2.0)
    est.add(np.array([-50.0, -52.0, -54.0]))  # sum of squares 8 over 2 degrees of freedom
    assert est.sd == pytest.approx(math.sqrt((1.0 * 2 + 8.0) / 4))


def test_evidence_conditions_on_the_nearest_earlier_observation():
    """Two observations 1 m apart: the first scores its error, the second the innovation of its
    error given the first's (Gaussian conditional of the pair), both with the Student-t."""
    m = model(exponents=(2.0,), wall_losses=(5.0,), height=0.3)
    window = Window(1.0, 0, 0, 6, 2)  # cells centred at x = 0.5 .. 5.5, y = 0.5, 1.5
    sight = Sight(lines=np.empty((0, 4)), seen=np.ones(12, dtype=bool))
    ev = Evidence(m)
    a, b = np.array([0.5, 1.5]), np.array([1.5, 1.5])
    ev.add(a, -50.0, 1.0, window, sight)
    ev.add(b, -49.0, 2.0, window, sight)
    centres = window.centres
    da, db = (np.sqrt(((centres - q) ** 2).sum(axis=1) + 0.3 ** 2) for q in (a, b))
    ea = -50.0 - (-40.0 - 20 * np.log10(da))  # no walls between
    eb = -49.0 - (-40.0 - 20 * np.log10(db))
    va, vb = 16.0 + 1.0, 16.0 + 2.0
    cov = 16.0 * math.exp(-1.0 / 2.0)
    sd_b = math.sqrt(vb - cov * cov / va)
    t = lambda x, s: -2.5 * np.log1p((x / s) ** 2 / 4.0)  # noqa: E731
    want = t(ea, math.sqrt(va)) + t(eb - cov / va * ea, sd_b)
    want -= want.max()
    assert np.allclose(ev.total[0], want, atol=1e-4)
    assert ev.readings[1].parent == 0 and ev.readings[0].parent == -1


def test_walls_and_unseen_space_lower_the_expected_reading():
    """A mapped wall between the observation and a cell, and unseen space on the way, make a
    weak reading more likely there than in line of sight at the same distance."""
    m = model(exponents=(2.0,), wall_losses=(10.0,), wall_spacing=2.0)
    window = Window(1.0, -3, 0, 7, 1)  # x centres -2.5 .. 3.5
    lines = np.array([[1.0, -1.0, 1.0, 2.0]])  # a wall at x = 1
    seen = np.ones(7, dtype=bool)
    ev = Evidence(m)
    ev.add(np.array([0.0, 0.5]), -40.0 - 20 * math.log10(2.5) - 10.0, 1.0, window, Sight(lines, seen))
    at = {x: int(window.cell_of(np.array([[x, 0.5]]))[0]) for x in (-2.5, 2.5)}
    assert ev.total[0, at[2.5]] > ev.total[0, at[-2.5]]  # the same distance, but behind the wall
    assert ev.readings[0].walls[at[2.5]] == 1 and ev.readings[0].walls[at[-2.5]] == 0
    seen[:2] = False  # x centres -2.5, -1.5 unseen: 2 m of unseen space is one wall
    ev2 = Evidence(m)
    ev2.add(np.array([0.0, 0.5]), -60.0, 1.0, window, Sight(lines, seen))
    assert float(ev2.readings[0].walls[at[-2.5]]) == pytest.approx(1.0, abs=0.01)


def test_cells_far_below_the_best_are_dropped_until_the_next_full_evaluation():
    m = model(exponents=(2.0,), wall_losses=(5.0,), sigma_shadow=1.0, sigma_fading=0.5, dof=100.0)
    window = Window(0.5, 0, 0, 40, 1)
    sight = Sight(lines=np.empty((0, 4)), seen=np.ones(40, dtype=bool))
    ev = Evidence(m)
    source = np.array([10.0, 0.25])
    rng = np.random.default_rng(0)
    for x in np.linspace(1.0, 19.0, 12):
        p = np.array([x, 2.0])
        d = math.dist(p, source)
        ev.add(p, -40.0 - 20 * math.log10(d) + rng.normal(0, 0.5), 0.25, window, sight)
    assert len(ev.live) < 40 and np.isneginf(ev.total[0]).sum() == 40 - len(ev.live)
    assert int(window.cell_of(source[None])[0]) in ev.live
    assert ev.total.max() == 0.0


def test_a_grown_window_scores_its_new_cells_as_a_full_evaluation_would():
    m = model(exponents=(2.0, 2.5), wall_losses=(5.0, 5.0))
    small, big = Window(0.5, 0, 0, 12, 6), Window(0.5, -4, -2, 20, 12)
    lines = np.array([[2.0, 0.5, 2.0, 2.5]])
    sight = {w: Sight(lines=lines, seen=w.centres[:, 0] < 4.0) for w in (small, big)}
    places = [(1.0, 1.0, -52.0), (1.5, 1.2, -50.0), (4.5, 1.0, -57.0)]  # a fourth would evaluate anew
    grown, direct = Evidence(m), Evidence(m)
    for k, (x, y, z) in enumerate(places):
        w = small if k < 2 else big
        grown.add(np.array([x, y]), z, 2.0, w, sight[w])
        direct.add(np.array([x, y]), z, 2.0, w, sight[w])
    assert grown._evaluated == 1  # the grown evidence was never evaluated on the big window
    direct.evaluate(big, sight[big])
    assert grown.window == big and len(grown.live) == big.count
    assert np.allclose(grown.total, direct.total, atol=1e-3)
    for r in grown.readings:  # each keeps the loss of its walls on every cell scored, for those conditioned on it
        assert np.array_equal(r.loss[:, grown.live], m.wall_loss(r.walls[grown.live], np.float32))
