"""``ffs-bullet record``: store a trial as a regression recording (``--out``; in a source checkout
the default is its ``tests/recordings/``)."""

from __future__ import annotations

from ..experiments.options import add_trial_options, check_seed, controller_params, default_controller, \
    settings_from_args
from ..experiments.replay import RECORDINGS_DIR, record
from ..errors import InputError
from ..experiments.trial import TrialSpec
from ..world import load_world
from .common import emit_json

HELP = "record a trial (trajectory + metadata) for the regression tests; re-recording needs --force"


def add_arguments(p) -> None:
    p.add_argument("--world", default="steinman6", help="world name or YAML path")
    p.add_argument("--controller", help="controller name (default: the best available)")
    p.add_argument("--source", default="A", help="source name")
    p.add_argument("--seed", type=int, default=0, help="random seed")
    p.add_argument("--trial", type=int, default=0, help="trial index")
    p.add_argument("--out", metavar="DIR", default=str(RECORDINGS_DIR) if RECORDINGS_DIR else None,
                   help="folder of the recording (default: tests/recordings of the source checkout; required "
                        "when ffs-bullet is installed)")
    p.add_argument("--force", action="store_true", help="overwrite an existing recording (a deliberate act)")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    add_trial_options(p)


def run(args) -> int:
    if args.out is None:
        raise InputError("expected a folder for the recording (not running from a source checkout)", key="--out")
    plan = load_world(args.world)
    plan.source(args.source)
    controller = args.controller or default_controller()
    spec = TrialSpec(world=args.world, source=args.source, controller=controller,
                     params=controller_params(controller, args.params, args.param), seed=check_seed(args.seed),
                     trial=check_seed(args.trial, "--trial"))
    result, path = record(spec, settings_from_args(args), args.out, force=args.force)
    if args.json:
        emit_json({**result.to_dict(), "recording": str(path)})
    else:
        print(f"recorded {path} ({result.reason}, cost indicator {result.cost_indicator:.2f})")
    return 0
