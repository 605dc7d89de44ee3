"""A world drawn without a trial: walls by material, the sources, and where starts are drawn."""

from __future__ import annotations

from pathlib import Path

from .plots import MATERIAL_COLOURS, draw_plan, fill_geometry
from ..world import FloorPlan

START_COLOUR = "#8fd19e"


def plot_world(path: str | Path, plan: FloorPlan) -> Path:
    """Draw ``plan`` into the PNG ``path``: walls coloured by material (with a legend), the sources
    labelled, the start region shaded (the reachable free space, less a disk of the start rule's
    ``min_distance`` around each source: the union of the sources' start regions) or the fixed
    starts marked. Returns ``path``."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    path = Path(path)
    minx, miny, maxx, maxy = plan.bounds
    width = min(14.0, max(6.0, 0.35 * (maxx - minx) + 3.0))
    height = min(12.0, max(3.5, width * (maxy - miny) / max(maxx - minx, 1e-9) + 1.5))
    fig, ax = plt.subplots(figsize=(width, height))
    draw_plan(ax, plan)
    handles = [Line2D([], [], marker="*", color="crimson", linestyle="none", markersize=10, label="source")]
    if plan.start.positions:
        xy = list(zip(*plan.start.positions))
        ax.plot(*xy, marker="o", color="green", linestyle="none", markersize=7, zorder=5)
        handles.append(Line2D([], [], marker="o", color="green", linestyle="none", markersize=7,
                              label="fixed start"))
    else:
        for s in plan.sources:
            fill_geometry(ax, plan.start_region(s.name), color=START_COLOUR, alpha=0.5 / len(plan.sources) + 0.1,
                          zorder=1)
        handles.append(Patch(color=START_COLOUR, label=f"start region (reachable, ≥ {plan.start.min_distance:g} m "
                                                       "from the source)"))
    for material in sorted({w.material for w in plan.walls}):
        handles.append(Line2D([], [], color=MATERIAL_COLOURS[material], linewidth=3, label=f"{material} wall"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.set_title(f"{plan.name}: {plan.free_space.area:.1f} m² of floor, sources {', '.join(plan.source_names)}",
                 fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
