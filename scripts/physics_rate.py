"""Choose the physics rate and solver settings by measurement: how far the robot's motion
strays from a converged 480 Hz reference over 10 s programmes of driving and turning.

The same command programmes (20 Hz, acceleration-limited as the motion layer produces them:
straight runs, arcs, turns in place, stops, slaloms) are applied open loop at every rate; the
figures are the largest distance between the trajectories at the control ticks (cm) and the
largest heading difference (rad), over all programmes, and the physics-only real-time factor
(simulated seconds per CPU second).
The reference runs at 480 Hz with the solver iterating to a residual of 1e-7 (PyBullet's own
default): at the scene's residual of 1e-3 the solver stops early, and the less a step moves,
the earlier, so 480 Hz at 1e-3 is itself about 2 cm off, while 960 Hz at 1e-7 is within 1 mm of
the reference. The accuracy rule: within 1 cm of the reference.

    python scripts/physics_rate.py [--solver-iterations N] [--solver-residual R]
                                   [--contact-threshold M] [--no-cone-friction]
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
REFERENCE = SimConfig(physics_hz=480, control_hz=CONTROL_HZ, solver_residual=1e-7)
RATES = (240, 120, 100, 80, 60)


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


def drive(plan, cfg: SimConfig, commands, cone_friction: bool = True) -> tuple[np.ndarray, float]:
    """Poses (x, y, yaw) at the control ticks of ``commands`` and the physics real-time factor
    (of CPU time: on a shared machine it varies less than wall time, and is the same when idle)."""
    poses = []
    with Scene(plan, (0.0, 0.0, 0.0), cfg) as scene:
        scene.client.setPhysicsEngineParameter(enableConeFriction=int(cone_friction))
        r, b = scene.robot.wheel_radius, scene.robot.wheel_separation
        t0 = time.process_time()
        for v, w in commands:
            scene.set_wheel_speeds(*wheel_speeds(v, w, r, b))
            scene.step()
            poses.append(scene.pose())
        cpu = time.process_time() - t0
    return np.array(poses), len(commands) / CONTROL_HZ / cpu


def deviation(poses: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """Largest position (m) and heading (rad) difference between two pose sequences."""
    dyaw = np.remainder(poses[:, 2] - ref[:, 2] + math.pi, 2 * math.pi) - math.pi
    return float(np.hypot(*(poses[:, :2] - ref[:, :2]).T).max()), float(np.abs(dyaw).max())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solver-iterations", type=int, default=SimConfig.solver_iterations)
    parser.add_argument("--solver-residual", type=float, default=SimConfig.solver_residual,
                        help="solver residual threshold (PyBullet's own default is 1e-7)")
    parser.add_argument("--contact-threshold", type=float, default=SimConfig.contact_threshold,
                        help="contact breaking threshold in m (Bullet's own default is 0.02)")
    parser.add_argument("--no-cone-friction", action="store_true", help="pyramid instead of cone friction")
    args = parser.parse_args()
    plan = open_room()
    print(f"solver iterations {args.solver_iterations}, residual threshold {args.solver_residual:g}, contact "
          f"threshold {args.contact_threshold:g} m, cone friction {'off' if args.no_cone_friction else 'on'}; "
          "10 s programmes of driving and turning, 20 Hz commands;")
    print("largest deviation from the converged 480 Hz motion over the programmes")
    print(f"{'physics Hz':>10} {'max dev (cm)':>13} {'max dyaw (rad)':>15} {'physics RTF':>12}")
    rows = {hz: [0.0, 0.0, []] for hz in RATES}
    for name in PROGRAMMES:
        commands = command_sequence(name)
        ref, _ = drive(plan, REFERENCE, commands)
        for hz, row in rows.items():
            cfg = SimConfig(physics_hz=hz, control_hz=CONTROL_HZ, solver_iterations=args.solver_iterations,
                            solver_residual=args.solver_residual, contact_threshold=args.contact_threshold)
            poses, rtf = drive(plan, cfg, commands, cone_friction=not args.no_cone_friction)
            dev, dyaw = deviation(poses, ref)
            row[0], row[1] = max(row[0], dev), max(row[1], dyaw)
            row[2].append(rtf)
    for hz, (dev, dyaw, rtfs) in rows.items():
        print(f"{hz:>10} {100 * dev:>13.2f} {dyaw:>15.4f} {np.median(rtfs):>12.0f}")


if __name__ == "__main__":
    main()
