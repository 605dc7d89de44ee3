"""The RSS map (the paper's Fig. 1): contours of the 1 m-averaged RSS over the free space, with
the walls, the source and the local maxima of the survey grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .engines import DEFAULT_ENGINE, radio_field
from .stats import AveragedField, averaged_field, realism_stats


def rss_report(plan, source, cfg, out_png: str | Path | None = None, engine: str = DEFAULT_ENGINE,
               engine_cfg=None) -> dict:
    """Realism statistics of ``source``'s field from the radio ``engine`` (see :mod:`.stats`)
    and, with ``out_png``, its map; the map's path is under ``"map"``."""
    model = radio_field(plan, source, cfg, engine, engine_cfg)
    stats = realism_stats(model, plan, source)
    if out_png is not None:
        title = "" if engine == DEFAULT_ENGINE else f"{plan.name}: 1 m-averaged RSS of source {source.name} ({engine})"
        stats["map"] = str(plot_rss_map(plan, source, averaged_field(model, plan), stats["local_maxima_xy"], out_png,
                                        title))
    return stats


def plot_rss_map(plan, source, field: AveragedField, maxima_xy, path: str | Path, title: str = "") -> Path:
    """Write the map of ``field`` to ``path`` (PNG) and return the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as PatchPolygon

    minx, miny, maxx, maxy = plan.bounds
    width = 10.0
    height = min(12.0, max(3.0, 0.8 * width * (maxy - miny) / max(maxx - minx, 1e-6) + 1.0))
    fig, ax = plt.subplots(figsize=(width, height), dpi=120)
    values = np.where(field.inside, field.dbm, np.nan)
    finite = values[np.isfinite(values)]
    lo, hi = (np.floor(finite.min()), np.ceil(finite.max())) if finite.size else (-100.0, 0.0)
    levels = np.arange(lo, hi + 2.0, 2.0)
    filled = ax.contourf(field.x, field.y, values, levels=levels, cmap="viridis")
    ax.contour(field.x, field.y, values, levels=levels[::2], colors="k", linewidths=0.3, alpha=0.5)
    for wall in plan.walls:
        ax.add_patch(PatchPolygon(np.asarray(wall.footprint().exterior.coords), closed=True, facecolor="0.3",
                                  edgecolor="none"))
    ax.plot(*source.position, marker="*", markersize=16, color="red", markeredgecolor="white", linestyle="none",
            label=f"source {source.name}")
    if len(maxima_xy):
        m = np.asarray(maxima_xy)
        ax.plot(m[:, 0], m[:, 1], marker="^", markersize=8, color="orange", markeredgecolor="black",
                linestyle="none", label=f"local maxima ({len(m)})")
    ax.set_xlim(minx - 0.3, maxx + 0.3)
    ax.set_ylim(miny - 0.3, maxy + 0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"{plan.name}: 1 m-averaged RSS of source {source.name}")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.8)
    fig.colorbar(filled, ax=ax, label="RSS (dBm)", shrink=0.8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
