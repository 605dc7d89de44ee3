"""Choose the physics rate by measurement: how far the robot's motion at lower physics rates
strays from its motion at 240 Hz over 10 s of driving and turning.

The same command programmes (20 Hz, acceleration-limited as the motion layer produces them:
straight runs, arcs, turns in place, stops, slaloms) are applied open loop at every rate; the
figures are the largest distance between the trajectories at the control ticks (cm) and the
largest heading difference (rad), over all programmes, and the physics-only real-time factor.
480 Hz shows how far 240 Hz itself is from converged.

    python scripts/physics_rate.py [--solver-iterations N]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ffs_bullet.motion.driver import MotionConfig
from ffs_bullet.motion.kinematics import wheel_speeds
from ffs_bullet.sim.scene import Scene, SimConfig
from ffs_bullet.world import parse_world

CONTROL_HZ = 20


#: Segments (duration s, v m/s, omega rad/s) of the three test programmes.
PROGRAMMES = {
    "drive-arc-spin": [(2.0, 0.5, 0.0), (2.0, 0.3, 0.6), (1.5, 0.0, 1.8), (1.0, 0.0, 0.0), (1.5, 0.4, -0.9),
                       (2.0, 0.5, 0.3)],
    "stop-and-go": [(1.0, 0.5, 0.0), (0.8, 0.0, -1.8), (1.2, 0.5, 0.0), (0.8, 0.0, 1.8), (1.2, 0.5, 0.0),
                    (1.0, 0.0, 0.0), (1.0, 0.0, 1.8), (3.0, 0.45, -0.4)],
    "slalom": [(1.0, 0.4, 1.2), (1.0, 0.4, -1.2)] * 5,
}


def command_sequence(programme: str = "drive-arc-spin", seconds: float = 10.0) -> list[tuple[float, float]]:
    """(v, omega) per control tick of a programme, ramped as the motion layer ramps commands
    (m/s, rad/s)."""
    m = MotionConfig()
    dt = 1.0 / CONTROL_HZ
    plan = PROGRAMMES[programme]
    out, v, w = [], 0.0, 0.0
    for duration, v_goal, w_goal in plan:
        for _ in range(int(duration * CONTROL_HZ)):
            v += max(-m.max_accel * dt, min(m.max_accel * dt, v_goal - v))
            w += max(-m.max_turn_accel * dt, min(m.max_turn_accel * dt, w_goal - w))
            out.append((v, w))
    return out[: int(seconds * CONTROL_HZ)]


def open_room():
    """A 20 m x 20 m room, so that no programme touches a wall."""
    return parse_world({"name": "room", "walls": [{"polyline": [[-10, -10], [10, -10], [10, 10], [-10, 10]],
                                                   "closed": True}],
                        "sources": [{"name": "A", "position": [5.0, 5.0]}]}, "room")


def drive(plan, hz: int, commands, solver_iterations: int, solver_residual: float) -> tuple[np.ndarray, float]:
    cfg = SimConfig(physics_hz=hz, control_hz=CONTROL_HZ, solver_iterations=solver_iterations,
                    solver_residual=solver_residual)
    poses = []
    with Scene(plan, (0.0, 0.0, 0.0), cfg) as scene:
        r, b = scene.robot.wheel_radius, scene.robot.wheel_separation
        t0 = time.perf_counter()
        for v, w in commands:
            scene.set_wheel_speeds(*wheel_speeds(v, w, r, b))
            scene.step()
            poses.append(scene.pose())
        wall = time.perf_counter() - t0
    return np.array(poses), len(commands) / CONTROL_HZ / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solver-iterations", type=int, default=SimConfig.solver_iterations)
    parser.add_argument("--solver-residual", type=float, default=SimConfig.solver_residual,
                        help="solver residual threshold (PyBullet's own default is 1e-7)")
    args = parser.parse_args()
    plan = open_room()
    print(f"solver iterations {args.solver_iterations}, residual threshold {args.solver_residual:g}; "
          "10 s programmes of driving and turning, 20 Hz commands;")
    print("largest deviation from the 240 Hz motion over the programmes")
    print(f"{'physics Hz':>10} {'max dev (cm)':>13} {'max dyaw (rad)':>15} {'physics RTF':>12}")
    rows = {hz: [0.0, 0.0, []] for hz in (480, 120, 100, 80, 60, 40, 20)}
    for name in PROGRAMMES:
        commands = command_sequence(name)
        ref, _ = drive(plan, 240, commands, args.solver_iterations, args.solver_residual)
        for hz, row in rows.items():
            poses, rtf = drive(plan, hz, commands, args.solver_iterations, args.solver_residual)
            row[0] = max(row[0], float(np.hypot(*(poses[:, :2] - ref[:, :2]).T).max()))
            row[1] = max(row[1], float(np.abs(np.remainder(poses[:, 2] - ref[:, 2] + math.pi, 2 * math.pi)
                                              - math.pi).max()))
            row[2].append(rtf)
    for hz, (dev, dyaw, rtfs) in rows.items():
        print(f"{hz:>10} {100 * dev:>13.2f} {dyaw:>15.4f} {np.median(rtfs):>12.0f}")


if __name__ == "__main__":
    main()
