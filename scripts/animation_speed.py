"""How long ``run --animate`` takes to render a trial of at least 100 s of simulated time.

Runs FFS trials of one world and source (seeds 0, 1, ... until one lasts ``--min-sim`` seconds),
then renders that trial's GIF three times and prints the simulated time, the number of
decisions (frames), the render times and the GIF's size.

    python scripts/animation_speed.py [--world steinman6] [--source B] [--min-sim 100] [--out out/animation]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from ffs_bullet import __version__
from ffs_bullet.figures.animation import animate_trial
from ffs_bullet.experiments.outputs import describe
from ffs_bullet.experiments.recording import TrajectoryLog
from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial
from ffs_bullet.world import load_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="steinman6")
    parser.add_argument("--source", default="B")
    parser.add_argument("--controller", default="ffs")
    parser.add_argument("--min-sim", type=float, default=100.0, help="simulated seconds the trial lasts at least")
    parser.add_argument("--seeds", type=int, default=20, help="seeds to try")
    parser.add_argument("--repeat", type=int, default=3, help="renders timed")
    parser.add_argument("--out", default="out/animation")
    args = parser.parse_args()
    plan, settings = load_world(args.world), TrialSettings()
    for seed in range(args.seeds):
        spec = TrialSpec(world=args.world, source=args.source, controller=args.controller, seed=seed)
        log = TrajectoryLog(keep_frames=True)
        result = run_trial(spec, settings, plan=plan, log=log)
        if result.sim_time_s >= args.min_sim:
            break
    else:
        raise SystemExit(f"no trial of {args.seeds} seeds lasted {args.min_sim} s")
    meta = {"spec": describe(spec), "settings": describe(settings), "result": result.to_dict()}
    path = Path(args.out) / f"{args.world}_{args.source}_{args.controller}_s{seed}.gif"
    seconds = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        animate_trial(path, plan, log.arrays(), meta, log.frames)
        seconds.append(time.perf_counter() - start)
    print(f"ffs-bullet {__version__}: {args.controller} on {args.world} source {args.source}, seed {seed}: "
          f"{result.sim_time_s:.1f} s simulated, {len(log.frames)} decisions (frames)")
    print(f"render: median {statistics.median(seconds):.2f} s (runs: {', '.join(f'{s:.2f}' for s in seconds)}), "
          f"{path.stat().st_size / 1e6:.2f} MB: {path}")


if __name__ == "__main__":
    main()
