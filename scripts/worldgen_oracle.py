"""Do generated worlds load, and does the oracle reach every source in them?

For each kind, generates the worlds of seeds FIRST .. FIRST+COUNT-1 (a suite written to
OUT/suite.yaml, the worlds into OUT/worlds) and runs the oracle, in the full trial loop, from
STARTS sampled starts (trials 0 .. STARTS-1 of seed 0) to every source, as one batch in OUT
(resumable: rerun the same command after a kill). A (world, start) pair counts when the oracle
reaches every source from it; the target is COUNT x STARTS of COUNT x STARTS per kind. The oracle
drives on the true pose unless ``--localization`` says otherwise: the question is whether the
plans are sound, not how well a robot localises in them.

    python scripts/worldgen_oracle.py --count 100 --starts 3 --workers 2 --out out/worldgen_oracle
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ffs_bullet.experiments.batch import SuiteBatch, run_batch
from ffs_bullet.experiments.trial import TrialSettings
from ffs_bullet.localization import MODES, LocalizationConfig
from ffs_bullet.worldgen import KINDS
from ffs_bullet.worldgen.suite import load_suite


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="out/worldgen_oracle")
    ap.add_argument("--localization", choices=MODES, default="truth", help="the pose the oracle drives on")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    kinds = args.kinds.split(",")
    seeds = range(args.first, args.first + args.count)
    lines = [f"name: oracle_{args.first}_{args.first + args.count - 1}", "worlds:"]
    lines += [f"  - {{generate: {{kind: {k}, seed: {s}}}}}" for k in kinds for s in seeds]
    (out / "suite.yaml").write_text("\n".join(lines) + "\n")
    t0 = time.perf_counter()
    suite = load_suite(out / "suite.yaml", out / "worlds")
    print(f"generated and loaded {len(suite.worlds)} worlds in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    settings = TrialSettings(localization=LocalizationConfig(mode=args.localization))
    run = run_batch(SuiteBatch(suite=suite, controllers=("oracle",), trials=args.starts, seed=0, settings=settings),
                    out, workers=args.workers)
    rows = {(r["world"], r["source"], r["trial"]): r for r in run.rows}
    status = 0
    for kind in kinds:
        pairs = ok = 0
        failed = []
        worlds = [w for w in suite.worlds if w.kind == kind]
        for w in worlds:
            for t in range(args.starts):
                mine = [rows[w.name, s, t] for s in w.sources]
                pairs += 1
                ok += all(r["success"] for r in mine)
                failed += [f"{w.name}/{r['source']}/t{t} ({r['reason']})" for r in mine if not r["success"]]
        trials = sum(len(w.sources) for w in worlds) * args.starts
        print(f"{kind}: the oracle reached every source from {ok}/{pairs} (world, start) pairs; "
              f"{trials - len(failed)}/{trials} trials succeeded" + (f"; failed: {', '.join(failed[:20])}" if failed
                                                                      else ""))
        status |= ok != pairs
    print(f"{run.computed} trials run, {run.skipped} resumed, {run.elapsed_s / 60:.1f} min", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
