"""The escape chain (eqs. 21-28) against a chain solved by hand and against direct escapes."""

import math

import numpy as np
import pytest
from helpers import truncated_variance

from ffs_bullet.analysis.crw import SIGMA, mean_cos, msd, rotate, sample_turning, turning_pdf
from ffs_bullet.analysis.escape import EscapeChain, escape_chain


def test_turning_law_normalised_and_sampled():
    w = np.linspace(-math.pi, math.pi, 20001)
    assert np.trapezoid(turning_pdf(w), w) == pytest.approx(1.0, abs=1e-6)
    assert turning_pdf(np.array([3.5]))[0] == 0.0
    draws = sample_turning(np.random.default_rng(0), 200_000)
    assert np.abs(draws).max() <= math.pi
    assert np.cos(draws).mean() == pytest.approx(mean_cos(), abs=0.005)
    assert draws.std() == pytest.approx(math.sqrt(np.trapezoid(w**2 * turning_pdf(w), w)), rel=0.01)


@pytest.mark.parametrize("sigma", [0.3, math.pi / 2, math.pi, 2 * math.pi])
def test_turning_sampler_has_the_moments_of_eq_19_for_any_sigma(sigma):
    draws = sample_turning(np.random.default_rng(7), 20000, sigma)
    assert np.all(np.abs(draws) <= math.pi)
    assert abs(draws.mean()) < 0.04
    assert draws.var() == pytest.approx(truncated_variance(sigma), rel=0.04)


def test_msd_against_monte_carlo():
    rng = np.random.default_rng(1)
    n, walkers = 12, 100_000
    angle = rng.uniform(0, 2 * math.pi, walkers)
    heading = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    pos = np.zeros((walkers, 2))
    for step in range(1, n + 1):
        if step > 1:
            heading = rotate(heading, sample_turning(rng, walkers))
        pos += heading
        assert (pos**2).sum(axis=1).mean() == pytest.approx(msd(step), rel=0.02)
    assert msd(2) == pytest.approx(2 * (1 + mean_cos()))


def test_fundamental_matrix_of_a_chain_solved_by_hand():
    # x0 -> x1 surely; x1 -> x2 1/2, back to x0 1/4, escape 1/4; x2 -> x0 1/2, escape 1/2.
    chain = EscapeChain(m=5, sigma=SIGMA, p=np.array([1.0, 0.5, 0.0]), q=np.array([0.0, 0.25, 0.5]),
                        s=np.array([0.0, 0.25, 0.5]))
    Q, R = chain.matrices()
    assert np.allclose(Q, [[0, 1, 0], [0.25, 0, 0.5], [0.5, 0, 0]])
    assert np.allclose(R.ravel(), [0, 0.25, 0.5])
    # L (I - Q) = e0: L0 - L1/4 - L2/2 = 1, L1 = L0, L2 = L1/2  =>  L = (2, 2, 1).
    N = chain.fundamental()
    assert np.allclose(N[0], [2, 2, 1])
    assert np.allclose(N @ R, 1.0)  # absorption is certain from every state
    assert chain.chi_f == pytest.approx(2 + 1 + 1)
    assert chain.chi_b == pytest.approx(2 * 0.25 * 1 + 1 * 0.5 * math.sqrt(2 * (1 + mean_cos())))


def _direct_escape_steps(m, walkers, rng):
    """Algorithm 1 inside one basin from just past its centre until a step leaves it (steps)."""
    angle = rng.uniform(0, 2 * math.pi, walkers)
    heading = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    pos = rng.uniform(0, 1, walkers)[:, None] * heading
    steps = np.zeros(walkers)
    live = np.arange(walkers)
    while len(live):
        to_centre = -pos[live] / np.linalg.norm(pos[live], axis=1)[:, None]
        follow = np.einsum("ij,ij->i", to_centre, heading[live]) > 0
        new = np.where(follow[:, None], to_centre, rotate(heading[live], sample_turning(rng, len(live))))
        heading[live] = new
        pos[live] += new
        steps[live] += 1
        live = live[(np.abs(pos[live]) <= m / 2).all(axis=1)]
    return steps


@pytest.mark.parametrize("m", [6, 10])
def test_chain_escape_cost_against_direct_escapes(m):
    chain = escape_chain(m)
    assert chain.t > 3 and np.allclose(chain.p + chain.q + chain.s, 1.0)
    steps = _direct_escape_steps(m, 20_000, np.random.default_rng(2))
    tolerance = 0.04 * chain.chi + 4 * steps.std() / math.sqrt(len(steps))
    assert abs(chain.chi - steps.mean()) < tolerance


def test_chain_is_reproducible():
    a, b = escape_chain(8), escape_chain(8)
    assert a.chi == b.chi and np.array_equal(a.p, b.p)
