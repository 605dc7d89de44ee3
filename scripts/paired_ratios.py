"""Paired figures of controllers against the oracle from one or more batches' trials.jsonl.

usage: python scripts/paired_ratios.py OUT.png TRIALS_JSONL [TRIALS_JSONL ...] [--controllers bayes,ffs]

Trials are paired by (world, source, trial). For each controller it prints, over the paired
starts, the success rate, the mean, median and 90th percentile of the ratio cost indicator /
the oracle's cost indicator, the share of cost indicators in [1, 5] and, when FFS is in the
batch, the share of starts where the controller's path is shorter than FFS's; and it draws the
ratios' histograms and the ratio against the start's distance from the source (OUT.png).
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np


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


def figures(runs: dict, name: str) -> dict:
    mine = [v for v in runs.values() if name in v and "oracle" in v]
    ratios = np.array([v[name]["cost_indicator"] / v["oracle"]["cost_indicator"] for v in mine])
    ci = np.array([v[name]["cost_indicator"] for v in mine])
    out = {"starts": len(mine), "success": float(np.mean([v[name]["success"] for v in mine])),
           "ratio_mean": float(ratios.mean()), "ratio_median": float(np.median(ratios)),
           "ratio_p90": float(np.sort(ratios)[int(0.9 * (len(ratios) - 1))]),
           "in_1_5": float(np.mean((ci >= 1) & (ci <= 5)))}
    if name != "ffs":
        beats = [v[name]["path_length_m"] < v["ffs"]["path_length_m"] for v in mine if "ffs" in v]
        if beats:
            out["shorter_than_ffs"] = float(np.mean(beats))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("trials", nargs="+")
    ap.add_argument("--controllers", default="bayes,ffs")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = paired(args.trials)
    names = args.controllers.split(",")
    fig, (hist, scatter) = plt.subplots(1, 2, figsize=(11, 4))
    top = 1.0
    for name in names:
        f = figures(runs, name)
        print(f"{name}: {f['starts']} starts, success {f['success']:.2f}, ratio to the oracle mean "
              f"{f['ratio_mean']:.2f} median {f['ratio_median']:.2f} p90 {f['ratio_p90']:.2f}, in [1,5] "
              f"{f['in_1_5']:.2f}" + (f", shorter than ffs {f['shorter_than_ffs']:.2f}" if "shorter_than_ffs" in f
                                      else ""))
        mine = [v for v in runs.values() if name in v and "oracle" in v]
        ratios = np.array([v[name]["cost_indicator"] / v["oracle"]["cost_indicator"] for v in mine])
        start = np.array([v["oracle"]["initial_distance_m"] for v in mine])
        top = max(top, float(np.percentile(ratios, 98)))
        label = f"{name} (mean {f['ratio_mean']:.2f})"
        hist.hist(np.minimum(ratios, 8.0), bins=np.arange(1.0, 8.25, 0.25), alpha=0.6, label=label)
        scatter.scatter(start, ratios, s=12, alpha=0.7, label=name)
    hist.set_xlabel("cost indicator / the oracle's (per start; above 8 shown at 8)")
    hist.set_ylabel("starts")
    hist.legend()
    scatter.set_xlabel("start's distance from the source (m)")
    scatter.set_ylabel("cost indicator / the oracle's")
    scatter.set_ylim(0.9, min(max(2.0, top * 1.1), 12.0) if math.isfinite(top) else 12.0)
    scatter.axhline(1.4, color="grey", lw=0.8, ls="--")
    scatter.legend()
    fig.suptitle(f"{len(runs)} paired starts")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
