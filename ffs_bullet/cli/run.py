"""``ffs-bullet run``: one headless trial, with its trajectory file, summary and optional plot."""

from __future__ import annotations

from .. import __version__
from ..figures.animation import FORMATS, check_format
from ..experiments.files import output_dir
from ..experiments.options import add_trial_options, check_seed, controller_params, settings_from_args
from ..experiments.outputs import result_record, run_with_outputs
from ..experiments.trial import TrialSpec
from ..world import load_world
from .common import PARAMS_EPILOG, add_controller, add_json, add_out, add_source, add_world, emit_json, parse_xy, \
    sources_of

HELP = ("run one search trial headless (default: steinman6, its first source, and ffs, the paper's algorithm; "
        "bayes is the strongest searcher shipped)")
EPILOG = PARAMS_EPILOG


def add_arguments(p) -> None:
    add_world(p)
    add_controller(p)
    add_source(p)
    p.add_argument("--seed", type=int, default=0, help="random seed")
    p.add_argument("--trial", type=int, default=0, help="trial index within the seed")
    p.add_argument("--start", metavar="X,Y", help="start position in metres (default: sampled from the seed)")
    add_out(p, "out/run", "output folder for the trajectory (.npz), the summary (.json) and any figure")
    p.add_argument("--plot", action="store_true", help="write a PNG of the trajectory (and FFS's map layers)")
    p.add_argument("--animate", nargs="?", const="gif", choices=FORMATS, metavar="gif|mp4",
                   help="write a movie of the trial, one frame per decision: a GIF, or an MP4 (needs ffmpeg) "
                        "(default: none; --animate alone: gif)")
    add_json(p)
    p.add_argument("--gui", action="store_true", help="show the PyBullet GUI (needs a display)")
    add_trial_options(p)


def run(args) -> int:
    plan = load_world(args.world)
    sources = sources_of(plan, args.source)
    params = controller_params(args.controller, args.params, args.param)
    start = parse_xy(args.start) if args.start else None
    if args.animate:
        check_format(args.animate)
    settings = settings_from_args(args, plan, sources)
    out = output_dir(args.out)
    results = []
    for source in sources:
        spec = TrialSpec(world=args.world, source=source, controller=args.controller, params=params,
                         seed=check_seed(args.seed), trial=check_seed(args.trial, "--trial"), start=start)
        result = run_with_outputs(spec, settings, out, plot=args.plot, animate=args.animate)
        results.append({**result_record(result), **_files(result)})
        if not args.json:
            _print(result)
    if args.json:
        emit_json(results[0] if len(results) == 1 else {"trials": results, "version": __version__})
    return 0


def _print(result) -> None:
    print(f"{result.controller} on {result.world}, source {result.source}: {result.reason} after "
          f"{result.path_length_m:.2f} m (initial distance {result.initial_distance_m:.2f} m, cost indicator "
          f"{result.cost_indicator:.2f}), {result.sim_time_s:.1f} s simulated in {result.wall_time_s:.2f} s, "
          f"{result.collisions} collisions")
    for key, path in _files(result).items():
        print(f"{key.removesuffix('_file')}: {path}")


def _files(result) -> dict[str, str]:
    """Every file the trial wrote: trajectory, summary, and the plot and animation when asked for."""
    files = {"trajectory_file": result.trajectory_file}
    for key in ("summary_file", "plot_file", "animation_file"):
        if key in result.info:
            files[key] = result.info[key]
    return files
