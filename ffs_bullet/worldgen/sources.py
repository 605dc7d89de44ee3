"""Where the transmitters go: in rooms and corridors, at least one hidden from most of the plan.

The free space is sampled on a regular grid (``GRID_M``) inside the spaces, away from walls and
blocks. A point's *visible share* is the fraction of those samples that see it, a sight line
being blocked when it crosses a wall's centre line (:func:`ffs_bullet.mapping.visible`). A
source is *hidden* when its visible share is below ``HIDDEN_SHARE``: out of line of sight from
most of the free space.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString
from shapely.ops import unary_union

from ..mapping import visible
from .layout import Layout, WallSpec

#: Spacing (m) of the free-space samples.
GRID_M = 0.5
#: A source is hidden when fewer than this share of the free-space samples see it.
HIDDEN_SHARE = 0.5
#: Sources keep this far (cm) from their space's boundary line and from blocks.
SOURCE_INSET_CM = 60
#: Free-space samples keep this far (cm) from boundary lines and blocks.
SAMPLE_INSET_CM = 35
#: Candidate points drawn per eligible space.
CANDIDATES_PER_SPACE = 4
#: Sources are at least this far apart (m).
MIN_SEPARATION_M = 4.0


@dataclass(frozen=True)
class Slot:
    """One source to place: in a space whose role is in ``roles``; ``hidden`` asks for a visible
    share below ``HIDDEN_SHARE``."""

    roles: tuple[str, ...]
    hidden: bool = False


@dataclass(frozen=True)
class PlacedSource:
    name: str
    position: tuple[float, float]  # m
    space: str  # the role of the space it is in
    visible_share: float


def _segments_m(specs: list[WallSpec]) -> np.ndarray:
    return np.array([[*s.start, *s.end] for s in specs], dtype=float).reshape(-1, 4) / 100.0


def _block_zone(specs: list[WallSpec], margin_cm: int):
    blocks = [LineString([s.start, s.end]).buffer(s.thickness / 2 + margin_cm, cap_style="square")
              for s in specs if s.role == "block"]
    return unary_union(blocks) if blocks else None


def _outside(zone, pts_cm: np.ndarray) -> np.ndarray:
    if zone is None or not len(pts_cm):
        return np.ones(len(pts_cm), dtype=bool)
    return ~shapely.contains_xy(zone, pts_cm[:, 0], pts_cm[:, 1])


def free_samples(layout: Layout, specs: list[WallSpec]) -> np.ndarray:
    """Grid points (m, (n, 2)) in the spaces, ``SAMPLE_INSET_CM`` from their sides and blocks."""
    step = round(GRID_M * 100)
    pts = []
    for s in layout.spaces:
        b = s.box
        xs = np.arange(-(-(b.x0 + SAMPLE_INSET_CM) // step) * step, b.x1 - SAMPLE_INSET_CM + 1, step)
        ys = np.arange(-(-(b.y0 + SAMPLE_INSET_CM) // step) * step, b.y1 - SAMPLE_INSET_CM + 1, step)
        if len(xs) and len(ys):
            gx, gy = np.meshgrid(xs, ys)
            pts.append(np.column_stack([gx.ravel(), gy.ravel()]))
    grid = np.vstack(pts).astype(float) if pts else np.empty((0, 2))
    grid = grid[_outside(_block_zone(specs, SAMPLE_INSET_CM), grid)]
    return grid / 100.0


def visible_share(point_m, samples_m: np.ndarray, segments_m: np.ndarray) -> float:
    """Fraction of ``samples_m`` that see ``point_m`` (wall centre lines block sight)."""
    return float(visible(np.asarray(point_m, dtype=float), samples_m, segments_m).mean()) if len(samples_m) else 0.0


def place_sources(layout: Layout, specs: list[WallSpec], slots: tuple[Slot, ...],
                  rng: np.random.Generator) -> list[PlacedSource] | None:
    """Sources ``A, B, ...`` for ``slots`` in order, or None when a slot cannot be filled."""
    samples = free_samples(layout, specs)
    segments = _segments_m(specs)
    zone = _block_zone(specs, SOURCE_INSET_CM)
    candidates = []  # (space index, point m)
    for i, s in enumerate(layout.spaces):
        b = s.box
        if b.width <= 2 * SOURCE_INSET_CM or b.height <= 2 * SOURCE_INSET_CM:
            continue
        xs = 5 * rng.integers((b.x0 + SOURCE_INSET_CM) // 5 + 1, (b.x1 - SOURCE_INSET_CM) // 5, CANDIDATES_PER_SPACE)
        ys = 5 * rng.integers((b.y0 + SOURCE_INSET_CM) // 5 + 1, (b.y1 - SOURCE_INSET_CM) // 5, CANDIDATES_PER_SPACE)
        pts = np.column_stack([xs, ys]).astype(float)
        for p in pts[_outside(zone, pts)]:
            candidates.append((i, p / 100.0))
    shares: dict[int, float] = {}
    placed: list[PlacedSource] = []
    used: set[int] = set()
    for n, slot in enumerate(slots):
        ok = []
        for k, (i, p) in enumerate(candidates):
            role = layout.spaces[i].role
            if role not in slot.roles or i in used:
                continue
            if any(np.hypot(*(p - np.array(q.position))) < MIN_SEPARATION_M for q in placed):
                continue
            if slot.hidden:
                if k not in shares:
                    shares[k] = visible_share(p, samples, segments)
                if shares[k] >= HIDDEN_SHARE:
                    continue
            ok.append(k)
        if not ok:
            return None
        k = ok[int(rng.integers(len(ok)))]
        i, p = candidates[k]
        share = shares[k] if k in shares else visible_share(p, samples, segments)
        used.add(i)
        placed.append(PlacedSource(chr(ord("A") + n), (float(p[0]), float(p[1])), layout.spaces[i].role, share))
    return placed
