"""``ffs-bullet bench``: speed figures of the testbed on this machine."""

from __future__ import annotations

import tempfile

from ..experiments.bench import batch_throughput, closed_loop_vs_physics, lidar_scan_ms, peak_rss_mb
from ..experiments.options import add_trial_options, settings_from_args
from .common import emit_json, parse_names

HELP = "print speed figures: real-time factors, overhead, laser, radio, FFS and bayes decisions, throughput, memory"


def add_arguments(p) -> None:
    p.add_argument("--world", default="steinman6", help="world for the figures (default steinman6)")
    p.add_argument("--sources", default="A,B,C", help="sources whose trials are timed (default A,B,C)")
    p.add_argument("--seeds", type=int, default=2, help="seeded trials per source (default 2)")
    p.add_argument("--workers", type=int, default=2, help="worker processes for the throughput figure (default 2)")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    add_trial_options(p)


def run(args) -> int:
    from ..radio import rss_points_per_second

    settings = settings_from_args(args)
    sources = parse_names(args.sources, "--sources")
    seeds = range(max(1, args.seeds))
    figures = {"world": args.world, "physics_hz": settings.sim.physics_hz, "control_hz": settings.sim.control_hz}
    ffs = closed_loop_vs_physics(args.world, "ffs", sources, seeds, settings)
    oracle = closed_loop_vs_physics(args.world, "oracle", sources, seeds, settings)
    bayes = closed_loop_vs_physics(args.world, "bayes", sources, seeds, settings)
    figures.update(physics_rtf=ffs["physics_rtf"], closed_loop_rtf=ffs["closed_loop_rtf"],
                   overhead_ratio=ffs["overhead_ratio"], ffs_trial_wall_s_p50=ffs["trial_wall_s_p50"],
                   ffs_decision_ms_p50=ffs["decision_ms_p50"], closed_loop_rtf_oracle=oracle["closed_loop_rtf"],
                   overhead_ratio_oracle=oracle["overhead_ratio"], bayes_decision_ms_p50=bayes["decision_ms_p50"],
                   bayes_trial_wall_s_p50=bayes["trial_wall_s_p50"])
    figures["lidar_scan_ms"] = lidar_scan_ms(args.world, settings)
    figures["rss_points_per_s"] = rss_points_per_second(args.world)
    with tempfile.TemporaryDirectory() as folder:
        figures["trials_per_min"] = batch_throughput(args.world, "ffs", sources, max(2, args.workers), args.workers,
                                                     settings, folder)
    figures["peak_rss_mb"] = peak_rss_mb()
    for key, value in figures.items():
        print(f"{key:>24}: {value:.3f}" if isinstance(value, float) else f"{key:>24}: {value}")
    if args.json:
        emit_json(figures)
    return 0
