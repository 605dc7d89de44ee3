"""FFS on its own pose estimate: truth, wheel odometry and scan matching on the same starts.

For each world a resumable batch per localization runs FFS on about ``--starts`` starts spread
evenly over the world's sources (the same starts for every localization: a paired comparison).
Writes ``localization.csv`` (a row per trial), ``localization.md`` (the table) and
``localization.png`` (pose errors and paired cost indicators) into the output folder and
prints the table. Rerun with the same arguments to resume.

    python scripts/localization_study.py [--out out/localization] [--worlds steinman6,office]
        [--starts 20] [--mode-starts odometry=8] [--matcher calibrate=false] [--seed 0] [--workers 2]
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ffs_bullet import __version__  # noqa: E402
from ffs_bullet.experiments.batch import Batch, run_batch  # noqa: E402
from ffs_bullet.experiments.metrics import RATIO_PENALTY  # noqa: E402
from ffs_bullet.experiments.metrics import ratio as paired_ratio  # noqa: E402
from ffs_bullet.experiments.trial import TrialSettings  # noqa: E402
from ffs_bullet.localization import MODES, LocalizationConfig, MatcherConfig  # noqa: E402
from ffs_bullet.world import load_world  # noqa: E402

COLOURS = {"truth": "#1f5fbf", "odometry": "#d62728", "scan-matching": "#2ca02c"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/localization")
    parser.add_argument("--worlds", default="steinman6,office")
    parser.add_argument("--starts", type=int, default=20, help="starts per world, spread over its sources")
    parser.add_argument("--modes", default=",".join(MODES))
    parser.add_argument("--mode-starts", default="", metavar="MODE=N[,MODE=N]",
                        help="fewer starts for some localizations (their trials are the first of the others')")
    parser.add_argument("--controller", default="ffs")
    parser.add_argument("--matcher", action="append", default=[], metavar="NAME=VALUE",
                        help="a scan-matcher setting (repeatable), e.g. calibrate=false")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    out = Path(args.out)
    starts = {m: int(n) for m, _, n in (item.partition("=") for item in args.mode_starts.split(",") if item)}
    matcher = MatcherConfig(**dict(_setting(item) for item in args.matcher))
    rows = []
    for world in args.worlds.split(","):
        sources = load_world(world).source_names
        for mode in args.modes.split(","):
            trials = math.ceil(starts.get(mode, args.starts) / len(sources))
            batch = Batch(world=world, controllers=(args.controller,), sources=tuple(sources), trials=trials,
                          seed=args.seed,
                          settings=TrialSettings(localization=LocalizationConfig(mode=mode, matcher=matcher)))
            print(f"{world}, {mode}: {trials * len(sources)} trials", flush=True)
            for r in run_batch(batch, out / world / mode, workers=args.workers).rows:
                rows.append(flatten(r, world, mode))
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "localization.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    table = markdown(rows)
    (out / "localization.md").write_text(table)
    figure(rows, out / "localization.png")
    print(table)


def _setting(item: str) -> tuple[str, object]:
    name, _, text = item.partition("=")
    value = {"true": True, "false": False}.get(text.strip().lower())
    return name.strip(), value if value is not None else (int(text) if text.strip().isdigit() else float(text))


def flatten(row: dict, world: str, mode: str) -> dict:
    """One trial as a flat CSV row (distances m, angles rad, times ms)."""
    est = row.get("info", {}).get("estimator", {})
    return {"world": world, "localization": mode, "source": row.get("source"), "trial": row.get("trial"),
            "success": bool(row.get("success")), "reason": row.get("reason", "error"),
            "cost_indicator": row.get("cost_indicator"), "path_length_m": row.get("path_length_m"),
            "pose_error_p50_m": row.get("pose_error_m", {}).get("p50"),
            "pose_error_p95_m": row.get("pose_error_m", {}).get("p95"),
            "pose_error_max_m": row.get("pose_error_m", {}).get("max"),
            "heading_error_p95_rad": row.get("heading_error_rad", {}).get("p95"),
            "matches": est.get("matches", 0), "rejected": sum(est.get("rejected", {}).values()),
            "match_ms_p50": est.get("match_ms_p50"), "wall_time_s": row.get("wall_time_s")}


def markdown(rows: list[dict]) -> str:
    """Per world and localization: success, cost indicator (and its ratio to the true pose's on
    the same starts), pose and heading errors (median and worst trial's p95), rejected matches."""
    lines = ["| world | localization | trials | success | median CI | median CI / truth's [90 % bootstrap] | "
             "CI / truth's per start: median | pose error p95: median, worst (cm) | heading error p95: median, "
             "worst (deg) | worst pose error (cm) | rejected matches | match ms (median) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for world in dict.fromkeys(r["world"] for r in rows):
        truth = {(r["source"], r["trial"]): r for r in rows if r["world"] == world and r["localization"] == "truth"}
        for mode in dict.fromkeys(r["localization"] for r in rows if r["world"] == world):
            mine = [r for r in rows if r["world"] == world and r["localization"] == mode]
            ci = [r["cost_indicator"] for r in mine if r["success"]]
            both = [(r, truth[(r["source"], r["trial"])]) for r in mine if (r["source"], r["trial"]) in truth]
            pairs = np.array([(r["cost_indicator"], t["cost_indicator"]) for r, t in both
                              if r["success"] and t["success"]], dtype=float).reshape(-1, 2)
            ratio, low, high = ratio_of_medians(pairs)
            per = [v for v in (paired_ratio(r, t) for r, t in both) if v is not None]
            per_start = float(np.median(per)) if per else math.nan
            p95 = [100 * r["pose_error_p95_m"] for r in mine if r["pose_error_p95_m"] is not None]
            h95 = [math.degrees(r["heading_error_p95_rad"]) for r in mine if r["heading_error_p95_rad"] is not None]
            worst = max((100 * r["pose_error_max_m"] for r in mine if r["pose_error_max_m"] is not None), default=0)
            matches = sum(r["matches"] for r in mine)
            rejected = f"{100 * sum(r['rejected'] for r in mine) / matches:.1f} %" if matches else "-"
            ms = [r["match_ms_p50"] for r in mine if r["match_ms_p50"] is not None and math.isfinite(r["match_ms_p50"])]
            ms_text = f"{statistics.median(ms):.2f}" if ms else "-"
            success = sum(r["success"] for r in mine)
            lines.append(
                f"| {world} | {mode} | {len(mine)} | {success}/{len(mine)} ({100 * success / len(mine):.0f} %) | "
                f"{statistics.median(ci) if ci else math.nan:.2f} | {ratio:.2f} [{low:.2f}, {high:.2f}] | "
                f"{per_start:.2f} | "
                f"{statistics.median(p95):.1f}, {max(p95):.1f} | "
                f"{statistics.median(h95):.2f}, {max(h95):.2f} | {worst:.1f} | {rejected} | {ms_text} |")
    return "\n".join(lines) + (f"\n\nffs-bullet {__version__}; CI: cost indicator, over the successful trials (the "
                                f"median ratio: starts where both succeeded); per start, a failed trial counts at "
                                f"{RATIO_PENALTY:g} x truth's, starts where truth failed are left out; errors over "
                                "every control tick.\n")


def ratio_of_medians(pairs: np.ndarray, resamples: int = 2000) -> tuple[float, float, float]:
    """The ratio of the medians of ``pairs`` (n, 2) (estimate / truth) and its 5 % and 95 %
    bootstrap quantiles over resampled starts (a fixed generator: the same rows, the same figures)."""
    if not len(pairs):
        return math.nan, math.nan, math.nan
    pick = np.random.default_rng(0).integers(0, len(pairs), (resamples, len(pairs)))
    boot = np.median(pairs[pick, 0], axis=1) / np.median(pairs[pick, 1], axis=1)
    return float(np.median(pairs[:, 0]) / np.median(pairs[:, 1])), *np.quantile(boot, [0.05, 0.95]).tolist()


def figure(rows: list[dict], path: Path) -> None:
    """Left: each trial's pose error p95 by world and localization (log scale); right: each
    start's cost indicator with the estimated pose against the true pose's."""
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    modes = list(dict.fromkeys(r["localization"] for r in rows))
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8))
    rng = np.random.default_rng(0)
    for i, world in enumerate(worlds):
        for j, mode in enumerate(modes):
            y = [100 * r["pose_error_p95_m"] for r in rows if r["world"] == world and r["localization"] == mode
                 and r["pose_error_p95_m"] is not None]
            x = i * (len(modes) + 1) + j + rng.uniform(-0.2, 0.2, len(y))
            left.scatter(x, np.maximum(y, 0.01), s=14, color=COLOURS.get(mode, "grey"),
                         label=mode if i == 0 else None)
    left.axhline(5.0, color="black", linestyle=":", linewidth=1, label="5 cm")
    left.set_yscale("log")
    left.set_xticks([i * (len(modes) + 1) + (len(modes) - 1) / 2 for i in range(len(worlds))], worlds)
    left.set_ylabel("pose error p95 of a trial (cm)")
    left.set_title("believed position's error (a dot per trial; truth at 0.01)", fontsize=10)
    left.legend(fontsize=8)
    truth = {(r["world"], r["source"], r["trial"]): r["cost_indicator"] for r in rows if r["localization"] == "truth"}
    top = 1.0
    for mode in modes:
        if mode == "truth":
            continue
        pairs = [(truth[(r["world"], r["source"], r["trial"])], r["cost_indicator"]) for r in rows
                 if r["localization"] == mode and (r["world"], r["source"], r["trial"]) in truth]
        if pairs:
            a, b = np.array(pairs, dtype=float).T
            ok = [r["success"] for r in rows if r["localization"] == mode
                  and (r["world"], r["source"], r["trial"]) in truth]
            right.scatter(a, b, s=16, color=COLOURS.get(mode, "grey"), label=mode,
                          marker="o", facecolors=[COLOURS.get(mode, "grey") if k else "none" for k in ok])
            top = max(top, np.nanmax(a), np.nanmax(b))
    right.plot([1, top], [1, top], color="black", linewidth=0.8)
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("cost indicator, true pose")
    right.set_ylabel("cost indicator, estimated pose")
    right.set_title("paired starts (hollow: failed)", fontsize=10)
    right.legend(fontsize=8)
    fig.suptitle(f"FFS on its own pose estimate (ffs-bullet {__version__})", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
