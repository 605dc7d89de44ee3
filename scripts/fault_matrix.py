"""Every controller under every fault on steinman6: success rate and cost indicator.

Each fault runs as its own resumable batch (paired starts, the same seed for every fault), so a
killed run continues where it stopped. Writes ``fault_matrix.csv`` and ``fault_matrix.md`` into
the output folder and prints the Markdown table. ``--localization`` runs every trial on that
pose estimate (the pose faults then act at the wheel encoders), ``--controllers`` and
``--only`` (faults whose label contains one of the comma-separated words) run a part.

    python scripts/fault_matrix.py [--out out/fault_matrix] [--trials 2] [--sources A,B,C]
        [--localization truth|odometry|scan-matching] [--controllers bayes] [--only pose,slip]
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from ffs_bullet.experiments.batch import Batch, run_batch
from ffs_bullet.experiments.faults import FaultSpec
from ffs_bullet.experiments.metrics import summarize
from ffs_bullet.experiments.trial import TrialSettings
from ffs_bullet.localization import DEFAULT_MODE, LocalizationConfig

FAULTS = {
    "none": FaultSpec(),
    "laser dropout 20 %": FaultSpec(laser_dropout=0.2),
    "laser spurious 5 %": FaultSpec(laser_spurious=0.05),
    "RSS dropout 30 %": FaultSpec(rss_dropout=0.3),
    "RSS spikes 10 % x 20 dB": FaultSpec(rss_spike=0.1, rss_spike_db=20.0),
    "pose noise 5 cm, 0.02 rad": FaultSpec(pose_noise=0.05, pose_yaw_noise=0.02),
    "pose drift 1 cm/s": FaultSpec(pose_drift=0.01),
    "wheel slip (left mu 0.3)": FaultSpec(wheel_slip=0.3),
    "blocked passage 5-35 s": FaultSpec(block_at="midpath", block_size=1.0, block_from=5.0, block_for=30.0),
}
CONTROLLERS = ("ffs", "bayes", "gacrw", "tgs", "chemotaxis", "oracle")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/fault_matrix")
    parser.add_argument("--world", default="steinman6")
    parser.add_argument("--sources", default="A,B,C")
    parser.add_argument("--trials", type=int, default=2, help="trials per source, controller and fault")
    parser.add_argument("--seed", type=int, default=8)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--localization", default=DEFAULT_MODE, help="the pose every trial drives on")
    parser.add_argument("--controllers", default=",".join(CONTROLLERS), help="controllers to run (default: all)")
    parser.add_argument("--only", help="comma-separated words: run the faults whose label has one")
    args = parser.parse_args()
    controllers = tuple(args.controllers.split(","))
    out = Path(args.out)
    localization = LocalizationConfig(mode=args.localization)
    words = args.only.split(",") if args.only else [""]
    rows = []
    for label, spec in FAULTS.items():
        if not any(w in label for w in words):
            continue
        batch = Batch(world=args.world, controllers=controllers, sources=tuple(args.sources.split(",")),
                      trials=args.trials, seed=args.seed,
                      settings=TrialSettings(faults=spec, localization=localization))
        folder = out / label.replace(" ", "_").replace("%", "pc").replace("/", "_").replace(",", "")
        print(f"{label}: {folder}", flush=True)
        run = run_batch(batch, folder, workers=args.workers)
        summary = summarize(run.rows, list(controllers))
        for controller in controllers:
            s = summary[controller]
            rows.append({"fault": label, "controller": controller, "trials": s["trials"],
                         "success_rate": s["success_rate"], "cost_indicator_median": s["cost_indicator_median"],
                         "failures": ";".join(f"{k}:{v}" for k, v in sorted(s["failures"].items()))})
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "fault_matrix.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    table = markdown(rows, controllers)
    (out / "fault_matrix.md").write_text(table)
    print(table)


def markdown(rows: list[dict], controllers) -> str:
    """Success rate and median cost indicator, a row per fault and a column per controller."""
    faults = list(dict.fromkeys(r["fault"] for r in rows))
    cell = {(r["fault"], r["controller"]): r for r in rows}
    lines = ["| fault | " + " | ".join(controllers) + " |", "|---|" + "---|" * len(controllers)]
    for f in faults:
        parts = []
        for c in controllers:
            r = cell[(f, c)]
            median = r["cost_indicator_median"]
            parts.append(f"{100 * r['success_rate']:.0f} % / {median:.2f}" if median is not None else
                         f"{100 * r['success_rate']:.0f} % / -")
        lines.append(f"| {f} | " + " | ".join(parts) + " |")
    return "\n".join(lines) + "\n\nEach cell: success rate / median cost indicator.\n"


if __name__ == "__main__":
    main()
