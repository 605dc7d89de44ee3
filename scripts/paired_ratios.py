"""Paired figures of controllers against the oracle from one or more batches' trials.jsonl.

usage: python scripts/paired_ratios.py OUT.png TRIALS_JSONL [TRIALS_JSONL ...] [--controllers bayes,ffs]
       [--ratio-penalty 10]

Trials are paired by (world, source, trial). For each controller it prints, over the starts
where the oracle succeeded, the success rate, the mean, median and 90th percentile of the ratio
cost indicator / the oracle's cost indicator (a failed trial counting at the ratio penalty, as in
a batch's summary), the share of successful cost indicators in [1, 5] and, when FFS is in the
batch, the share of starts where the controller succeeded with a path shorter than FFS's (or
FFS failed); and it draws the ratios' histograms and the ratio against the start's distance from
the source (OUT.png).
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from ffs_bullet.experiments.metrics import RATIO_PENALTY, in_band, ratio
from ffs_bullet.experiments.study import label


def paired(paths: list[str]) -> dict:
    runs: dict = {}
    for path in paths:
        with open(path) as f:
            for line in f:
                try:
                    r = json.loads(line)
                except ValueError:
                    continue
                runs.setdefault((r.get("world"), r["source"], r["trial"]), {})[r["controller"]] = r
    return runs


def starts(runs: dict, name: str) -> list[dict]:
    """The paired starts of ``name`` where the oracle succeeded."""
    return [v for v in runs.values() if name in v and "oracle" in v and v["oracle"].get("success")]


def figures(runs: dict, name: str, penalty: float) -> dict:
    mine = starts(runs, name)
    ratios = np.array([ratio(v[name], v["oracle"], penalty) for v in mine])
    out = {"starts": len(mine), "success": float(np.mean([bool(v[name]["success"]) for v in mine])),
           "ratio_mean": float(ratios.mean()), "ratio_median": float(np.median(ratios)),
           "ratio_p90": float(np.percentile(ratios, 90)), "in_1_5": float(np.mean([in_band(v[name]) for v in mine]))}
    if name != "ffs":
        beats = [bool(v[name]["success"]) and (not v["ffs"]["success"]
                                              or v[name]["path_length_m"] < v["ffs"]["path_length_m"])
                 for v in mine if "ffs" in v]
        if beats:
            out["shorter_than_ffs"] = float(np.mean(beats))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("trials", nargs="+")
    ap.add_argument("--controllers", default="bayes,ffs")
    ap.add_argument("--ratio-penalty", type=float, default=RATIO_PENALTY,
                    help="the ratio a failed trial counts at (default %(default)g)")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = paired(args.trials)
    names = args.controllers.split(",")
    fig, (hist, scatter) = plt.subplots(1, 2, figsize=(11, 4))
    top = 1.0
    for name in names:
        if not starts(runs, name):
            print(f"{label(name)}: no starts paired with a successful oracle trial")
            continue
        f = figures(runs, name, args.ratio_penalty)
        print(f"{label(name)}: {f['starts']} starts, success {f['success']:.2f}, ratio to the oracle mean "
              f"{f['ratio_mean']:.2f} median {f['ratio_median']:.2f} p90 {f['ratio_p90']:.2f}, in [1,5] "
              f"{f['in_1_5']:.2f}" + (f", shorter than ffs {f['shorter_than_ffs']:.2f}" if "shorter_than_ffs" in f
                                      else ""))
        mine = starts(runs, name)
        ratios = np.array([ratio(v[name], v["oracle"], args.ratio_penalty) for v in mine])
        start = np.array([v["oracle"]["initial_distance_m"] for v in mine])
        top = max(top, float(np.percentile(ratios, 98)))
        hist.hist(np.minimum(ratios, 8.0), bins=np.arange(1.0, 8.25, 0.25), alpha=0.6,
                  label=f"{label(name)} (mean {f['ratio_mean']:.2f})")
        scatter.scatter(start, ratios, s=12, alpha=0.7, label=label(name))
    hist.set_xlabel("cost indicator / the oracle's (per start; above 8 shown at 8)")
    hist.set_ylabel("starts")
    hist.legend()
    scatter.set_xlabel("start's distance from the source (m)")
    scatter.set_ylabel("cost indicator / the oracle's")
    scatter.set_ylim(0.9, min(max(2.0, top * 1.1), 12.0) if math.isfinite(top) else 12.0)
    scatter.axhline(1.4, color="grey", lw=0.8, ls="--")
    scatter.legend()
    fig.suptitle(f"{len(runs)} paired starts; a failed trial counts at {args.ratio_penalty:g} x the oracle, "
                 "starts the oracle failed are left out")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
