"""The paper's hallway study (section 4.2.2, Fig. 11) in full: steinman6, sources A, B and C,
50 paired trials each for FFS, the belief searcher (bayes), FFS with the paper's rules alone
(ffs-paper), GACRW, TGS, chemotaxis and the oracle (1050 trials), on 2 worker processes.
Writes trials.jsonl, summary.json, histogram.png, table.md and table.csv into the output folder. Resumable: rerun
the same command to finish an interrupted study. At the end it prints the study's physics
floor: the trials' simulated seconds over the physics-only real-time factor (the wheel commands
of a few FFS trials replayed open loop, measured just then) over the workers, the time the study
would take if everything but the physics were free.

    python scripts/paper_study.py [--out out/paper_study] [--workers 2] [--seed 2013] [--trials 50]
        [--localization truth|odometry|scan-matching]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ffs_bullet.errors import InputError
from ffs_bullet.experiments.batch import Batch, run_batch
from ffs_bullet.experiments.bench import closed_loop_vs_physics
from ffs_bullet.experiments.study import write_study
from ffs_bullet.experiments.trial import TrialSettings
from ffs_bullet.localization import DEFAULT_MODE, MODES, LocalizationConfig

CONTROLLERS = ("ffs", "bayes", "ffs-paper", "gacrw", "tgs", "chemotaxis", "oracle")
SOURCES = ("A", "B", "C")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="out/paper_study", help="output folder (default out/paper_study)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    parser.add_argument("--seed", type=int, default=2013, help="seed of the study (default 2013)")
    parser.add_argument("--trials", type=int, default=50, help="trials per source and controller (default 50)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local", help="default local")
    parser.add_argument("--localization", choices=MODES, default=DEFAULT_MODE,
                        help=f"the pose the robot drives on (default {DEFAULT_MODE})")
    args = parser.parse_args(argv)
    try:
        settings = TrialSettings(localization=LocalizationConfig(mode=args.localization))
        batch = Batch(world="steinman6", controllers=CONTROLLERS, sources=SOURCES, trials=args.trials, seed=args.seed,
                      settings=settings)
        run = run_batch(batch, args.out, workers=args.workers, backend=args.backend)
        summary = write_study(args.out, batch, run)
    except InputError as exc:
        print(f"paper_study: error: {exc}", file=sys.stderr)
        return 2
    print(Path(args.out, "table.md").read_text().rstrip())
    rate = summary["trials_per_min"]
    print(f"\n{summary['computed']} trials run in {summary['elapsed_s']:.0f} s"
          + (f" ({rate:.1f} trials/min)" if rate else "") + f", {summary['skipped']} resumed; files in {args.out}")
    if summary["computed"]:
        print(physics_floor(batch, run, args.workers))
    return 0


def physics_floor(batch: Batch, run, workers: int) -> str:
    """A line on the study's physics floor (module docstring) and this run's time against it."""
    sim = sum(row.get("sim_time_s") or 0.0 for row in run.rows)
    rtf = closed_loop_vs_physics(batch.world, "ffs", batch.sources, [batch.seed], batch.settings)["physics_rtf"]
    floor = sim / rtf / workers
    line = f"physics floor {floor:.0f} s ({sim:.0f} simulated s / physics-only RTF {rtf:.0f} / {workers} workers)"
    if run.skipped:
        return line + "; this run resumed an earlier one, so its time is not compared with the floor"
    return line + f"; the study took {run.elapsed_s:.0f} s, {run.elapsed_s / floor:.2f} x its floor"


if __name__ == "__main__":
    sys.exit(main())
