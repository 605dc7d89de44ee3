"""``ffs-bullet record``: store a trial as a regression recording (``--out``; in a source checkout
the default is its ``tests/recordings/``), for ``ffs-bullet replay`` to check later."""

from __future__ import annotations

from ..errors import InputError
from ..experiments.files import output_dir
from ..experiments.options import add_trial_options, check_seed, controller_params, settings_from_args
from ..experiments.replay import RECORDINGS_DIR, check_new, record, recording_path
from ..experiments.trial import TrialSpec
from ..world import load_world
from .common import PARAMS_EPILOG, add_controller, add_json, add_out, add_source, add_world, emit_json, sources_of

HELP = "record a trial (trajectory + metadata) for regression tests (ffs-bullet replay); re-recording needs --force"
EPILOG = PARAMS_EPILOG


def add_arguments(p) -> None:
    add_world(p)
    add_controller(p)
    add_source(p)
    p.add_argument("--seed", type=int, default=0, help="random seed")
    p.add_argument("--trial", type=int, default=0, help="trial index")
    add_out(p, str(RECORDINGS_DIR) if RECORDINGS_DIR else None,
            "folder of the recordings (default: tests/recordings of the source checkout; required when "
            "ffs-bullet is installed)")
    p.add_argument("--force", action="store_true", help="overwrite an existing recording (a deliberate act)")
    add_json(p)
    add_trial_options(p)


def run(args) -> int:
    if args.out is None:
        raise InputError("expected a folder for the recordings (there is no source checkout to default to)",
                         key="--out")
    plan = load_world(args.world)
    sources = sources_of(plan, args.source)
    params = controller_params(args.controller, args.params, args.param)
    settings = settings_from_args(args, plan, sources)
    out = output_dir(args.out)
    specs = [TrialSpec(world=args.world, source=source, controller=args.controller, params=params,
                       seed=check_seed(args.seed), trial=check_seed(args.trial, "--trial")) for source in sources]
    for spec in specs:  # refuse before recording any
        check_new(recording_path(spec, out), args.force)
    recorded = []
    for spec in specs:
        result, path = record(spec, settings, out, force=args.force)
        recorded.append({**result.to_dict(), "recording": str(path)})
        if not args.json:
            print(f"recorded {path} ({result.reason}, cost indicator {result.cost_indicator:.2f})")
    if args.json:
        emit_json(recorded[0] if len(recorded) == 1 else {"recordings": recorded})
    return 0
