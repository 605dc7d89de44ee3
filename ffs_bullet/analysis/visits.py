"""How GACRW visits one basin: capture by the path, where it escapes, whether it comes back.

These are the parts of eq. 29 that the paper reasons out in words; each is evaluated here by
following turning-angle sequences through the real geometry, per lattice cell (one cell of
each 1/8-symmetry class), with fixed seeds so the analytic curves never move.

* Capture. Walking in along its ray, the path's first step inside the basin lands at a radius
  uniform on the last unit of the chord. If the centre lies ahead the robot ascends to it; if
  not (a corner clipped), it turns as in Algorithm 1 and is captured only if it faces the
  centre again before leaving. A start inside the basin is always captured.
* Escape. Once at the centre the robot escapes as in the chain of :mod:`escape`, but the side it
  leaves by depends on the heading it arrived with; the robot arrives heading for the global
  maximum (it got there on its way to it), so escapes are followed from x_0 with that heading.
* Re-entry. After the escape the robot turns until its heading agrees with the gradient to the
  global maximum, then walks straight to it; it re-enters if a step lands back in the basin.
  This gives r_c, and the share o_c of escapes through sides that have a neighbouring cell.

Distances are in steps, angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..vectors import unit
from .crw import rotate, sample_turning
from .escape import ANALYTIC_SEED, MAX_STEPS, escape_walks
from .fields import FieldConfig, admissible_cells
from .meeting import S0_COEFFICIENT, rays

#: Escape samples followed per cell.
SAMPLES = 1024
#: Rays across a basin, and turning-angle replicas per landing, for the capture estimate.
RAYS, REPLICAS = 64, 8
#: Cells evaluated together (bounds the memory of the vectorised walks).
CELLS_PER_BATCH = 128
#: Neighbour offsets in side order +x, -x, +y, -y.
SIDES = np.array([[1, 0], [-1, 0], [0, 1], [0, -1]])


@dataclass(frozen=True)
class VisitModel:
    """Per admissible cell (order of :func:`fields.admissible_cells`), the quantities of one basin there.

    ``p_cap``: probability that a uniform start's path is captured; ``approach_first``: mean steps
    from the first entry to passing the centre; ``reentry``: probability r_c that an escape comes
    back; ``exit_open``: the share of escapes through sides with an admissible neighbour cell;
    ``approach_again``: mean steps from a re-entry to passing the centre.
    """

    p_cap: np.ndarray
    approach_first: np.ndarray
    reentry: np.ndarray
    exit_open: np.ndarray
    approach_again: np.ndarray


def _side(offset: np.ndarray, m: float) -> np.ndarray:
    """Index (+x, -x, +y, -y) of the side each landing point ``offset`` (relative to the centre) crossed."""
    axis = np.argmax(np.abs(offset) - m / 2, axis=1)
    positive = offset[np.arange(len(offset)), axis] > 0
    return 2 * axis + (~positive)


def capture(m: float, N: float, centres: np.ndarray, rng, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """(p_cap, approach_first) for basins at ``centres`` (n, 2) in an N x N space."""
    phi, width, u, near, far = rays(m, centres, RAYS)
    edge = (N / 2) / np.maximum(np.abs(np.cos(phi)), np.abs(np.sin(phi)))
    low = np.maximum(far - 1.0, near)
    gauss = 0.5 + np.array([-0.5, 0.5]) / math.sqrt(3.0)
    radius = low[..., None] + gauss * (far - low)[..., None]
    weight = np.repeat(((edge**2 - far**2) / 2 * width[:, None] * (far - low) / 2)[..., None], 2, axis=2)
    n = len(centres)
    pos = (u[:, :, None, :] * radius[..., None] - centres[:, None, None, :]).reshape(-1, 2)
    pos, heading = np.repeat(pos, REPLICAS, axis=0), np.repeat(-u[:, :, None, :], 2, axis=2).reshape(-1, 2)
    heading = np.repeat(heading, REPLICAS, axis=0)
    captured = np.zeros(len(pos), dtype=bool)
    steps = np.zeros(len(pos))
    live = np.arange(len(pos))
    for taken in range(MAX_STEPS):
        if not len(live):
            break
        ahead = np.einsum("ij,ij->i", -pos[live], heading[live]) > 0
        done = live[ahead]
        captured[done] = True
        steps[done] = taken + np.floor(np.linalg.norm(pos[done], axis=1)) + 1
        live = live[~ahead]
        heading[live] = rotate(heading[live], sample_turning(rng, len(live), sigma))
        pos[live] += heading[live]
        live = live[(np.abs(pos[live]) <= m / 2).all(axis=1)]
    w = weight.reshape(n, -1)
    cap = captured.reshape(n, -1, REPLICAS).mean(axis=2)
    walk = (steps * captured).reshape(n, -1, REPLICAS).mean(axis=2)
    total = m**2 + (w * cap).sum(axis=1)
    approach = (m**2 * (S0_COEFFICIENT * m + 0.5) + (w * walk).sum(axis=1)) / total
    return total / N**2, approach


def arrival_escapes(m: float, centres: np.ndarray, rng, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """Landing points (relative to the centre) and headings of SAMPLES escapes per basin; (n, S, 2) each.

    Each walk starts just past the centre (overshoot uniform on [0, 1) steps) heading for the
    global maximum and follows Algorithm 1 inside the basin until a step leaves it.
    """
    n = len(centres)
    heading = np.repeat(unit(-centres), SAMPLES, axis=0)
    pos = rng.uniform(0.0, 1.0, n * SAMPLES)[:, None] * heading
    walks = escape_walks(m, pos, heading, rng, sigma, returns_end=False)
    return walks.exit_pos.reshape(n, SAMPLES, 2), walks.exit_heading.reshape(n, SAMPLES, 2)


def reentry(m: float, centres: np.ndarray, offsets: np.ndarray, headings: np.ndarray, rng, sigma: float,
            max_steps: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Per basin: the probability r_c that an escape comes back, and the mean approach after re-entry; (n,) each.

    The robot turns while its heading disagrees with the gradient to the global maximum, then
    walks straight to it; landing back in the basin is a re-entry. Reaching the goal, or
    ``max_steps`` turning steps, counts as leaving for good.
    """
    n, e = offsets.shape[:2]
    owner = np.repeat(np.arange(n), e)
    pos = (centres[:, None, :] + offsets).reshape(-1, 2)
    heading = headings.reshape(-1, 2).copy()
    back = np.zeros(n * e, dtype=bool)
    approach = np.zeros(n * e)
    live = np.arange(n * e)
    reach = np.arange(1, math.ceil(math.sqrt(2) * m) + 3)
    half = m / 2
    for _ in range(max_steps):
        if not len(live):
            break
        rel = pos[live] - centres[owner[live]]
        inside = (np.abs(rel) <= half).all(axis=1)
        back[live[inside]] = True
        approach[live[inside]] = np.floor(np.linalg.norm(rel[inside], axis=1)) + 1
        live = live[~inside]
        dist = np.linalg.norm(pos[live], axis=1)
        toward = -pos[live] / dist[:, None]
        follow = np.einsum("ij,ij->i", toward, heading[live]) > 0
        ga, dga = live[follow], dist[follow]
        path = pos[ga][:, None, :] + reach[None, :, None] * toward[follow][:, None, :]
        rel = path - centres[owner[ga]][:, None, :]
        hit = (np.abs(rel) <= half).all(axis=2) & (reach[None, :] < dga[:, None])
        first = np.argmax(hit, axis=1)
        back[ga] = hit.any(axis=1)
        approach[ga] = np.floor(np.linalg.norm(rel[np.arange(len(ga)), first], axis=1)) + 1
        live = live[~follow]
        heading[live] = rotate(heading[live], sample_turning(rng, len(live), sigma))
        pos[live] += heading[live]
        live = live[np.linalg.norm(pos[live], axis=1) > 1.0]
    count = back.reshape(n, e).sum(axis=1)
    again = np.where(count > 0, (approach * back).reshape(n, e).sum(axis=1) / np.maximum(count, 1), 0.0)
    return count / e, again


