"""Seeded draws shared by the generators: lengths on a 5 cm grid, choices, and a building's style.

Every draw comes from one ``numpy.random.Generator`` per (kind, seed), so a world depends on
nothing but its kind, its seed and the generator's code.
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from .layout import Style

#: Lengths are drawn on this grid (cm).
GRID_CM = 5


def generator(kind: str, seed: int) -> np.random.Generator:
    """The generator of one (kind, seed): ``SeedSequence([crc32(kind), seed])``."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([zlib.crc32(kind.encode()), int(seed)])))


def cm(rng: np.random.Generator, lo_m: float, hi_m: float) -> int:
    """A length drawn uniformly from the 5 cm grid points in [lo_m, hi_m] metres, in centimetres."""
    lo, hi = math.ceil(round(lo_m * 100 / GRID_CM, 6)), math.floor(round(hi_m * 100 / GRID_CM, 6))
    return GRID_CM * int(rng.integers(lo, hi + 1))


def chance(rng: np.random.Generator, p: float) -> bool:
    return bool(rng.random() < p)


def pick(rng: np.random.Generator, options, weights=None):
    """One of ``options`` (a sequence), with optional weights."""
    p = None if weights is None else np.asarray(weights, dtype=float) / np.sum(weights)
    return options[int(rng.choice(len(options), p=p))]


def draw_style(rng: np.random.Generator) -> Style:
    """Materials by role: a concrete or brick shell (0.25-0.30 m), drywall (sometimes brick)
    toward unmodelled offices, drywall partitions (0.10-0.14 m), wooden or metal door frames and
    closed doors."""
    shell = pick(rng, ("concrete", "brick"), (0.6, 0.4))
    inner = pick(rng, ("drywall", "brick"), (0.8, 0.2))
    return Style(shell=shell, shell_t=int(pick(rng, (25, 30))),
                 inner=inner, inner_t=int(pick(rng, (12, 15)) if inner == "drywall" else pick(rng, (15, 20))),
                 partition_t=int(pick(rng, (10, 12, 14))),
                 frame=pick(rng, ("wood", "metal"), (0.6, 0.4)),
                 leaf=pick(rng, ("wood", "metal"), (0.6, 0.4)))
