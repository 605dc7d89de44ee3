"""The kinematic peer's speed on this machine: ir-sim's real-time factor with a 2D lidar.

ir-sim is a kinematic 2D simulator people pick for robot navigation studies. This script builds
a scene comparable to a search trial: a ring corridor 2 m wide (40 m x 20 m outside), a
differential-drive robot of radius 0.2 m driving at 0.4 m/s, a 360-beam lidar of 10 m scanned
at every 0.1 s step, headless; it times ``--steps`` steps (after one warm-up step) ``--repeats``
times and prints one JSON line: the median real-time factor with and without the lidar
(``irsim_lidar_rtf``, ``irsim_nolidar_rtf``) and ir-sim's version.

ir-sim is not a dependency of this project: run the script from a scratch environment, in the
same sitting as ``ffs-bullet bench --json`` (a machine's speed drifts, so compare ratios of one
sitting only):

    python -m venv /tmp/peer && /tmp/peer/bin/pip install ir-sim pyyaml
    /tmp/peer/bin/python scripts/peer_rtf.py
    ffs-bullet bench --json      # closed_loop_rtf / irsim_lidar_rtf is the peer ratio
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from importlib import metadata
from pathlib import Path

import numpy as np
import yaml

STEP_S = 0.1
OUTER = (40.0, 20.0)
WIDTH = 2.0


def ring_corridor() -> list[list[list[float]]]:
    """The corridor's walls as line strings: the outer and the inner rectangle (m)."""
    (w, h), d = OUTER, WIDTH

    def rectangle(x0, y0, x1, y1):
        return [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]

    return [rectangle(0.0, 0.0, w, h), rectangle(d, d, w - d, h - d)]


def scene(lidar: bool) -> dict:
    """An ir-sim world description of the ring corridor with one robot."""
    robot = {"kinematics": {"name": "diff"}, "shape": {"name": "circle", "radius": 0.2},
             "state": [3.0, 1.0, 0.0], "vel_max": [1.0, 1.0]}
    if lidar:
        robot["sensors"] = [{"type": "lidar2d", "range_min": 0.0, "range_max": 10.0,
                             "angle_range": float(2 * np.pi), "number": 360, "noise": False}]
    walls = [{"shape": {"name": "linestring", "vertices": ring}, "state": [0.0, 0.0, 0.0],
              "kinematics": {"name": "static"}} for ring in ring_corridor()]
    return {"world": {"width": OUTER[0], "height": OUTER[1], "step_time": STEP_S, "sample_time": STEP_S,
                      "offset": [0.0, 0.0], "collision_mode": "stop", "control_mode": "auto"},
            "robot": [robot], "obstacle": walls}


def real_time_factor(world_file: Path, steps: int, repeats: int) -> float:
    """Simulated over wall time of ``steps`` steps, the median of ``repeats`` runs."""
    import irsim

    command = np.array([[0.4], [0.0]])
    walls = []
    for _ in range(repeats):
        env = irsim.make(str(world_file), headless=True, log_level="WARNING")
        env.step(command)
        start = time.perf_counter()
        for _ in range(steps):
            env.step(command)
        walls.append(time.perf_counter() - start)
        env.end(0.0)
    return steps * STEP_S / statistics.median(walls)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300, help="timed steps of 0.1 s per run")
    ap.add_argument("--repeats", type=int, default=3, help="runs; the median is reported")
    args = ap.parse_args(argv)
    figures = {}
    with tempfile.TemporaryDirectory() as folder:
        for lidar in (True, False):
            path = Path(folder) / f"ring_{'lidar' if lidar else 'bare'}.yaml"
            path.write_text(yaml.safe_dump(scene(lidar), sort_keys=False))
            key = "irsim_lidar_rtf" if lidar else "irsim_nolidar_rtf"
            figures[key] = round(real_time_factor(path, args.steps, args.repeats), 1)
    figures["irsim_version"] = metadata.version("ir-sim")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