def _open_sides(wedge: np.ndarray, half_cells: int) -> np.ndarray:
    """(n, 4) flags: the neighbour cell across each side is an admissible basin position."""
    nb = wedge[:, None, :] + SIDES[None]
    on_lattice = (np.abs(nb) <= half_cells).all(axis=2)
    return on_lattice & (nb != 0).any(axis=2)


def visit_model(cfg: FieldConfig, sigma: float) -> VisitModel:
    """Evaluate the visit quantities for every admissible cell of a searching space."""
    cells = admissible_cells(cfg)
    wedge, index = np.unique(np.sort(np.abs(cells), axis=1)[:, ::-1], axis=0, return_inverse=True)
    rng = np.random.default_rng(np.random.SeedSequence([ANALYTIC_SEED, cfg.N, cfg.m]))
    parts = []
    for lo in range(0, len(wedge), CELLS_PER_BATCH):
        block = wedge[lo : lo + CELLS_PER_BATCH]
        centres = block * float(cfg.m)
        p_cap, first = capture(cfg.m, cfg.N, centres, rng, sigma)
        offsets, headings = arrival_escapes(cfg.m, centres, rng, sigma)
        back, again = reentry(cfg.m, centres, offsets, headings, rng, sigma)
        sides = _side(offsets.reshape(-1, 2), cfg.m).reshape(len(block), -1)
        exit_open = np.take_along_axis(_open_sides(block, cfg.half_cells), sides, axis=1).mean(axis=1)
        parts.append((p_cap, first, back, exit_open, again))
    p_cap, first, back, exit_open, again = (np.concatenate(col)[index.ravel()] for col in zip(*parts))
    return VisitModel(p_cap=p_cap, approach_first=first, reentry=back, exit_open=exit_open, approach_again=again)
