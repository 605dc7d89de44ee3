"""Figures of floor plans and trajectories (matplotlib, headless Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402

from ..motion.driver import MotionConfig  # noqa: E402
from ..world import SUCCESS_RADIUS_M, FloorPlan  # noqa: E402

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


#: A robot closer than its radius plus this to a wall is drawn as touching it (m).
CONTACT_TOLERANCE_M = 0.01
ESTIMATE_COLOUR = "#e08a1e"


def wall_contacts(plan: FloorPlan, arrays: dict, robot_radius: float) -> np.ndarray:
    """Where the robot started touching a wall, from the trajectory and the walls' geometry:
    the ticks at which its centre comes within ``robot_radius`` (+ 1 cm) of a wall after being
    farther; an ``(n, 2)`` array (m)."""
    import shapely

    xy = np.column_stack([arrays["x"], arrays["y"]])
    if not len(xy):
        return np.empty((0, 2))
    near = shapely.distance(plan.wall_area, shapely.points(xy)) <= robot_radius + CONTACT_TOLERANCE_M
    starts = near & ~np.concatenate([[False], near[:-1]])
    return xy[starts]


def pose_errors(arrays: dict) -> tuple[np.ndarray, np.ndarray] | None:
    """Per tick, the believed pose's position error (m) and heading error (rad), or None when
    the trajectory has no believed pose or it never left the true one."""
    if "est_x" not in arrays or not len(arrays["x"]):
        return None
    position = np.hypot(arrays["est_x"] - arrays["x"], arrays["est_y"] - arrays["y"])
    heading = np.abs((arrays["est_yaw"] - arrays["yaw"] + np.pi) % (2 * np.pi) - np.pi)
    return (position, heading) if position.any() or heading.any() else None


def draw_trial(ax, plan: FloorPlan, arrays: dict, meta: dict, *, upto: float | None = None) -> list:
    """The plan, the trajectory (up to sim time ``upto``) and the believed path where it differs,
    the start, the source with its success radius and the wall contacts on ``ax``; the legend
    handles for all of it."""
    from matplotlib.lines import Line2D

    draw_plan(ax, plan, sources=False)
    keep = arrays["t"] <= upto if upto is not None else slice(None)
    ax.plot(arrays["x"][keep], arrays["y"][keep], color="#1f5fbf", linewidth=1.3, zorder=4)
    estimated = pose_errors(arrays) is not None
    if estimated:
        ax.plot(arrays["est_x"][keep], arrays["est_y"][keep], color=ESTIMATE_COLOUR, linewidth=1.0,
                linestyle="--", zorder=4)
    result = meta.get("result", {})
    start = (result.get("start") or [arrays["x"][0], arrays["y"][0]])[:2]
    ax.plot(*start, "o", color="green", markersize=8, zorder=6)
    src = plan.source(meta["spec"]["source"])
    ax.plot(*src.position, marker="*", color="crimson", markersize=12, zorder=6, linestyle="none")
    ax.add_patch(plt.Circle(src.position, SUCCESS_RADIUS_M, fill=False, color="crimson", linestyle="--", zorder=6))
    contacts = wall_contacts(plan, arrays, robot_radius(meta))
    if upto is None and len(contacts):
        ax.plot(contacts[:, 0], contacts[:, 1], "x", color="#ff7f0e", markersize=7, markeredgewidth=2, zorder=7)
    handles = [Line2D([], [], color="#1f5fbf", linewidth=1.3, label="trajectory")]
    if estimated:
        handles.append(Line2D([], [], color=ESTIMATE_COLOUR, linewidth=1.0, linestyle="--",
                              label=f"believed path ({localization_of(meta)})"))
    handles += [Line2D([], [], marker="o", color="green", linestyle="none", markersize=7, label="start"),
                Line2D([], [], marker="*", color="crimson", linestyle="none", markersize=10,
                       label=f"source {src.name}"),
                Line2D([], [], color="crimson", linestyle="--", label=f"success radius {SUCCESS_RADIUS_M} m")]
    if upto is None:
        handles.append(Line2D([], [], marker="x", color="#ff7f0e", linestyle="none", markersize=7, markeredgewidth=2,
                              label=f"collisions: {result.get('collisions', '?')}"))
    for material in sorted({w.material for w in plan.walls}):
        handles.append(Line2D([], [], color=MATERIAL_COLOURS[material], linewidth=3, label=f"{material} wall"))
    return handles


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


def localization_of(meta: dict) -> str:
    """The localization a trajectory file's trial ran with ('truth' for files from before the setting)."""
    return meta.get("result", {}).get("localization") or meta.get("settings", {}).get("localization", {}).get(
        "mode", "truth")


def robot_radius(meta: dict) -> float:
    """The robot's footprint radius (m) in a trajectory's metadata (its motion settings)."""
    return meta.get("settings", {}).get("motion", {}).get("robot_radius", MotionConfig().robot_radius)


def trial_title(plan: FloorPlan, meta: dict, outcome: bool = True) -> str:
    """World, source, controller, seed and trial; with ``outcome``, the reason the trial ended and
    its cost indicator too."""
    result, spec = meta.get("result", {}), meta["spec"]
    title = f"{plan.name}, source {spec['source']}, {spec['controller']} (seed {spec['seed']}, trial " \
            f"{spec.get('trial', 0)})"
    if not outcome:
        return title
    ci = result.get("cost_indicator")
    ci = float("nan") if ci is None else ci
    return f"{title}: {result.get('reason', '?')}, cost indicator {ci:.2f}"


def plan_limits(ax, plan: FloorPlan) -> None:
    minx, miny, maxx, maxy = plan.bounds
    ax.set_xlim(minx - 0.5, maxx + 0.5)
    ax.set_ylim(miny - 0.5, maxy + 0.5)


def plot_trajectory(path: str | Path, plan: FloorPlan, arrays: dict, meta: dict, title: str | None = None) -> Path:
    """A PNG of the plan with the trajectory, the start, the source and its success radius, the
    wall contacts, and a legend (walls by material) beside the plan; with a believed pose that
    differs from the true one, its path too and a panel of its error below."""
    minx, miny, maxx, maxy = plan.bounds
    width = max(6.0, min(12.0, (maxx - minx) / 2.5))
    height = max(3.0, min(9.0, width * (maxy - miny) / max(maxx - minx, 1e-6) + 1.0))
    errors = pose_errors(arrays) is not None
    if errors:
        fig, (ax, err_ax) = plt.subplots(2, 1, figsize=(width + 3.2, height + 2.2),
                                         gridspec_kw={"height_ratios": [height, 2.2]})
    else:
        fig, ax = plt.subplots(figsize=(width + 3.2, height))
    handles = draw_trial(ax, plan, arrays, meta)
    if len(arrays.get("decision_x", [])):
        ax.plot(arrays["decision_x"], arrays["decision_y"], ".", color="#1f5fbf", markersize=3, zorder=5)
    ax.set_title(title or trial_title(plan, meta), fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    plan_limits(ax, plan)
    if errors:
        draw_pose_error(err_ax, arrays, localization_of(meta))
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
