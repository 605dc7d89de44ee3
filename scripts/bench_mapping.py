"""Medians of the mapping layer's costs on a realistic scan sequence (ms).

The robot's poses come from oracle trials chained through a world's sources (the decision
poses, one step of 0.488 m apart, where FFS updates its map); at each pose a 360-beam, 10 m
scan with 1 cm range noise is taken by the PyBullet lidar in a scene (``--scans sim``, the
default) or by a physics-free ray cast against the floor plan's wall faces
(``--scans raycast``). The trajectory is driven there and back. Each scan is fused in turn;
after every update the script times what an FFS decision asks of the map:

  update                    LineMap.update on the scan (from scan 100 on)
  detected_cells(0.2)       the cells of S_k after that update
  visible_from(2000)        2,000 targets (cells of S_k) seen from the robot
  compensation              B_k after that update
  compensation_cells(0.2)   the cells of B_k

Run: ``python scripts/bench_mapping.py`` (``--json`` prints one JSON object last).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import numpy as np
import shapely

from ffs_bullet.experiments.recording import TrajectoryLog
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.mapping import LineMap, MappingConfig, synthetic_scan
from ffs_bullet.mapping.geometry import boundary_edges
from ffs_bullet.world import load_world

WARMUP_SCANS = 100
TARGETS = 2000
CELL_M = 0.2


def decision_poses(plan, start, order: str, seed: int) -> list[tuple[float, float, float]]:
    """Believed poses at the decisions of oracle trials from ``start`` through sources ``order``."""
    poses: list[tuple[float, float, float]] = []
    for k, name in enumerate(order):
        log = TrajectoryLog()
        run_trial(TrialSpec(world=plan.name, source=name, controller="oracle", seed=seed, trial=k, start=start),
                  plan=plan, log=log)
        a = log.arrays()
        poses += list(zip(a["decision_x"].tolist(), a["decision_y"].tolist(), a["decision_yaw"].tolist()))
        start = (float(a["x"][-1]), float(a["y"][-1]))
    return poses


def raycast_scans(plan, poses, rng):
    faces = boundary_edges(plan.wall_area)[0]
    for pose in poses:
        yield synthetic_scan(faces, pose, sigma=0.01, rng=rng)


def sim_scans(plan, poses, rng):
    from ffs_bullet.sim.lidar import Lidar
    from ffs_bullet.sim.scene import Scene

    with Scene(plan, poses[0]) as scene:
        lidar = Lidar(scene)
        c = scene.client
        z = c.getBasePositionAndOrientation(scene.robot_id)[0][2]
        for x, y, yaw in poses:
            c.resetBasePositionAndOrientation(scene.robot_id, [x, y, z], c.getQuaternionFromEuler([0, 0, yaw]))
            yield lidar.scan(rng)


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return (time.perf_counter() - t) * 1e3, out


def run(args) -> dict:
    plan = load_world(args.world)
    poses = decision_poses(plan, tuple(args.start), args.sources, args.seed)
    poses = (poses + poses[::-1]) * args.passes
    rng = np.random.default_rng(args.seed)
    scans = (raycast_scans if args.scans == "raycast" else sim_scans)(plan, poses, rng)
    m = LineMap(MappingConfig())
    costs: dict[str, list[float]] = {k: [] for k in
                                     ("update", "detected_cells(0.2)", "visible_from(2000)", "compensation",
                                      "compensation_cells(0.2)")}
    for k, scan in enumerate(scans):
        dt, _ = timed(lambda scan=scan: m.update(scan))
        dc, (centres, _) = timed(lambda: m.detected_cells(CELL_M))
        targets = centres[rng.integers(0, len(centres), TARGETS)] if len(centres) else np.zeros((0, 2))
        dv, _ = timed(lambda scan=scan, targets=targets: m.visible_from(scan.origin[:2], targets))
        db, _ = timed(lambda: m.compensation)
        dbc, _ = timed(lambda: m.compensation_cells(CELL_M))
        if k >= WARMUP_SCANS:
            for name, value in zip(costs, (dt, dc, dv, db, dbc)):
                costs[name].append(value)
    centres, _ = m.detected_cells(CELL_M)
    return {
        "world": plan.name, "scans": args.scans, "scan_count": len(poses), "timed_scans": len(costs["update"]),
        "median_ms": {k: round(statistics.median(v), 3) for k, v in costs.items() if v},
        "p90_ms": {k: round(float(np.percentile(v, 90)), 3) for k, v in costs.items() if v},
        "lines": int(len(m.lines)), "compensation_lines": int(len(m.compensation)),
        "detected_vertices": int(shapely.get_num_coordinates(m.detected)),
        "detected_area_m2": round(float(m.detected.area), 2), "detected_cells": int(len(centres)),
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--world", default="steinman6")
    p.add_argument("--sources", default="BCAB", help="sources visited in turn by the oracle (default BCAB)")
    p.add_argument("--start", type=float, nargs=2, default=(1.0, 1.1), metavar=("X", "Y"))
    p.add_argument("--scans", choices=("sim", "raycast"), default="sim")
    p.add_argument("--passes", type=int, default=1, help="times the trajectory is driven there and back")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    out = run(args)
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{out['world']}: {out['scan_count']} scans ({out['scans']}), medians over scans {WARMUP_SCANS + 1}.."
          f"{out['scan_count']}")
    for name, value in out["median_ms"].items():
        print(f"  {name:<24} {value:7.3f} ms   (p90 {out['p90_ms'][name]:.3f})")
    print(f"  map: {out['lines']} lines, {out['compensation_lines']} compensation lines, S_k "
          f"{out['detected_area_m2']} m2 in {out['detected_vertices']} vertices, {out['detected_cells']} cells")
    return 0


if __name__ == "__main__":
    sys.exit(main())
