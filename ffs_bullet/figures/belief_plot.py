"""Drawing the belief searcher's state (``bayes`` snapshots): the belief over the source as a heat
map, the robot's line map, its planned path and its target at one decision.

:class:`BeliefLayers` is a layer drawer (see :mod:`ffs_bullet.figures.layers`), so the still
panels of ``run --plot`` and the frames of ``run --animate`` show it the same way.
"""

from __future__ import annotations

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D

#: The heat map's fixed colour scale: a cell's probability of holding the source, from this
#: floor (cells below it are left blank) to 1, the same on every frame, panel and trial.
BELIEF_RANGE = (1e-6, 1.0)
CMAP = "magma_r"


class BeliefLayers:
    """The belief (a cell's probability on the fixed log scale :data:`BELIEF_RANGE`), the line
    map L, the planned path and the target."""

    keys = ("belief", "origin", "cell_size")

    def __init__(self, ax):
        self.ax = ax
        self.image = ax.imshow(np.ma.masked_all((1, 1)), origin="lower", extent=(0, 1, 0, 1), cmap=CMAP,
                               norm=LogNorm(*BELIEF_RANGE), interpolation="nearest", zorder=2, alpha=0.85)
        self.image.set_visible(False)
        self.lines = LineCollection([], colors="black", linewidths=1.4, zorder=4)
        ax.add_collection(self.lines)
        self.path, = ax.plot([], [], color="#2ca02c", linewidth=1.2, linestyle="--", zorder=6)
        self.target, = ax.plot([], [], "x", color="#d62728", markersize=8, markeredgewidth=2, zorder=7)

    def update(self, snapshot: dict) -> list:
        belief = np.asarray(snapshot["belief"], dtype=float)
        size = float(snapshot["cell_size"])
        x0, y0 = snapshot["origin"]
        shown = belief.size and float(belief.max()) >= BELIEF_RANGE[0]
        if shown:
            self.image.set_data(np.ma.masked_less(belief, BELIEF_RANGE[0]).T)
            self.image.set_extent((x0, x0 + belief.shape[0] * size, y0, y0 + belief.shape[1] * size))
        self.image.set_visible(bool(shown))
        self.lines.set_segments(np.asarray(snapshot.get("lines", []), dtype=float).reshape(-1, 2, 2))
        path = np.asarray(snapshot.get("path", []), dtype=float).reshape(-1, 2)
        self.path.set_data(path[:, 0], path[:, 1])
        target = np.asarray(snapshot.get("target", [np.nan, np.nan]), dtype=float)
        self.target.set_data(*([[target[0]], [target[1]]] if np.isfinite(target).all() else [[], []]))
        return self.artists()

    def clear(self) -> list:
        self.image.set_visible(False)
        self.lines.set_segments([])
        self.path.set_data([], [])
        self.target.set_data([], [])
        return self.artists()

    def artists(self) -> list:
        return [self.image, self.lines, self.path, self.target]

    @staticmethod
    def legend() -> list:
        return [Line2D([], [], color="#8c2981", marker="s", linestyle="none", markersize=6,
                       label="belief (log scale)"),
                Line2D([], [], color="black", linewidth=1.4, label="L: line map"),
                Line2D([], [], color="#2ca02c", linewidth=1.2, linestyle="--", label="planned path"),
                Line2D([], [], color="#d62728", marker="x", linestyle="none", markersize=7, markeredgewidth=2,
                       label="target")]

    @staticmethod
    def scale():
        return ScalarMappable(norm=LogNorm(*BELIEF_RANGE), cmap=CMAP), "belief: probability of a cell"

    @staticmethod
    def caption(snapshot: dict) -> str:
        parts = [snapshot.get("mode", "")]
        for key, label in (("entropy", "entropy {:.2f} nats"), ("capture", "capture {:.2f}")):
            value = snapshot.get(key)
            if value is not None and np.isfinite(value):
                parts.append(label.format(value))
        return ", ".join(p for p in parts if p)
