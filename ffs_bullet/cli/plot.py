"""``ffs-bullet plot TRIAL.npz``: redraw a saved trial (a trajectory file of run or record)."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from .common import add_json, add_out, emit_json

HELP = "redraw a saved trial (.npz of run or record) as a PNG and, with --animate, a movie"
#: What a trajectory file lacks, said whenever a figure is drawn from one.
NO_FRAMES = ("the file keeps no per-decision frames (laser hits, the controller's layers): the figures show the "
             "trajectory and the decisions; run --plot or --animate draws the layers")


def add_arguments(p) -> None:
    p.add_argument("trial", metavar="TRIAL.npz", help="a trajectory file that run or record wrote")
    add_out(p, "out/plot", "output folder for TRIAL.png (and the movie)")
    p.add_argument("--animate", nargs="?", const="gif", choices=("gif", "mp4"), metavar="gif|mp4",
                   help="also write a movie, one frame per decision: a GIF, or an MP4 (needs ffmpeg) (default: none; "
                        "--animate alone: gif)")
    add_json(p)


def run(args) -> int:
    from ..experiments.files import output_dir
    from ..figures.animation import animate_trial, check_format, decision_frames
    from ..figures.plots import plot_trajectory

    path = Path(args.trial)
    arrays, meta, plan = _load(path)
    if args.animate:
        check_format(args.animate)
    out = output_dir(args.out)
    files = {"plot_file": str(plot_trajectory(out / f"{path.stem}.png", plan, arrays, meta).resolve())}
    if args.animate:
        movie = animate_trial(out / f"{path.stem}.{args.animate}", plan, arrays, meta, decision_frames(arrays),
                              args.animate)
        files["animation_file"] = str(movie.resolve())
    if args.json:
        emit_json({"trial": str(path.resolve()), "frames": False, "note": NO_FRAMES, **files})
        return 0
    print(f"note: {NO_FRAMES}")
    for key, label in (("plot_file", "plot"), ("animation_file", "animation")):
        if key in files:
            print(f"{label}: {files[key]}")
    return 0


def _load(path: Path):
    """(arrays, meta, plan) of a trajectory file; a one-line InputError naming it if it is not one."""
    import zipfile

    from ..experiments.recording import load_trajectory
    from ..world import load_world, parse_world

    if not path.is_file():
        raise InputError("no such file: expected a trajectory file (.npz) of run or record", source=str(path))
    try:
        arrays, meta = load_trajectory(path)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise InputError(f"not a trajectory file ({type(exc).__name__}): expected the .npz of run or record",
                         source=str(path)) from None
    spec = meta.get("spec") if isinstance(meta, dict) else None
    missing = [k for k in ("t", "x", "y", "yaw") if k not in arrays]
    if not isinstance(spec, dict) or not {"world", "source", "controller", "seed"} <= set(spec) or missing:
        raise InputError("not a trajectory file: expected the .npz of run or record (a trial's spec in its meta and "
                         "the arrays t, x, y, yaw)", source=str(path))
    document = meta.get("world_document")
    plan = parse_world(document, f"{path} (world {spec['world']})") if document is not None \
        else load_world(spec["world"])
    plan.source(spec["source"])
    return arrays, meta, plan
