"""Do generated worlds load, and does the oracle reach every source in them?

For each kind, generates the worlds of seeds FIRST .. FIRST+COUNT-1, writes them into OUT/worlds,
and runs the oracle (in simulation, the full trial loop) from STARTS sampled starts (trials
0 .. STARTS-1 of seed 0) to every source. A (world, start) pair counts when the oracle reaches
every source from it; the target is COUNT x STARTS of COUNT x STARTS per kind. Trials are
appended to OUT/trials.jsonl as they finish, so a killed run resumes where it stopped.

    python scripts/worldgen_oracle.py --count 100 --starts 3 --workers 2 --out out/worldgen_oracle
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from tqdm import tqdm

from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.worldgen import KINDS, generate, write_world


def one(job: tuple[str, str, int]) -> dict:
    path, source, trial = job
    r = run_trial(TrialSpec(world=path, source=source, controller="oracle", seed=0, trial=trial))
    return {"world": r.world, "source": source, "trial": trial, "success": r.success, "reason": r.reason,
            "cost_indicator": r.cost_indicator, "wall_time_s": r.wall_time_s}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="out/worldgen_oracle")
    args = ap.parse_args(argv)
    out = Path(args.out)
    (out / "worlds").mkdir(parents=True, exist_ok=True)
    log = out / "trials.jsonl"
    done = {}
    if log.exists():
        for line in log.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                done[row["world"], row["source"], row["trial"]] = row
    kinds = args.kinds.split(",")
    jobs, worlds = [], {k: [] for k in kinds}
    t0 = time.perf_counter()
    for kind in kinds:
        for seed in range(args.first, args.first + args.count):
            world = generate(kind, seed)
            path = str(write_world(world, out / "worlds").resolve())
            worlds[kind].append(world)
            jobs += [(path, s, t) for s in world.plan.source_names for t in range(args.starts)
                     if (world.name, s, t) not in done]
    print(f"generated {sum(map(len, worlds.values()))} worlds in {time.perf_counter() - t0:.1f} s; "
          f"{len(jobs)} oracle trials to run, {len(done)} already done", file=sys.stderr)
    ctx = multiprocessing.get_context("spawn")
    with open(log, "a") as fh, ProcessPoolExecutor(args.workers, mp_context=ctx) as pool:
        futures = [pool.submit(one, job) for job in jobs]
        for f in tqdm(as_completed(futures), total=len(futures), unit="trial", file=sys.stderr):
            row = f.result()
            done[row["world"], row["source"], row["trial"]] = row
            fh.write(json.dumps(row) + "\n")
            fh.flush()
    status = 0
    for kind in kinds:
        pairs = ok = trials = trials_ok = 0
        failed = []
        for world in worlds[kind]:
            for t in range(args.starts):
                rows = [done[world.name, s, t] for s in world.plan.source_names]
                pairs += 1
                ok += all(r["success"] for r in rows)
                trials += len(rows)
                trials_ok += sum(r["success"] for r in rows)
                failed += [f"{world.name}/{r['source']}/t{t} ({r['reason']})" for r in rows if not r["success"]]
        print(f"{kind}: oracle reached every source from {ok}/{pairs} (world, start) pairs; {trials_ok}/{trials} "
              f"trials" + (f"; failed: {', '.join(failed[:20])}" if failed else ""))
        status |= ok != pairs
    return status


if __name__ == "__main__":
    sys.exit(main())
