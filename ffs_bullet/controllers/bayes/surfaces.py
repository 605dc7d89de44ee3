"""Walls the laser saw but did not map as lines: the cells of S_k's boundary along seen surfaces.

A wall seen at grazing incidence a few metres from the robot returns hits too sparse to make a
line of L_k (the breakpoint rule breaks them apart), yet every scan's free polygon runs along it
and the mapping layer marks it as a seen surface (:meth:`~ffs_bullet.mapping.LineMap.on_seen_surface`).
Without it, the unseen space behind a corridor's walls is reachable through them, and the belief
holds much of its mass there. To the belief's grid such a stretch closes the way as a line does.

Only S_k's boundary counts, so a surface seen once across a doorway stops counting once a later
view sees through the doorway and S_k grows past it. Stretches within the mapping layer's
``explain_distance`` of a line are left to the lines' own cells (:func:`~.grid.line_cells`), runs
shorter than ``MIN_RUN_M`` are left out (the short faces of a doorway's jambs would narrow it by a
cell each), and a cell is closed only by at least ``END_SLACK`` (:mod:`.grid`) of a cell of such boundary, so that
a run's end that just crosses into a cell does not close it (as a line's end does not).
"""

from __future__ import annotations

import numpy as np

from ...mapping.cells import cut_segments
from ...mapping.geometry import boundary_edges
from ...vectors import nearest_segment_distance

#: Least length (m) of a run of seen-surface boundary that closes cells.
MIN_RUN_M = 0.5
#: Pieces the boundary is cut into, as a fraction of a cell.
PIECE = 0.25


def surface_cells(window, line_map, slack: float) -> np.ndarray:
    """Flat mask of the cells of ``window`` (a :class:`~.grid.Window`) that S_k's boundary along
    seen surfaces off the lines closes (module docstring), from a
    :class:`~ffs_bullet.mapping.LineMap`; ``slack`` is the least length of it, in cells, that
    closes a cell."""
    out = np.zeros(window.count, dtype=bool)
    area = line_map.detected
    if area.is_empty:
        return out
    edges, ring = boundary_edges(area)
    mid, piece, edge = cut_segments(edges, PIECE * window.size)
    kept = line_map.on_seen_surface(mid)
    lines = line_map.lines
    if len(lines) and kept.any():
        kept[kept] = nearest_segment_distance(mid[kept], lines) > line_map.config.explain_distance
    if not kept.any():
        return out
    label = _runs(kept, ring[edge])
    run_length = np.bincount(label[kept], weights=piece[kept], minlength=label.max() + 1)
    kept &= run_length[label] >= MIN_RUN_M
    at = window.cell_of(mid[kept])
    inside = at >= 0
    per_cell = np.bincount(at[inside], weights=piece[kept][inside], minlength=window.count)
    return per_cell >= slack * window.size


def _runs(kept: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """A label per piece: consecutive ``kept`` pieces of one ring share theirs, and a run that
    reaches a ring's last piece joins the one that starts at its first (rings are closed)."""
    new = np.ones(len(kept), dtype=bool)
    new[1:] = ~(kept[1:] & kept[:-1] & (ring[1:] == ring[:-1]))
    label = np.cumsum(new) - 1
    first = np.flatnonzero(np.r_[True, ring[1:] != ring[:-1]])
    last = np.r_[first[1:] - 1, len(ring) - 1]
    for a, b in zip(first, last):
        if b > a and kept[a] and kept[b] and label[a] != label[b]:
            label[label == label[b]] = label[a]
    return label
