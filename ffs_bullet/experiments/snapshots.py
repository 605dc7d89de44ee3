"""The FFS figure (paper Fig. 10): the trajectory, and at a few steps the robot's line map L,
compensation lines B, discarded cells D, candidate cells C and the force direction G."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plots import draw_estimate, draw_plan, draw_pose_error, localization_of, pose_errors  # noqa: E402


def pick_snapshots(snapshots: list[dict], count: int = 3) -> list[dict]:
    """``count`` snapshots spread evenly over the trial (first, middle, last, ...)."""
    if len(snapshots) <= count:
        return snapshots
    idx = np.linspace(0, len(snapshots) - 1, count).round().astype(int)
    return [snapshots[i] for i in idx]


def draw_snapshot(ax, snap: dict, cell_size: float = 0.2) -> None:
    """One snapshot's map and force on ``ax``."""
    for key, colour, size in (("discarded", "#b0b0b0", 4), ("candidate", "#7fc97f", 4)):
        cells = np.asarray(snap.get(key, []), dtype=float).reshape(-1, 2)
        if len(cells):
            ax.scatter(cells[:, 0], cells[:, 1], s=size, marker="s", color=colour, linewidths=0, zorder=3,
                       label=f"{'D' if key == 'discarded' else 'C'} ({len(cells)} cells)")
    for key, colour, label in (("lines", "black", "line map L"), ("compensation", "red", "compensation B")):
        segs = np.asarray(snap.get(key, []), dtype=float).reshape(-1, 4)
        for i, (x0, y0, x1, y1) in enumerate(segs):
            ax.plot([x0, x1], [y0, y1], color=colour, linewidth=1.4, zorder=4, label=label if i == 0 else None)
    x, y = snap["pose"][:2]
    g = np.asarray(snap.get("force", [0, 0]), dtype=float)
    ax.plot(x, y, "o", color="#1f5fbf", markersize=6, zorder=6)
    if g.any():
        ax.annotate("", xy=(x + 1.5 * g[0], y + 1.5 * g[1]), xytext=(x, y), zorder=7,
                    arrowprops={"arrowstyle": "->", "color": "#d62728", "linewidth": 2})
    target = np.asarray(snap.get("target", [np.nan, np.nan]), dtype=float)
    if np.isfinite(target).all():
        ax.plot(*target, "x", color="#d62728", markersize=8, zorder=7, label="x_m")


def plot_search(path: str | Path, plan, arrays: dict, meta: dict, snapshots: list[dict]) -> Path:
    """A PNG: the whole trajectory on top, and one panel per picked snapshot below; with a
    believed pose that differs from the true one, its path too and a last panel of its error.
    The snapshots' maps are the robot's own, drawn where it believed it was."""
    picked = pick_snapshots(snapshots)
    minx, miny, maxx, maxy = plan.bounds
    aspect = (maxy - miny + 1) / (maxx - minx + 1)
    width = 11.0
    panel_h = max(2.5, width * aspect)
    errors = pose_errors(arrays) is not None
    heights = [panel_h] * (1 + len(picked)) + ([2.2] if errors else [])
    fig, axes = plt.subplots(len(heights), 1, figsize=(width, sum(heights) + 0.6),
                             gridspec_kw={"height_ratios": heights})
    axes = list(np.atleast_1d(axes))
    err_ax = axes.pop() if errors else None
    result = meta.get("result", {})
    src = plan.source(meta["spec"]["source"])
    ax = axes[0]
    draw_plan(ax, plan)
    ax.plot(arrays["x"], arrays["y"], color="#1f5fbf", linewidth=1.3, zorder=4, label="trajectory")
    draw_estimate(ax, arrays)
    if errors:
        ax.legend(loc="upper left", fontsize=7)
    ax.plot(*result.get("start", [arrays["x"][0], arrays["y"][0]])[:2], "o", color="green", markersize=8, zorder=6)
    ax.add_patch(plt.Circle(src.position, 0.6096, fill=False, color="crimson", linestyle="--", zorder=6))
    ax.set_title(f"{plan.name}, source {src.name}, {meta['spec']['controller']} (seed {meta['spec']['seed']}): "
                 f"{result.get('reason', '?')}, cost indicator {result.get('cost_indicator', float('nan')):.2f}",
                 fontsize=10)
    t = arrays["t"]
    for ax, snap in zip(axes[1:], picked):
        draw_plan(ax, plan, free_space=False)
        upto = t <= snap.get("time", np.inf)
        ax.plot(arrays["x"][upto], arrays["y"][upto], color="#1f5fbf", linewidth=1.0, zorder=5)
        if errors:
            ax.plot(arrays["est_x"][upto], arrays["est_y"][upto], color="#e08a1e", linewidth=0.9, linestyle="--",
                    zorder=5)
        draw_snapshot(ax, snap)
        ax.set_title(f"step {snap['step']}: d_hat {snap.get('d_hat', float('nan')):.2f} m", fontsize=9)
        ax.legend(loc="upper left", fontsize=7, markerscale=2, ncol=3)
    for ax in axes:
        ax.set_xlim(minx - 0.5, maxx + 0.5)
        ax.set_ylim(miny - 0.5, maxy + 0.5)
    if errors:
        draw_pose_error(err_ax, arrays, localization_of(meta))
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
