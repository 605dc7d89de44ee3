"""Figures of floor plans and trajectories (matplotlib, headless Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402

from ..world import FloorPlan  # noqa: E402

MATERIAL_COLOURS = {"concrete": "#555555", "brick": "#9c4a2f", "drywall": "#a0a0a0", "glass": "#58a6d6",
                    "wood": "#b5853a", "metal": "#2b2b6b"}


def fill_geometry(ax, geom, **style) -> None:
    """Fill a shapely (Multi)Polygon, holes included, on ``ax``."""
    for poly in getattr(geom, "geoms", [geom]):
        if poly.is_empty or poly.geom_type != "Polygon":
            continue
        vertices, codes = [], []
        for ring in [poly.exterior, *poly.interiors]:
            xy = np.asarray(ring.coords)
            vertices.append(xy)
            codes.append([MplPath.MOVETO] + [MplPath.LINETO] * (len(xy) - 2) + [MplPath.CLOSEPOLY])
        path = MplPath(np.concatenate(vertices), np.concatenate(codes))
        ax.add_patch(PathPatch(path, linewidth=0, **style))


def draw_plan(ax, plan: FloorPlan, *, sources: bool = True, free_space: bool = True) -> None:
    """Walls (coloured by material), the free space and the sources on ``ax`` (axes in m)."""
    if free_space:
        fill_geometry(ax, plan.free_space, color="#f4f1e8", zorder=0)
    fill_geometry(ax, plan.wall_area, color="#cfcfcf", zorder=1)
    for w in plan.walls:
        ax.plot([w.start[0], w.end[0]], [w.start[1], w.end[1]], color=MATERIAL_COLOURS[w.material],
                linewidth=1.2, zorder=2, solid_capstyle="butt")
    if sources:
        for s in plan.sources:
            ax.plot(*s.position, marker="*", color="crimson", markersize=11, zorder=6)
            ax.annotate(s.name, s.position, xytext=(4, 4), textcoords="offset points", color="crimson", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def pose_errors(arrays: dict) -> tuple[np.ndarray, np.ndarray] | None:
    """Per tick, the believed pose's position error (m) and heading error (rad), or None when
    the trajectory has no believed pose or it never left the true one."""
    if "est_x" not in arrays or not len(arrays["x"]):
        return None
    position = np.hypot(arrays["est_x"] - arrays["x"], arrays["est_y"] - arrays["y"])
    heading = np.abs((arrays["est_yaw"] - arrays["yaw"] + np.pi) % (2 * np.pi) - np.pi)
    return (position, heading) if position.any() or heading.any() else None


def draw_estimate(ax, arrays: dict) -> None:
    """The believed path beside the true one (where they differ)."""
    if pose_errors(arrays) is not None:
        ax.plot(arrays["est_x"], arrays["est_y"], color="#e08a1e", linewidth=1.0, linestyle="--", zorder=4,
                label="believed path")


def draw_pose_error(ax, arrays: dict, localization: str = "") -> None:
    """The believed pose's position error (cm, left axis) and heading error (degrees, right
    axis) over the trial's time (s)."""
    position, heading = pose_errors(arrays)
    t = arrays["t"]
    ax.plot(t, 100 * position, color="#1f5fbf", linewidth=1.0, label="position error")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("position error (cm)", color="#1f5fbf")
    ax.set_xlim(t[0], t[-1])
    ax.set_ylim(bottom=0)
    twin = ax.twinx()
    twin.plot(t, np.degrees(heading), color="#d62728", linewidth=0.8, alpha=0.8, label="heading error")
    twin.set_ylabel("heading error (deg)", color="#d62728")
    twin.set_ylim(bottom=0)
    ax.set_title(f"pose error ({localization}): position p95 {100 * np.percentile(position, 95):.1f} cm, "
                 f"heading p95 {np.degrees(np.percentile(heading, 95)):.2f} deg".replace(" ()", ""), fontsize=9)


def plot_trajectory(path: str | Path, plan: FloorPlan, arrays: dict, meta: dict, title: str | None = None) -> Path:
    """A PNG of the plan with the trajectory, the start, the decisions and the source; with a
    believed pose that differs from the true one, its path too and a panel of its error."""
    minx, miny, maxx, maxy = plan.bounds
    width = max(6.0, min(14.0, (maxx - minx) / 2.5))
    height = max(3.5, min(12.0, width * (maxy - miny) / max(maxx - minx, 1e-6) + 1.2))
    errors = pose_errors(arrays) is not None
    if errors:
        fig, (ax, err_ax) = plt.subplots(2, 1, figsize=(width, height + 2.2),
                                         gridspec_kw={"height_ratios": [height, 2.2]})
    else:
        fig, ax = plt.subplots(figsize=(width, height))
    draw_plan(ax, plan)
    ax.plot(arrays["x"], arrays["y"], color="#1f5fbf", linewidth=1.3, zorder=4, label="trajectory")
    draw_estimate(ax, arrays)
    if len(arrays.get("decision_x", [])):
        ax.plot(arrays["decision_x"], arrays["decision_y"], ".", color="#1f5fbf", markersize=3, zorder=5)
    result = meta.get("result", {})
    start = result.get("start") or [arrays["x"][0], arrays["y"][0]]
    ax.plot(start[0], start[1], "o", color="green", markersize=8, zorder=6, label="start")
    src = plan.source(meta["spec"]["source"])
    ax.add_patch(plt.Circle(src.position, 0.6096, fill=False, color="crimson", linestyle="--", zorder=6))
    if title is None:
        ci = result.get("cost_indicator", float("nan"))
        title = (f"{plan.name}, source {src.name}, {meta['spec']['controller']} (seed {meta['spec']['seed']}): "
                 f"{result.get('reason', '?')}, cost indicator {ci:.2f}")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="best", fontsize=8)
    ax.set_xlim(minx - 0.5, maxx + 0.5)
    ax.set_ylim(miny - 0.5, maxy + 0.5)
    if errors:
        draw_pose_error(err_ax, arrays, localization_of(meta))
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path



def localization_of(meta: dict) -> str:
    """The localization a trajectory file's trial ran with ('truth' for files from before the setting)."""
    return meta.get("result", {}).get("localization") or meta.get("settings", {}).get("localization", {}).get(
        "mode", "truth")
