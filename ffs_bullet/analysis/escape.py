"""Escaping one local basin under GACRW: the absorbing Markov chain of eqs. 21-28.

States (reading of section 3.3.1 taken here). A robot pulled to a basin centre passes it by less
than one step; that point is x_0. x_i (i >= 1) means i consecutive CRW steps taken, still inside
the m x m basin. At x_i the gradient check of Algorithm 1 decides: if the heading points back
towards the centre the robot ascends the gradient back to x_0 (probability q_i, backward cost
~ sqrt(E[R_i^2]) steps from eq. 20); otherwise it takes one more CRW step, which stays inside
(p_i) or leaves the square (s_i, absorption). So p_0 + s_0 = 1 and q_0 = 0. The transition
probabilities are the multi-fold integrals of eq. 22 over turning-angle sequences; they are
evaluated here by Monte Carlo over sequences started at x_0 (isotropic heading, overshoot
U(0, 1) steps) against the real square, with a fixed seed so the analytic curves never move.
(The paper replaces the square by the disc of equal area: escape once the displacement reaches
m / sqrt(pi), which is how its garbled events read, e.g. e_2: 2 + 2 cos w_2 <= m^2 / pi, and s_1 = 1
exactly when m^2 < pi. The disc makes chi about 9 % larger at m = 10.) The chain is truncated at
t, the first state that none of the 2^17 sequences reaches (so the mass cut off is below 2^-17).

The fundamental matrix N = (I - Q)^-1 gives L, the expected visits to each state from x_0. The
escape cost is chi = chi_f + chi_b (eq. 21): chi_f = L . 1 counts the CRW steps (visits to
x_1..x_t plus the escaping step, eq. 27), chi_b = L . v with v_i = q_i sqrt(E[R_i^2]) (eq. 28).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..vectors import unit
from .crw import SIGMA, msd, rotate, sample_turning

#: Entropy of the fixed random streams behind the analytic model (independent of --seed).
ANALYTIC_SEED = 2013
#: Turning-angle sequences used to evaluate the transition probabilities.
SEQUENCES = 1 << 17
#: Step bound of the walks inside one basin (each ends with probability 1 long before).
MAX_STEPS = 20000


@dataclass(frozen=True)
class EscapeChain:
    """The absorbing chain of one basin of side ``m`` (steps) for turning-angle spread ``sigma`` (rad)."""

    m: int
    sigma: float
    p: np.ndarray
    q: np.ndarray
    s: np.ndarray

    @property
    def t(self) -> int:
        """Number of transient states kept (the truncation of the infinite chain)."""
        return len(self.p)

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Canonical-form blocks Q (t x t) and R (t x 1) of eqs. 23-25."""
        Q = np.zeros((self.t, self.t))
        Q[np.arange(self.t - 1), np.arange(1, self.t)] = self.p[:-1]
        Q[:, 0] += self.q
        return Q, self.s[:, None].copy()

    def fundamental(self) -> np.ndarray:
        """N = (I - Q)^-1 (eq. 26): entry (i, j) is the expected number of visits to x_j from x_i."""
        Q, _ = self.matrices()
        return np.linalg.inv(np.eye(self.t) - Q)

    @property
    def chi_f(self) -> float:
        """Forward cost (eq. 27): expected CRW steps before escaping, in steps."""
        L = self.fundamental()[0]
        return float(L[1:].sum() + 1.0)

    @property
    def chi_b(self) -> float:
        """Backward cost (eq. 28): expected gradient steps spent returning to the centre, in steps."""
        L = self.fundamental()[0]
        return float(np.sum(L * self.q * np.sqrt(msd(np.arange(self.t), self.sigma))))

    @property
    def chi(self) -> float:
        """Expected cost of escaping the basin once (eq. 21), in steps."""
        return self.chi_f + self.chi_b


def escape_chain(m: int, sigma: float = SIGMA, sequences: int = SEQUENCES) -> EscapeChain:
    """Evaluate the chain's transition probabilities for a basin of side ``m`` steps: walks from
    x_0 with an isotropic heading, ended at their first turn back to the centre (q_i)."""
    rng = np.random.default_rng(np.random.SeedSequence([ANALYTIC_SEED, int(m)]))
    angle = rng.uniform(0.0, 2 * math.pi, sequences)
    heading = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    pos = rng.uniform(0.0, 1.0, sequences)[:, None] * heading
    walks = escape_walks(m, pos, heading, rng, sigma, returns_end=True)
    s = walks.exits / walks.visits
    q = walks.returns / walks.visits
    return EscapeChain(m=int(m), sigma=float(sigma), p=1.0 - s - q, q=q, s=s)


@dataclass(frozen=True)
class EscapeWalks:
    """What :func:`escape_walks` saw, per step: walks still inside the basin (``visits``), those
    whose heading pointed back to the centre (``returns``) and those that left (``exits``); and
    per walk where it left and heading which way (m, its start where it never left)."""

    visits: np.ndarray
    returns: np.ndarray
    exits: np.ndarray
    exit_pos: np.ndarray
    exit_heading: np.ndarray


def escape_walks(m: float, pos: np.ndarray, heading: np.ndarray, rng: np.random.Generator, sigma: float,
                 returns_end: bool, max_steps: int = MAX_STEPS) -> EscapeWalks:
    """Walk Algorithm 1 inside the m x m basin centred at the origin (steps) from ``pos`` (n, 2)
    with unit ``heading`` (n, 2) until every walk has left it (or ``max_steps``).

    Each step, a walk whose heading agrees with the gradient (toward the centre: a positive inner
    product) ascends it, one step toward the centre, or ends there when ``returns_end`` (the
    chain's return to x_0); every other walk turns its heading by an angle of eq. 19 and steps.
    A step that lands outside the square is an escape."""
    pos, heading = pos.astype(float).copy(), heading.astype(float).copy()
    exit_pos, exit_heading = pos.copy(), heading.copy()
    visits, returns, exits = [], [], []
    live = np.arange(len(pos))
    for _ in range(max_steps):
        if not len(live):
            break
        visits.append(len(live))
        toward = unit(-pos[live])
        back = np.einsum("ij,ij->i", toward, heading[live]) > 0
        returns.append(int(back.sum()))
        if returns_end:
            live = live[~back]
            new = rotate(heading[live], sample_turning(rng, len(live), sigma))
        else:
            new = toward
            new[~back] = rotate(heading[live[~back]], sample_turning(rng, int((~back).sum()), sigma))
        heading[live] = new
        pos[live] += new
        out = (np.abs(pos[live]) > m / 2).any(axis=1)
        exits.append(int(out.sum()))
        exit_pos[live[out]], exit_heading[live[out]] = pos[live[out]], heading[live[out]]
        live = live[~out]
    return EscapeWalks(visits=np.array(visits, dtype=float), returns=np.array(returns, dtype=float),
                       exits=np.array(exits, dtype=float), exit_pos=exit_pos, exit_heading=exit_heading)
