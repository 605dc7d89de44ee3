"""The search figure of ``run --plot`` for a controller with map layers (FFS: paper Fig. 10): the
whole trajectory, and at a few decisions the controller's layers (drawn by :mod:`.layers`), in a
grid that fits one screen."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .layers import add_colour_bar, drawer_for  # noqa: E402
from .plots import draw_pose_error, draw_trial, localization_of, plan_limits, pose_errors, trial_title  # noqa: E402

#: The figure fits in this many inches at :data:`DPI` (1600 x 950 pixels: one laptop screen).
SCREEN_IN = (16.0, 9.5)
DPI = 100
#: Inches for the legend column, the figure's title, and each panel's title and axis labels.
LEGEND_IN = 2.8
TITLE_IN = 0.5
PANEL_MARGIN_IN = 0.8


def pick_snapshots(snapshots: list[dict], count: int = 3) -> list[dict]:
    """``count`` snapshots spread evenly over the trial (first, middle, last, ...)."""
    if len(snapshots) <= count:
        return snapshots
    idx = np.linspace(0, len(snapshots) - 1, count).round().astype(int)
    return [snapshots[i] for i in idx]


def grid_shape(panels: int, aspect: float, screen: tuple[float, float] = SCREEN_IN):
    """(rows, cols, panel width in inches) that give ``panels`` panels of height/width ``aspect``
    (plus :data:`PANEL_MARGIN_IN` of titles and labels) the largest size within ``screen``."""
    best = None
    for cols in range(1, panels + 1):
        rows = math.ceil(panels / cols)
        width = min(screen[0] / cols, (screen[1] - TITLE_IN) / rows / aspect - PANEL_MARGIN_IN / aspect)
        if best is None or width > best[2] + 1e-9:
            best = (rows, cols, width)
    return best


def plot_search(path: str | Path, plan, arrays: dict, meta: dict, snapshots: list[dict]) -> Path:
    """A PNG: the whole trajectory, and a panel per picked snapshot, in a grid of one screen with
    the legend in a column on the right; with a believed pose that differs from the true one, its
    path too and a last panel of its error. The snapshots' maps are the robot's own, drawn where it
    believed it was."""
    picked = pick_snapshots([s for s in snapshots if drawer_for(s)])
    minx, miny, maxx, maxy = plan.bounds
    aspect = (maxy - miny + 1) / (maxx - minx + 1)
    screen = (SCREEN_IN[0] - LEGEND_IN, SCREEN_IN[1])
    errors = pose_errors(arrays) is not None
    used = 1 + len(picked) + errors
    rows, cols, panel_w = grid_shape(used, aspect, screen)
    size = (panel_w * cols + LEGEND_IN, rows * (panel_w * aspect + PANEL_MARGIN_IN) + TITLE_IN)
    fig, axes = plt.subplots(rows, cols, figsize=size, squeeze=False)
    axes = axes.ravel()
    handles = draw_trial(axes[0], plan, arrays, meta)
    axes[0].set_title("whole trial", fontsize=9)
    drawers = [drawer_for(snap) for snap in picked]
    for ax, snap, drawer in zip(axes[1:], picked, drawers):
        draw_trial(ax, plan, arrays, meta, upto=snap.get("time", np.inf))
        caption = drawer.caption(snap)
        ax.set_title(f"decision {snap['step']} at {snap['time']:.0f} s" + (f": {caption}" if caption else ""),
                     fontsize=9)
    for ax in axes[:1 + len(picked)]:
        plan_limits(ax, plan)
        ax.tick_params(labelsize=7)
    if errors:
        draw_pose_error(axes[used - 1], arrays, localization_of(meta))
    for ax in axes[used:]:
        ax.set_visible(False)
    layer_handles = drawers[0].legend() if drawers else []
    fig.suptitle(trial_title(plan, meta), fontsize=10)
    fig.legend(handles=handles + layer_handles, loc="center right", fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0, 1 - LEGEND_IN / size[0], 1))
    for ax, snap, drawer in zip(axes[1:], picked, drawers):  # after the layout: cells are sized to the axes
        drawer(ax).update(snap)
    w, h = size  # a colour bar (one fixed scale for every panel) at the foot of the legend column
    add_colour_bar(fig, drawers, (1 - (LEGEND_IN - 0.3) / w, 0.6 / h, (LEGEND_IN - 0.6) / w, 0.15 / h))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
