"""How long generating a world takes, and what the worlds of each kind are like (seeds 0-99).

Prints, per kind, the time per world (median, 95th percentile, max; generation, wall and source
placement, writing the text, loading it through the project's loader and checking it) as CPU
time of this process (what a world costs, whatever else runs on the machine) and as wall time, the
draws a world needed, and the spread of its size, walls, rooms and doorways; with --figures,
draws a gallery of plans per kind into docs/figures/.

    python scripts/worldgen_stats.py --count 100
    python scripts/worldgen_stats.py --count 0 --figures
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from ffs_bullet.worldgen import KINDS, generate

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
GALLERY_SEEDS = (0, 1, 2, 3, 4, 5)


def stats(kind: str, count: int) -> None:
    times, cpu, rows = [], [], []
    for seed in range(count):
        t0, c0 = time.perf_counter(), time.process_time()
        w = generate(kind, seed)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        rows.append((w.draws, w.plan.free_space.area, len(w.plan.walls), w.facts["rooms"], w.facts["doorways"],
                     min(s.visible_share for s in w.sources)))
    draws, area, walls, rooms, doors, hidden = (np.array(c) for c in zip(*rows))
    print(f"{kind:8s} per world: CPU {_spread(cpu)}, wall {_spread(times)}"
          f" | draws mean {draws.mean():.2f}, max {draws.max()} | free space {area.min():.0f}-{area.max():.0f} m2"
          f" (median {np.median(area):.0f}) | walls {walls.min()}-{walls.max()} | rooms {rooms.min()}-{rooms.max()}"
          f" | doorways {doors.min()}-{doors.max()} | most hidden source seen from {100 * hidden.mean():.0f} % "
          f"of the free space on average")


def _spread(values: list[float]) -> str:
    return (f"median {statistics.median(values):.3f} s, p95 {float(np.percentile(values, 95)):.3f} s, "
            f"max {max(values):.3f} s")


def gallery(kind: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ffs_bullet.figures.plots import draw_plan

    fig, axes = plt.subplots(2, 3, figsize=(15, 10.5))
    for ax, seed in zip(axes.ravel(), GALLERY_SEEDS):
        w = generate(kind, seed)
        draw_plan(ax, w.plan)
        what = (f"{w.facts['shape']}, {w.facts['corridor_m']:.0f} m of corridor" if kind == "hallway" else
                f"{w.facts['rooms']} rooms, {w.facts['doorways']} doorways")
        ax.set_title(f"{w.name}: {what}, {w.plan.free_space.area:.0f} m² free", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"Generated {kind} plans (seeds {GALLERY_SEEDS[0]}-{GALLERY_SEEDS[-1]}); walls coloured by "
                 "material: concrete dark grey, brick red-brown, drywall grey, glass blue, wood ochre, metal navy",
                 fontsize=10)
    fig.tight_layout()
    path = FIGURES / f"generated_{kind}.png"
    fig.savefig(path, dpi=80, metadata={"Software": None})
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--figures", action="store_true", help="draw docs/figures/generated_<kind>.png")
    args = ap.parse_args(argv)
    for kind in args.kinds.split(","):
        if args.count:
            stats(kind, args.count)
        if args.figures:
            print(f"wrote {gallery(kind)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
