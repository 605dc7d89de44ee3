"""Speed figures: physics alone vs the closed loop, laser scans, set-up and per-component costs.

The physics-only figure replays a closed-loop trial's own wheel commands open loop in a fresh
scene with the same stepping, so both figures cover the same simulated seconds of the same
robot in the same world; their ratio is what sensing and control add. The same replay on an
empty floor (no walls) shows what the walls cost the physics.
"""

from __future__ import annotations

import resource
import time

import numpy as np

from ..sim.lidar import Lidar
from ..sim.scene import Scene
from ..world import load_world
from .recording import TrajectoryLog
from .trial import TrialSession, TrialSettings, TrialSpec, run_trial


def physics_replay(plan, start, left, right, settings: TrialSettings, walls: bool = True):
    """Wall time (s) to create a scene (``walls=False``: the floor alone) and step it through the
    given wheel commands (rad/s), and the pose it ends at."""
    t0 = time.perf_counter()
    with Scene(plan, start, settings.sim, walls=walls) as scene:
        for wl, wr in zip(left, right):
            scene.set_wheel_speeds(wl, wr)
            scene.step()
        return time.perf_counter() - t0, scene.pose()


def closed_loop_vs_physics(world: str, controller: str, sources, seeds, settings: TrialSettings,
                           params: tuple = ()) -> dict:
    """Real-time factors of the closed loop and of physics alone over the same trials (in the
    world and on an empty floor; ``params`` the controller's parameter overrides), the trials'
    median wall time (s) and the median of all their decision times (ms)."""
    plan = load_world(world)
    sim_time = loop_wall = phys_wall = empty_wall = 0.0
    walls, decisions = [], []
    for source in sources:
        for seed in seeds:
            log = TrajectoryLog()
            t0 = time.perf_counter()
            result = run_trial(TrialSpec(world=world, source=source, controller=controller, params=params, seed=seed),
                               settings, plan=plan, log=log)
            loop_wall += time.perf_counter() - t0
            walls.append(result.wall_time_s)
            decisions.append(result.info.get("decision_ms_median", float("nan")))
            arrays = log.arrays()
            sim_time += result.sim_time_s
            commands = (plan, tuple(result.start), arrays["wheel_left"], arrays["wheel_right"], settings)
            phys_wall += physics_replay(*commands)[0]
            empty_wall += physics_replay(*commands, walls=False)[0]
    return {"sim_time_s": sim_time, "closed_loop_rtf": sim_time / loop_wall, "physics_rtf": sim_time / phys_wall,
            "physics_rtf_empty": sim_time / empty_wall,
            "overhead_ratio": loop_wall / phys_wall, "trial_wall_s_p50": float(np.median(walls)),
            "decision_ms_p50": float(np.nanmedian(decisions)) if np.isfinite(decisions).any() else float("nan")}


def setup_seconds(world: str, controller: str, sources, seeds, settings: TrialSettings, params: tuple = ()) -> float:
    """Median wall time (s) to set a trial up as a batch worker does (world by name, controller,
    radio model, scene), in a process that has run trials of the world before."""
    times = []
    for source in sources:
        for seed in seeds:
            t0 = time.perf_counter()
            with TrialSession(TrialSpec(world=world, source=source, controller=controller, params=params, seed=seed),
                              settings):
                times.append(time.perf_counter() - t0)
    return float(np.median(times))


def batch_throughput(world: str, controller: str, sources, trials: int, workers: int, settings: TrialSettings,
                     folder, params: tuple = ()) -> float:
    """Trials per minute of a fresh batch on ``workers`` worker processes."""
    from .batch import Batch, run_batch

    run = run_batch(Batch(world=world, controllers=(controller,), sources=tuple(sources), trials=trials,
                          params=((controller, params),) if params else (), settings=settings), folder,
                    workers=workers, progress=False)
    return run.trials_per_min


def lidar_scan_ms(world: str, settings: TrialSettings, scans: int = 300) -> float:
    """Median wall time (ms) of one full laser scan in ``world``."""
    plan = load_world(world)
    start = plan.reachable().representative_point()
    rng = np.random.default_rng(0)
    with Scene(plan, (start.x, start.y, 0.3), settings.sim) as scene:
        lidar = Lidar(scene, settings.lidar)
        times = []
        for _ in range(scans):
            t0 = time.perf_counter()
            lidar.scan(rng)
            times.append(time.perf_counter() - t0)
    return 1000.0 * float(np.median(times))


def peak_rss_mb() -> float:
    """Peak resident memory of this process (MB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

