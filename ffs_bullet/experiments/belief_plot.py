"""Panels of the belief searcher's figure: the belief over the source as a heat map, the robot's
line map, its planned path and target at one decision (``bayes`` snapshots)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm


def is_belief(snap: dict) -> bool:
    """Whether a snapshot is the belief searcher's."""
    return "belief" in snap


def draw_belief(ax, snap: dict) -> None:
    """One snapshot's belief (log colour scale over four decades below its peak), map and plan on ``ax``."""
    belief = np.asarray(snap["belief"], dtype=float)
    size = float(snap["cell_size"])
    x0, y0 = snap["origin"]
    ni, nj = belief.shape
    top = float(belief.max())
    if top > 0:
        shown = np.ma.masked_less(belief, top * 1e-4)
        ax.imshow(shown.T, origin="lower", extent=(x0, x0 + ni * size, y0, y0 + nj * size), cmap="magma_r",
                  norm=LogNorm(vmin=top * 1e-4, vmax=top), interpolation="nearest", zorder=2, alpha=0.85)
    segs = np.asarray(snap.get("lines", []), dtype=float).reshape(-1, 4)
    for i, (a, b, c, d) in enumerate(segs):
        ax.plot([a, c], [b, d], color="black", linewidth=1.4, zorder=4, label="line map L" if i == 0 else None)
    path = np.asarray(snap.get("path", []), dtype=float).reshape(-1, 2)
    if len(path):
        ax.plot(path[:, 0], path[:, 1], color="#2ca02c", linewidth=1.2, linestyle="--", zorder=6, label="planned path")
    x, y = snap["pose"][:2]
    ax.plot(x, y, "o", color="#1f5fbf", markersize=6, zorder=7)
    target = np.asarray(snap.get("target", [np.nan, np.nan]), dtype=float)
    if np.isfinite(target).all():
        ax.plot(*target, "x", color="#d62728", markersize=8, zorder=7, label=f"target ({snap.get('mode', '')})")


def belief_title(snap: dict) -> str:
    """A panel's caption: the decision, the belief's entropy and its best capture mass."""
    return (f"step {snap['step']}: {snap.get('mode', '')}, entropy {snap.get('entropy', float('nan')):.2f} nats, "
            f"best capture {snap.get('capture', float('nan')):.2f}, exponent {snap.get('exponent', float('nan')):.2f}")
