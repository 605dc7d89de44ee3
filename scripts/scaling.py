"""How the cost of one trial grows with the length of the hallway.

Straight corridors 2 m wide of 1x, 2x and 4x the shipped corridor's 30 m, the source 2 m from the
far end and the start 2 m from the near one, so the search covers the whole length. For each
length and controller: sim time, wall time, decisions, median decision time (ms), the map's
cell count at the end (FFS) and peak memory of a trial run in a fresh process.

    python scripts/scaling.py [--controllers ffs,oracle] [--seeds 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

BASE_LENGTH_M = 30.0
ONE_TRIAL = """
import json, resource, sys
from ffs_bullet.experiments.trial import TrialSpec, run_trial
spec = TrialSpec(world=sys.argv[1], source="A", controller=sys.argv[2], seed=int(sys.argv[3]), start=(2.0, 1.0))
r = run_trial(spec)
print(json.dumps({"success": r.success, "sim_time_s": r.sim_time_s, "wall_time_s": r.wall_time_s, "steps": r.steps,
                  "decision_ms": r.info.get("decision_ms_median"), "cost_indicator": r.cost_indicator,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def corridor(length: float, folder: Path) -> Path:
    path = folder / f"corridor_{int(length)}m.yaml"
    doc = {"name": f"corridor{int(length)}",
           "walls": [{"polyline": [[0, 0], [length, 0], [length, 2], [0, 2]], "closed": True, "thickness": 0.15,
                      "material": "concrete"}],
           "sources": [{"name": "A", "position": [length - 2.0, 1.0]}]}
    path.write_text(yaml.safe_dump(doc))
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controllers", default="ffs,oracle")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for factor in (1, 2, 4):
            world = corridor(BASE_LENGTH_M * factor, Path(tmp))
            for controller in args.controllers.split(","):
                runs = []
                for seed in range(args.seeds):
                    out = subprocess.run([sys.executable, "-c", ONE_TRIAL, str(world), controller, str(seed)],
                                         capture_output=True, text=True, check=True).stdout
                    runs.append(json.loads(out.strip().splitlines()[-1]))
                med = lambda k, runs=runs: statistics.median(r[k] for r in runs if r[k] is not None)  # noqa: E731
                rows.append({"length_m": BASE_LENGTH_M * factor, "controller": controller,
                             "success": sum(r["success"] for r in runs) / len(runs), "sim_time_s": med("sim_time_s"),
                             "wall_time_s": med("wall_time_s"), "decisions": med("steps"),
                             "decision_ms": med("decision_ms"), "peak_mb": med("peak_mb")})
                print(rows[-1], flush=True)
    print("\n| length (m) | controller | success | sim time (s) | wall time (s) | decisions | ms / decision | "
          "peak memory (MB) |\n|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['length_m']:.0f} | {r['controller']} | {100 * r['success']:.0f} % | {r['sim_time_s']:.0f} | "
              f"{r['wall_time_s']:.2f} | {r['decisions']:.0f} | {r['decision_ms']:.2f} | {r['peak_mb']:.0f} |")


if __name__ == "__main__":
    main()
