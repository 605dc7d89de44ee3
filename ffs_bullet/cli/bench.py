"""``ffs-bullet bench``: speed figures of the testbed on this machine."""

from __future__ import annotations

import tempfile

from ..errors import InputError
from ..experiments.bench import batch_throughput, closed_loop_vs_physics, lidar_scan_ms, peak_rss_mb, setup_seconds
from ..experiments.options import add_trial_options, settings_from_args
from ..world import load_world
from .batch import batch_params
from .common import add_json, add_source, add_workers, add_world, emit_json, sources_of

#: The controllers bench times (FFS, the oracle, bayes); ``--param`` and ``--params`` apply to them.
TIMED = ("ffs", "oracle", "bayes")
HELP = ("print speed figures: real-time factors, overhead, set-up, laser, radio, FFS and bayes decisions, "
        "throughput, memory")


def add_arguments(p) -> None:
    add_world(p)
    add_source(p, default="all")
    p.add_argument("--seeds", type=int, default=2, help="seeded trials per source")
    add_workers(p, "worker processes for the throughput figure")
    p.add_argument("--env-steps", type=int, default=200,
                   help="environment steps timed for the Gymnasium figures, with 1 and 2 workers (0 skips them; "
                        "skipped without Gymnasium)")
    add_json(p)
    add_trial_options(p)


def env_steps_per_second(world: str, steps: int) -> dict:
    """``env_steps_per_s_1`` / ``_2``: Gymnasium environment steps per second with 1 and 2 worker
    processes; nothing when ``steps`` is 0 or Gymnasium is not installed."""
    if steps <= 0:
        return {}
    try:
        from ..envs.bench import env_steps_per_second as measure
    except ModuleNotFoundError:
        return {}
    return {f"env_steps_per_s_{n}": measure(world, n, steps) for n in (1, 2)}


def run(args) -> int:
    from ..radio import rss_points_per_second

    if args.seeds < 1:
        raise InputError(f"expected at least 1 seeded trial per source, got {args.seeds}", key="--seeds")
    plan = load_world(args.world)
    sources = sources_of(plan, args.source)
    params = dict(batch_params(list(TIMED), args.params, args.param))
    settings = settings_from_args(args, plan, sources)
    seeds = range(args.seeds)
    figures = {"world": args.world, "physics_hz": settings.sim.physics_hz, "control_hz": settings.sim.control_hz}
    ffs, oracle, bayes = (closed_loop_vs_physics(args.world, c, sources, seeds, settings, params.get(c, ()))
                          for c in TIMED)
    figures.update(physics_rtf=ffs["physics_rtf"], physics_rtf_empty=ffs["physics_rtf_empty"],
                   closed_loop_rtf=ffs["closed_loop_rtf"],
                   overhead_ratio=ffs["overhead_ratio"], ffs_trial_wall_s_p50=ffs["trial_wall_s_p50"],
                   ffs_decision_ms_p50=ffs["decision_ms_p50"], closed_loop_rtf_oracle=oracle["closed_loop_rtf"],
                   overhead_ratio_oracle=oracle["overhead_ratio"], bayes_decision_ms_p50=bayes["decision_ms_p50"],
                   bayes_trial_wall_s_p50=bayes["trial_wall_s_p50"])
    figures["setup_s"] = setup_seconds(args.world, "ffs", sources, seeds, settings, params.get("ffs", ()))
    figures["lidar_scan_ms"] = lidar_scan_ms(args.world, settings)
    figures["rss_points_per_s"] = rss_points_per_second(args.world)
    with tempfile.TemporaryDirectory() as folder:
        figures["trials_per_min"] = batch_throughput(args.world, "ffs", sources, max(2, args.workers), args.workers,
                                                     settings, folder, params.get("ffs", ()))
    figures.update(env_steps_per_second(args.world, args.env_steps))
    figures["peak_rss_mb"] = peak_rss_mb()
    for key, value in figures.items():
        print(f"{key:>24}: {value:.3f}" if isinstance(value, float) else f"{key:>24}: {value}")
    if args.json:
        emit_json(figures)
    return 0
