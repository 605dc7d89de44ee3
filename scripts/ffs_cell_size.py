"""FFS decision cost against the number of cells: the same trials at two cell sizes.

Halving the cell side quadruples the cells of C and doubles the pieces of B; the decision's
own work (discarded area, forces, motion target) must grow no faster than that. Prints, per cell
size, the median decision time (ms), the median number of candidate and discarded cells per
decision, and the trials' success and median cost indicator (over the successful trials).

    python scripts/ffs_cell_size.py [--sizes 0.2,0.1] [--trials 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

from ffs_bullet.controllers.ffs.controller import FFSController
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.world import load_world


class Timed:
    """Wraps FFSController.decide to time each call and count the cells it worked on."""

    def __init__(self):
        self.ms, self.cells = [], []

    def __call__(self, decide):
        def timed(controller, obs):
            t0 = time.perf_counter()
            decision = decide(controller, obs)
            self.ms.append(1000 * (time.perf_counter() - t0))
            self.cells.append(decision.info.get("candidate_cells", 0) + decision.info.get("discarded_cells", 0))
            return decision
        return timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="steinman6")
    parser.add_argument("--sizes", default="0.2,0.1")
    parser.add_argument("--trials", type=int, default=3, help="trials per source")
    args = parser.parse_args()
    plan = load_world(args.world)
    original = FFSController.decide
    print("| cell (m) | cells per decision | ms per decision | ms per 1000 cells | success | median cost |")
    print("|---|---|---|---|---|---|")
    for size in (float(s) for s in args.sizes.split(",")):
        timer = Timed()
        FFSController.decide = timer(original)
        results = [run_trial(TrialSpec(world=args.world, source=s.name, controller="ffs", seed=1, trial=t,
                                       params=(("cell_size", size),)), plan=plan)
                   for s in plan.sources for t in range(args.trials)]
        FFSController.decide = original
        cells, ms = statistics.median(timer.cells), statistics.median(timer.ms)
        ok = sum(r.success for r in results) / len(results)
        won = [r.cost_indicator for r in results if r.success]  # a failed trial has no cost
        cost = f"{statistics.median(won):.2f}" if won else "—"
        per_cell = 1000 * ms / max(cells, 1)
        print(f"| {size:g} | {cells:.0f} | {ms:.2f} | {per_cell:.2f} | {100 * ok:.0f} % | {cost} |")


if __name__ == "__main__":
    main()
