"""The image-method model beside Sionna RT's traced map, per world and source (docs/radio.md).

For each source: the cell-by-cell mean offset (traced - image) and RMS difference (dB) and the
correlation over the free-space cells of the traced map's grid (the image model at the cell
centres), each map's fitted path-loss exponent and shadowing sigma and its strict local maxima on
the paper's 0.6096 m grid (the realism statistics of ``ffs-bullet rss-map --stats``), and each one's
fading sigma: the standard deviation over those cells of the power less its 1 m average. Prints a
Markdown table; with --figures draws each world's first source side by side into docs/figures/.

    python scripts/compare_radio_engines.py --figures
    python scripts/compare_radio_engines.py --worlds steinman6 --solver paths --cell 0.5
"""

from __future__ import annotations

import argparse
import datetime
import time
from pathlib import Path

import numpy as np
import shapely

from ffs_bullet.radio import RadioConfig, model_for
from ffs_bullet.radio.sionna import SionnaConfig, traced_field
from ffs_bullet.radio.sionna.runtime import sionna_version
from ffs_bullet.radio.stats import averaged_field, realism_stats
from ffs_bullet.world import load_world
from ffs_bullet.worldgen import generate

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
WORLDS = ("steinman6", "office", "hallway_1", "office_2", "hall_3")


def plan_of(name: str):
    kind, _, seed = name.rpartition("_")
    return generate(kind, int(seed)).plan if seed.isdigit() and kind else load_world(name)


def free_cells(field):
    gx, gy = np.meshgrid(field.grid.x, field.grid.y)
    inside = shapely.contains_xy(field.plan.free_space, gx, gy)
    return np.column_stack([gx[inside], gy[inside]])


def fading_sigma(model, plan, cells) -> float:
    return float(np.nanstd(model.power_dbm(cells) - averaged_field(model, plan).at(cells)))


def compare(plan, source, radio: RadioConfig, cfg: SionnaConfig) -> dict:
    start = time.perf_counter()
    traced = traced_field(plan, source, radio, cfg)
    seconds = time.perf_counter() - start
    image = model_for(plan, source, radio)
    cells = free_cells(traced)
    a, b = image.power_dbm(cells), traced.power_dbm(cells)
    diff = b - a
    si, st = realism_stats(image, plan, source), realism_stats(traced, plan, source)
    return {"world": plan.name, "source": source.name, "cells": len(cells), "offset": diff.mean(),
            "rms": float(np.sqrt(np.mean(diff**2))), "corr": float(np.corrcoef(a, b)[0, 1]),
            "n": (si["path_loss_exponent"], st["path_loss_exponent"]),
            "sigma": (si["shadow_sigma_db"], st["shadow_sigma_db"]),
            "maxima": (si["local_maxima"], st["local_maxima"]),
            "fading": (fading_sigma(image, plan, cells), fading_sigma(traced, plan, cells)), "seconds": seconds,
            "traced": traced, "image": image}


def draw(row: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    traced, image = row["traced"], row["image"]
    plan, grid = traced.plan, traced.grid
    gx, gy = np.meshgrid(grid.x, grid.y)
    inside = shapely.contains_xy(plan.free_space, gx, gy)
    maps = {"image model": image.power_dbm(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape),
            f"Sionna RT ({traced.engine})": traced.dbm}
    maps["traced - image"] = maps[f"Sionna RT ({traced.engine})"] - maps["image model"]
    minx, miny, maxx, maxy = plan.bounds
    extent = (grid.x[0] - grid.cell / 2, grid.x[-1] + grid.cell / 2, grid.y[0] - grid.cell / 2,
              grid.y[-1] + grid.cell / 2)
    aspect = (maxy - miny) / max(maxx - minx, 1e-6)
    fig, axes = plt.subplots(3, 1, figsize=(9, min(14, 3 * (9 * aspect + 0.8))), dpi=110)
    power = np.concatenate([maps["image model"][inside], traced.dbm[inside]])
    lo, hi = np.percentile(power, [1, 100])
    for ax, (title, values) in zip(axes, maps.items()):
        diff = title.startswith("traced -")
        shown = np.where(inside, values, np.nan)
        im = ax.imshow(shown, origin="lower", extent=extent, cmap="RdBu_r" if diff else "viridis",
                       vmin=-15 if diff else lo, vmax=15 if diff else hi, interpolation="nearest")
        for x0, y0, x1, y1 in plan.wall_segments:
            ax.plot([x0, x1], [y0, y1], color="0.2", linewidth=1.0)
        ax.plot(*row["traced"].source.position, marker="*", color="red", markersize=12, markeredgecolor="white")
        ax.set_title(f"{plan.name} source {traced.source.name}: {title}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(minx - 0.3, maxx + 0.3)
        ax.set_ylim(miny - 0.3, maxy + 0.3)
        fig.colorbar(im, ax=ax, shrink=0.8, label="dB" if diff else "dBm")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", default=",".join(WORLDS), help="comma-separated world names (kind_seed: generated)")
    p.add_argument("--solver", default="map", choices=("map", "paths"))
    p.add_argument("--cell", type=float, default=SionnaConfig.cell_m, help="traced cell size (m)")
    p.add_argument("--samples", type=int, default=SionnaConfig.samples, help="rays per source")
    p.add_argument("--figures", action="store_true", help="draw docs/figures/radio_engines_<world>.png")
    args = p.parse_args()
    cfg = SionnaConfig(solver=args.solver, cell_m=args.cell, samples=args.samples)
    radio = RadioConfig()
    print(f"Sionna RT {sionna_version()}, {datetime.date.today()}, solver {cfg.solver}, cells {cfg.cell_m} m, "
          f"{cfg.samples:.0e} rays, depth {cfg.max_depth}, refraction {cfg.refraction}, "
          f"diffraction {cfg.diffraction}; pairs are image / traced\n")
    print("| world | source | cells | offset dB | RMS dB | corr | path-loss exp. | shadow sigma dB | "
          "local maxima | fading sigma dB | trace s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in args.worlds.split(","):
        plan = plan_of(name.strip())
        for k, source in enumerate(plan.sources):
            r = compare(plan, source, radio, cfg)
            pair = lambda v, f: " / ".join(f"{x:{f}}" for x in v)  # noqa: E731
            print(f"| {r['world']} | {r['source']} | {r['cells']} | {r['offset']:+.1f} | {r['rms']:.1f} | "
                  f"{r['corr']:.2f} | {pair(r['n'], '.2f')} | {pair(r['sigma'], '.1f')} | {pair(r['maxima'], 'd')} | "
                  f"{pair(r['fading'], '.1f')} | {r['seconds']:.0f} |", flush=True)
            if args.figures and k == 0:
                draw(r, FIGURES / f"radio_engines_{plan.name}.png")


if __name__ == "__main__":
    main()
