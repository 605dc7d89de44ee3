"""Vectorised searchers in gradient fields: many trials advanced together, one step (length 1) at a time.

A trial succeeds when the global maximum is within one step (|x| <= 1) and fails when its step
budget runs out. Each trial owns one ``numpy.random.Generator`` from
``SeedSequence([seed, N, m, k, trial])``: it draws the basin placement, then the start, then
(in fixed blocks) GACRW's turning angles, so a trial's numbers depend only on its key, not on
the sweep or process it runs in. Both searchers see the same field and start.

GACRW (Algorithm 1): step along the gradient when it agrees with the previous motion (positive
inner product; the first step always follows the gradient), otherwise turn the previous heading
by an angle from eq. 19 and step.

FFS, abstract form (reading of section 3.2 taken here): the robot steps along the gradient of
the field it stands in, but a basin whose local maximum the robot has come within one step of is
discarded -- the robot has passed its peak and knows the source is not there -- and pulls no
more: its area follows the global gradient from then on. Each basin thus costs at most one
detour through its centre, which is what bounds FFS's overhead per basin met by about m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vectors import unit
from .crw import SIGMA, rotate, sample_turning
from .fields import FieldConfig, locate, occupancy, place_basins, sample_start

#: Turning angles drawn per refill of a trial's stream.
BLOCK = 64


@dataclass(frozen=True)
class Outcome:
    """Per-trial results of one searcher: ``steps`` taken, ``success`` flags, basin ``events``.

    ``events`` counts escapes from a basin centre for GACRW and basins discarded for FFS.
    """

    steps: np.ndarray
    success: np.ndarray
    events: np.ndarray


class TurnStream:
    """Per-trial turning-angle streams drawn in fixed blocks, so the values do not depend on batching."""

    def __init__(self, generators: list[np.random.Generator], sigma: float):
        self.generators = generators
        self.sigma = sigma
        self.buffer = np.empty((len(generators), BLOCK))
        self.cursor = np.full(len(generators), BLOCK)

    def draw(self, rows: np.ndarray) -> np.ndarray:
        """The next angle (rad) of each trial in ``rows`` (distinct indices)."""
        for r in rows[self.cursor[rows] == BLOCK]:
            self.buffer[r] = sample_turning(self.generators[r], BLOCK, self.sigma)
            self.cursor[r] = 0
        out = self.buffer[rows, self.cursor[rows]]
        self.cursor[rows] += 1
        return out


def gacrw(cfg: FieldConfig, grid: np.ndarray, starts: np.ndarray, turns: TurnStream, max_steps: int) -> Outcome:
    """Run GACRW for every trial (rows of ``grid`` / ``starts``) until success or ``max_steps``.

    ``events`` counts escapes: leaving a basin after having passed its centre (its local maximum).
    """
    n = len(starts)
    pos = starts.astype(float).copy()
    heading = np.zeros((n, 2))
    steps = np.zeros(n, dtype=np.int64)
    escapes = np.zeros(n, dtype=np.int64)
    peaked = np.zeros(n, dtype=bool)
    live = np.flatnonzero(np.linalg.norm(pos, axis=1) > 1.0)
    last, _ = locate(cfg, grid, np.arange(n), pos)
    for step in range(max_steps):
        if not len(live):
            break
        cell, target = locate(cfg, grid, live, pos[live])
        moved = cell != last[live]
        escapes[live] += moved & peaked[live] & (last[live] >= 0)
        peaked[live[moved]] = False
        last[live] = cell
        ahead = target - pos[live]
        grad = unit(ahead)
        follow = np.einsum("ij,ij->i", grad, heading[live]) > 0
        if step == 0:
            follow[:] = True
        new = grad
        turn = ~follow
        new[turn] = rotate(heading[live[turn]], turns.draw(live[turn]))
        passes = (cell >= 0) & follow & (np.einsum("ij,ij->i", ahead - new, new) <= 0)
        peaked[live[passes]] = True
        heading[live] = new
        pos[live] += new
        steps[live] += 1
        live = live[np.linalg.norm(pos[live], axis=1) > 1.0]
    success = np.linalg.norm(pos, axis=1) <= 1.0
    return Outcome(steps=steps, success=success, events=escapes)


def ffs(cfg: FieldConfig, grid: np.ndarray, starts: np.ndarray, max_steps: int) -> Outcome:
    """Run abstract FFS (gradient steps, basins discarded at their peak) until success or ``max_steps``."""
    n = len(starts)
    pull = grid.copy()
    flat_pull = pull.reshape(n, -1)
    pos = starts.astype(float).copy()
    steps = np.zeros(n, dtype=np.int64)
    discarded = np.zeros(n, dtype=np.int64)
    live = np.flatnonzero(np.linalg.norm(pos, axis=1) > 1.0)
    for _ in range(max_steps):
        if not len(live):
            break
        cell, target = locate(cfg, pull, live, pos[live])
        peak = (cell >= 0) & (np.linalg.norm(pos[live] - target, axis=1) <= 1.0)
        flat_pull[live[peak], cell[peak]] = False
        discarded[live[peak]] += 1
        target[peak] = 0.0
        pos[live] += unit(target - pos[live])
        steps[live] += 1
        live = live[np.linalg.norm(pos[live], axis=1) > 1.0]
    success = np.linalg.norm(pos, axis=1) <= 1.0
    return Outcome(steps=steps, success=success, events=discarded)


def run_trials(
    cfg: FieldConfig, seed: int, first: int, count: int, max_steps: int, sigma: float = SIGMA
) -> tuple[Outcome, Outcome]:
    """Trials ``first .. first + count - 1`` of a searching space: (FFS outcome, GACRW outcome)."""
    generators = [
        np.random.default_rng(np.random.SeedSequence([seed, cfg.N, cfg.m, cfg.k, trial]))
        for trial in range(first, first + count)
    ]
    basins = np.array([place_basins(g, cfg) for g in generators]).reshape(count, cfg.k, 2)
    starts = np.array([sample_start(g, cfg) for g in generators])
    grid = occupancy(cfg, basins)
    return ffs(cfg, grid, starts, max_steps), gacrw(cfg, grid, starts, TurnStream(generators, sigma), max_steps)
