"""GA trap study: which share of plain gradient-ascent trials end trapped at a local maximum.

Runs seeded GA trials on a world (default steinman6, sources A, B, C, seeds 1..N; one process)
and classifies each:

* ``success`` - the robot came within the success radius of the source;
* ``trapped`` - the trial failed (any reason: the GA's own ``looping``, ``stuck`` or a budget)
  and the final position is within 1 m of a local maximum of the source's 1 m-averaged field on
  the survey grid other than the source's own (``ffs-bullet rss-map --stats``);
* ``near_source`` - failed within 1 m of the source (its own maximum, not a trap);
* ``failed_elsewhere`` - any other failure (converged where noise and sub-metre fading make
  the eq. 7 gradient point inward, not at a 1 m-scale maximum).

Also reported: the share trapped at a *prominent* maximum (>= 1 dB above the saddle to higher
ground), and the chance level: the share of the survey cells within 1 m of a maximum, i.e. what
an end point drawn uniformly over the free space would score.

    python scripts/ga_trap_study.py --seeds 10 --json docs/figures/ga_trap_study.json
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter

from ffs_bullet.config import load_yaml
from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial
from ffs_bullet.radio import RadioConfig, model_for
from ffs_bullet.radio.stats import PROMINENT_DB, grid_cells, realism_stats
from ffs_bullet.world import load_world

TRAP_RADIUS_M = 1.0


def near_any(xy, points) -> bool:
    return any(math.dist(xy, m) <= TRAP_RADIUS_M for m in points)


def classify(result, maxima_xy, source_xy) -> str:
    if result.success:
        return "success"
    x, y = result.final_pose[:2]
    if math.dist((x, y), source_xy) <= TRAP_RADIUS_M:
        return "near_source"
    if near_any((x, y), maxima_xy):
        return "trapped"
    return "failed_elsewhere"


def study(world: str, sources: list[str], seeds: range, cfg: RadioConfig = RadioConfig()) -> dict:
    plan = load_world(world)
    settings = TrialSettings(radio=cfg)
    out = {"world": world, "seeds": [seeds.start, seeds.stop - 1], "trap_radius_m": TRAP_RADIUS_M, "sources": {}}
    total, prominent_total, chance = Counter(), 0, []
    cells = grid_cells(plan)
    for name in sources:
        source = plan.source(name)
        stats = realism_stats(model_for(plan, source, cfg), plan, source)
        maxima = stats["local_maxima_xy"]
        prominent = [m for m, p in zip(maxima, stats["prominence_db"]) if p >= PROMINENT_DB]
        covered = sum(near_any(c, maxima) for c in cells) / len(cells)
        covered_prominent = sum(near_any(c, prominent) for c in cells) / len(cells)
        chance.append((covered, covered_prominent))
        counts, reasons, trials = Counter(), Counter(), []
        for seed in seeds:
            spec = TrialSpec(world=world, source=name, controller="ga", seed=seed, trial=0)
            result = run_trial(spec, settings, plan=plan)
            kind = classify(result, maxima, source.position)
            counts[kind] += 1
            reasons[result.reason] += 1
            at_prominent = kind == "trapped" and near_any(result.final_pose[:2], prominent)
            prominent_total += at_prominent
            trials.append({"seed": seed, "class": kind, "reason": result.reason,
                           "final_xy": [round(v, 2) for v in result.final_pose[:2]],
                           "start_xy": [round(v, 2) for v in result.start[:2]],
                           "initial_distance_m": round(result.initial_distance_m, 2),
                           "cost_indicator": round(result.cost_indicator, 2)})
            print(f"{name} seed {seed:3d}: {kind:17s} {result.reason:14s} final {trials[-1]['final_xy']}", flush=True)
        total.update(counts)
        out["sources"][name] = {"local_maxima": len(maxima), "prominent_maxima": len(prominent),
                                "chance_share": round(covered, 3),
                                "chance_share_prominent": round(covered_prominent, 3),
                                "counts": dict(counts), "reasons": dict(reasons), "trials": trials}
    n = sum(total.values())
    out["counts"] = dict(total)
    out["trapped_share"] = total["trapped"] / n if n else math.nan
    out["success_share"] = total["success"] / n if n else math.nan
    out["trapped_prominent_share"] = prominent_total / n if n else math.nan
    out["chance_share"] = sum(c for c, _ in chance) / len(chance)
    out["chance_share_prominent"] = sum(c for _, c in chance) / len(chance)
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="steinman6")
    p.add_argument("--sources", default="A,B,C")
    p.add_argument("--seeds", type=int, default=10, help="seeds 1..N per source")
    p.add_argument("--radio", help="YAML file of radio-model settings (default: the calibrated defaults)")
    p.add_argument("--json", help="write the result here")
    args = p.parse_args()
    cfg = RadioConfig.from_mapping(load_yaml(args.radio), args.radio) if args.radio else RadioConfig()
    result = study(args.world, args.sources.split(","), range(1, args.seeds + 1), cfg)
    print(f"trapped {result['trapped_share']:.0%} (chance {result['chance_share']:.0%}), at a prominent maximum "
          f"{result['trapped_prominent_share']:.0%} (chance {result['chance_share_prominent']:.0%}), success "
          f"{result['success_share']:.0%} of {sum(result['counts'].values())} trials: {result['counts']}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
