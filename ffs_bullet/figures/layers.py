"""Drawing a controller's state: a small dispatch on what its snapshot contains.

A controller's :meth:`~ffs_bullet.controllers.Controller.snapshot` returns plain data at each
decision (FFS: its line map, compensation lines, discarded and candidate cells, force and aim
point). A *layer drawer* is a class with

- ``keys``: the snapshot keys it needs (it is used for a snapshot that has all of them);
- ``__init__(ax)``: create its (empty) artists on a matplotlib axes, once;
- ``update(snapshot) -> list``: set their data for one decision and return the artists;
- ``clear() -> list``: empty them (a decision without this controller's state);
- ``legend() -> list``: legend handles for what it draws;
- ``caption(snapshot) -> str``: a few words for a panel's title;
- optionally ``scale() -> (ScalarMappable, label)``: the fixed colour scale of what it draws, the
  same on every frame and panel, shown as a colour bar (:func:`add_colour_bar`).

The still panels of ``run --plot`` and the frames of ``run --animate`` both draw through
:func:`drawer_for`, so a new controller gets its pictures by adding its drawer to ``DRAWERS``
(from a module of its own that this one imports), without touching the figure code.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from .belief_plot import BeliefLayers


def _points(snapshot: dict, key: str) -> np.ndarray:
    return np.asarray(snapshot.get(key, []), dtype=float).reshape(-1, 2)


def _segments(snapshot: dict, key: str) -> np.ndarray:
    return np.asarray(snapshot.get(key, []), dtype=float).reshape(-1, 2, 2)


def cell_points(ax, centres: np.ndarray) -> float:
    """The marker size (points) that draws a square of the grid ``centres`` lie on (its spacing
    the smallest step between their x or y coordinates) at ``ax``'s current scale."""
    steps = [np.diff(np.unique(np.round(centres[:, i], 6))) for i in (0, 1)]
    steps = np.concatenate([s[s > 1e-6] for s in steps])
    cell = float(steps.min()) if len(steps) else 0.2
    ax.apply_aspect()
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (cell, 0.0)])
    return max(1.0, abs(x1 - x0) * 72.0 / ax.figure.dpi)


class FFSLayers:
    """FFS (paper Fig. 10): discarded cells D, candidate cells C, the line map L, compensation
    lines B, the force direction G (an arrow from the robot) and the aim point x_m."""

    keys = ("lines", "compensation", "discarded", "candidate", "force")
    ARROW_M = 1.5

    def __init__(self, ax):
        self.ax = ax
        style = dict(marker="s", linestyle="none", markersize=2.2, markeredgewidth=0)
        self.discarded, = ax.plot([], [], color="#b0b0b0", zorder=3, **style)
        self.candidate, = ax.plot([], [], color="#56b456", zorder=3, **style)
        self.lines = LineCollection([], colors="black", linewidths=1.4, zorder=4)
        self.compensation = LineCollection([], colors="#e0301e", linewidths=1.4, zorder=4)
        ax.add_collection(self.lines)
        ax.add_collection(self.compensation)
        self.force, = ax.plot([], [], color="#d62728", linewidth=2.2, zorder=7)
        self.head, = ax.plot([], [], marker=">", color="#d62728", markersize=7, linestyle="none", zorder=7)
        self.target, = ax.plot([], [], "x", color="#d62728", markersize=8, markeredgewidth=2, zorder=7)

    def update(self, snapshot: dict) -> list:
        for artist, key in ((self.discarded, "discarded"), (self.candidate, "candidate")):
            cells = _points(snapshot, key)
            artist.set_data(cells[:, 0], cells[:, 1])
            if len(cells):
                artist.set_markersize(cell_points(self.ax, cells))
        self.lines.set_segments(_segments(snapshot, "lines"))
        self.compensation.set_segments(_segments(snapshot, "compensation"))
        x, y = snapshot["pose"][:2]
        g = np.asarray(snapshot.get("force", [0.0, 0.0]), dtype=float)
        norm = float(np.hypot(*g))
        if norm > 0:
            tip = (x + self.ARROW_M * g[0] / norm, y + self.ARROW_M * g[1] / norm)
            self.force.set_data([x, tip[0]], [y, tip[1]])
            self.head.set_data([tip[0]], [tip[1]])
            self.head.set_marker((3, 0, np.degrees(np.arctan2(g[1], g[0])) - 90))
        else:
            self.force.set_data([], [])
            self.head.set_data([], [])
        target = np.asarray(snapshot.get("target", [np.nan, np.nan]), dtype=float)
        self.target.set_data(*([[target[0]], [target[1]]] if np.isfinite(target).all() else [[], []]))
        return self.artists()

    def clear(self) -> list:
        for artist in (self.discarded, self.candidate, self.force, self.head, self.target):
            artist.set_data([], [])
        self.lines.set_segments([])
        self.compensation.set_segments([])
        return self.artists()

    def artists(self) -> list:
        return [self.discarded, self.candidate, self.lines, self.compensation, self.force, self.head, self.target]

    @staticmethod
    def legend() -> list:
        cell = dict(marker="s", linestyle="none", markersize=5, markeredgewidth=0)
        return [Line2D([], [], color="#b0b0b0", label="D: discarded cells", **cell),
                Line2D([], [], color="#56b456", label="C: candidate cells", **cell),
                Line2D([], [], color="black", linewidth=1.4, label="L: line map"),
                Line2D([], [], color="#e0301e", linewidth=1.4, label="B: compensation lines"),
                Line2D([], [], color="#d62728", linewidth=2.2, marker=">", markersize=6, label="G: force direction"),
                Line2D([], [], color="#d62728", marker="x", linestyle="none", markersize=7, markeredgewidth=2,
                       label="x_m: aim point")]

    @staticmethod
    def caption(snapshot: dict) -> str:
        d_hat = snapshot.get("d_hat")
        return f"d_hat {d_hat:.2f} m" if d_hat is not None and np.isfinite(d_hat) else ""


#: Layer drawers, tried in order; the first whose keys a snapshot has draws it.
DRAWERS: list[type] = [BeliefLayers, FFSLayers]


def add_colour_bar(fig, drawers, box: tuple | None = None, **where):
    """A horizontal colour bar for the first of ``drawers`` (classes) that has a colour scale: in
    ``box`` (left, bottom, width, height; fractions of ``fig``), or placed by ``where`` (matplotlib's
    ``ax=`` and ``location="bottom"``); None when no drawer has a scale."""
    scale = next((d.scale() for d in drawers if hasattr(d, "scale")), None)
    if scale is None:
        return None
    mappable, label = scale
    if box is not None:
        where = {"cax": fig.add_axes(box), "orientation": "horizontal"}
    bar = fig.colorbar(mappable, **where)
    bar.set_label(label, fontsize=7)
    bar.ax.tick_params(labelsize=6)
    return bar


def drawer_for(snapshot: dict | None):
    """The drawer class for ``snapshot`` (None when no drawer knows its keys)."""
    if not snapshot:
        return None
    return next((d for d in DRAWERS if all(k in snapshot for k in d.keys)), None)
