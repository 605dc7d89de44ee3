"""Where the wall time of closed-loop trials goes: physics, laser, RSS, motion layer, decisions.

Each component's entry point is wrapped with a timer of this process's CPU time (no profiler,
so Python-heavy parts are not inflated; CPU time equals wall time on an idle machine and varies
less on a shared one), the trials run as usual, and the table gives each component's seconds,
its share of the trials' time and its cost per simulated second (ms). "set-up" is everything
before a trial's first step (world, controller, radio model, scene: :class:`TrialSession`'s
construction); "rest" is the loop's own bookkeeping (budgets, pose reads, trails, observations).

    python scripts/profile_trial.py [--controller ffs] [--world steinman6] [--sources A,B,C] [--seeds 1,2]
"""

from __future__ import annotations

import argparse
import time

from ffs_bullet.controllers import controller_class
from ffs_bullet.experiments import trial as trial_module
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.motion.driver import StepDriver
from ffs_bullet.sim.lidar import Lidar
from ffs_bullet.sim.scene import Scene


def timed(owner, name: str, label: str, totals: dict) -> None:
    """Replace ``owner.name`` by a version that adds its CPU time to ``totals[label]``."""
    inner = getattr(owner, name)

    def wrapper(*args, **kwargs):
        t0 = time.process_time()
        try:
            return inner(*args, **kwargs)
        finally:
            totals[label] += time.process_time() - t0

    setattr(owner, name, wrapper)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default="ffs")
    parser.add_argument("--world", default="steinman6")
    parser.add_argument("--sources", default="A,B,C")
    parser.add_argument("--seeds", default="1,2")
    args = parser.parse_args()
    labels = ("physics steps and contact check", "laser scans (rayTestBatch)", "RSS readings (radio model)",
              "motion layer", "controller decisions", "set-up (world, radio model, scene)", "rest")
    totals = dict.fromkeys(labels, 0.0)
    for (owner, name), label in zip(((Scene, "step"), (Lidar, "scan"), (trial_module._Loop, "take_rss"),
                                     (StepDriver, "update"), (controller_class(args.controller), "decide"),
                                     (trial_module.TrialSession, "__init__")), labels):
        timed(owner, name, label, totals)
    timed(trial_module._Loop, "complete_rss", "RSS readings (radio model)", totals)
    cpu = sim = 0.0
    trials = 0
    for source in args.sources.split(","):
        for seed in (int(s) for s in args.seeds.split(",")):
            t0 = time.process_time()
            result = run_trial(TrialSpec(world=args.world, source=source, controller=args.controller, seed=seed))
            cpu += time.process_time() - t0
            sim += result.sim_time_s
            trials += 1
    totals["rest"] = cpu - sum(totals.values())
    print(f"{args.controller} on {args.world}: {sim:.0f} s simulated in {cpu:.2f} s of CPU time "
          f"(real-time factor {sim / cpu:.0f}); set-up {1000 * totals[labels[5]] / trials:.0f} ms per trial")
    print("| component | CPU (s) | share | ms per simulated s |\n|---|---:|---:|---:|")
    for label, seconds in totals.items():
        print(f"| {label} | {seconds:.2f} | {100 * seconds / cpu:.0f} % | {1000 * seconds / sim:.2f} |")


if __name__ == "__main__":
    main()
