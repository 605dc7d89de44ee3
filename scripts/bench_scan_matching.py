"""Scan matching's cost: CPU time per match over FFS trials with ``--localization scan-matching``.

Runs the trials in this process (one at a time) and prints, over all their matches, the
median, 90th percentile and maximum CPU time of a registration (point-to-line ICP) and of a
whole correction (the registration and the map's update), with the machine's load average, as
a table and (``--json``) one JSON line. CPU time, not wall time: on a shared machine the
wall time of a millisecond's work says more about the neighbours than about the matcher.

    python scripts/bench_scan_matching.py [--worlds steinman6,office] [--seeds 1,2] [--json]
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

from ffs_bullet import __version__
from ffs_bullet.experiments.trial import TrialSession, TrialSettings, TrialSpec
from ffs_bullet.localization import LocalizationConfig
from ffs_bullet.world import load_world


def session_times(spec: TrialSpec, settings: TrialSettings) -> tuple[list[float], list[float]]:
    """(registration, correction) CPU times (s) of every match of one trial."""
    with TrialSession(spec, settings) as session:
        obs = session.observe()
        while obs is not None:
            session.act(session.controller.decide(obs))
            obs = session.observe()
        estimator = session.loop.estimator
        return estimator.match_seconds, estimator.correct_seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", default="steinman6,office")
    parser.add_argument("--seeds", default="1,2")
    parser.add_argument("--controller", default="ffs")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    settings = TrialSettings(localization=LocalizationConfig(mode="scan-matching"))
    match, correct, trials = [], [], 0
    load = os.getloadavg()[0]
    for world in args.worlds.split(","):
        for source in load_world(world).source_names:
            for seed in (int(s) for s in args.seeds.split(",")):
                m, c = session_times(TrialSpec(world=world, source=source, controller=args.controller, seed=seed),
                                     settings)
                match += m
                correct += c
                trials += 1
    load = max(load, os.getloadavg()[0])
    out = {"version": __version__, "trials": trials, "matches": len(match), "load_average": round(load, 2)}
    print(f"ffs-bullet {__version__}: {trials} trials, {len(match)} matches (load average up to {load:.1f})")
    print("| CPU time per | median (ms) | p90 (ms) | max (ms) |\n|---|---|---|---|")
    for name, values in (("match", match), ("correction (match + map update)", correct)):
        ms = 1000.0 * np.array(values)
        p50, p90, top = np.median(ms), np.percentile(ms, 90), ms.max()
        print(f"| {name} | {p50:.2f} | {p90:.2f} | {top:.2f} |")
        out[name.split(" ")[0] + "_ms"] = {"p50": round(p50, 3), "p90": round(p90, 3), "max": round(top, 3)}
    if args.json:
        print(json.dumps(out))


if __name__ == "__main__":
    main()
