"""``ffs-bullet batch``: paired trials of several controllers in parallel, resumable, with the
Fig. 11 histogram and tables written into the output folder."""

from __future__ import annotations

import math
import sys

from ..config import did_you_mean, load_yaml
from ..controllers import controller_class
from ..errors import InputError
from ..experiments.batch import Batch, SuiteBatch, check_backend, run_batch
from ..experiments.files import output_dir
from ..experiments.metrics import RATIO_PENALTY
from ..experiments.options import add_trial_options, check_seed, controller_params, settings_from_args
from ..experiments.study import write_study
from ..experiments.suite_study import write_suite_study
from ..world import load_world
from ..worldgen.suite import load_suite, resolve_suite, suite_names
from .common import DEFAULT_WORLD, PARAMS_EPILOG, add_controller, add_json, add_out, add_source, add_workers, \
    add_world, emit_json, parse_names, sources_of

HELP = "run paired trials of several controllers in parallel (resumable) and summarise them"
EPILOG = PARAMS_EPILOG


def add_arguments(p) -> None:
    add_world(p)
    p.add_argument("--suite", metavar="NAME|YAML",
                   help=f"instead of --world and --source, every world and source of a suite: a shipped suite "
                        f"({', '.join(suite_names())}) or a suite YAML (format: docs/generated-worlds.md); "
                        "generated worlds are written into OUT/worlds (default: none, one world)")
    add_controller(p, several=True)
    add_source(p)
    p.add_argument("--trials", type=int, default=50, help="trials per source and controller")
    p.add_argument("--seed", type=int, default=0, help="random seed of the whole batch")
    add_workers(p, "parallel worker processes or Ray tasks in flight")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local worker processes or Ray tasks (pip install 'ffs-bullet[ray]')")
    add_out(p, "out/batch", "output folder (trials.jsonl, summary.json, tables, histogram); rerun with the same "
                            "arguments to resume, or with more --trials to extend")
    p.add_argument("--ratio-penalty", type=float, default=RATIO_PENALTY, metavar="R",
                   help="the ratio to the oracle a failed trial counts at in the summary's ci_ratio_oracle_* "
                        f"figures (>= 1; reporting only, a batch can be summarised again with another; "
                        f"default {RATIO_PENALTY:g})")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--fresh", action="store_true",
                       help="start again in --out: discard the trials and batch.json there (no other file), e.g. "
                            "after the controllers' code changed, which a resumed batch refuses")
    again.add_argument("--retry-failed", action="store_true",
                       help="run the trials recorded as errors (trials that raised) again, replacing their rows")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_json(p)
    add_trial_options(p)


def run(args) -> int:
    controllers = parse_names(args.controllers, "--controllers")
    if not (math.isfinite(args.ratio_penalty) and args.ratio_penalty >= 1):
        raise InputError(f"expected a number >= 1 (a failure must not beat the oracle), got {args.ratio_penalty:g}",
                         key="--ratio-penalty")
    params = batch_params(controllers, args.params, args.param)
    check_backend(args.backend)
    if args.suite:
        if args.world != DEFAULT_WORLD or args.source is not None:
            raise InputError("a suite names its worlds and sources: leave --world and --source out", key="--suite")
        settings = settings_from_args(args)
        out = output_dir(args.out)  # generated worlds go into OUT/worlds
        suite = load_suite(resolve_suite(args.suite), out / "worlds")
        batch = SuiteBatch(suite=suite, controllers=tuple(controllers), trials=args.trials, seed=check_seed(args.seed),
                           params=params, settings=settings)
        write = write_suite_study
    else:
        plan = load_world(args.world)
        sources = sources_of(plan, args.source)
        settings = settings_from_args(args, plan, sources)
        batch = Batch(world=args.world, controllers=tuple(controllers), sources=tuple(sources), trials=args.trials,
                      seed=check_seed(args.seed), params=params, settings=settings)
        out = output_dir(args.out)
        write = write_study
    result = run_batch(batch, out, workers=args.workers, backend=args.backend, progress=not args.no_progress,
                       fresh=args.fresh, retry_failed=args.retry_failed)
    summary = write(out, batch, result, args.ratio_penalty)
    status = report_errors(result.rows)
    if args.json:
        emit_json(summary)
        return status
    print((out / "table.md").read_text().rstrip())
    rate = summary["trials_per_min"]
    print(f"{summary['computed']} trials run, {summary['skipped']} resumed from {out}/trials.jsonl"
          + (f", {rate:.1f} trials/min" if rate else ""))
    files = summary["files"]
    print(f"summary: {files['summary.json']}")
    print(f"tables: {files['table.md']}, {files['table.csv']}")
    print(f"histogram: {files['histogram.png']}")
    if "ratio_by_kind.png" in files:
        print(f"ratios by kind: {files['ratio_by_kind.png']}")
    return status


def report_errors(rows: list[dict]) -> int:
    """Print each trial recorded as an error (it raised, or its worker died, twice) on stderr, a
    line each with its last exception; the batch's exit status: 1 if there was one, else 0."""
    errors = [r for r in rows if r.get("status") == "error"]
    for r in errors:
        print(f"ffs-bullet: error: trial {r['trial']} of {r['controller']} on {r['world']}, source {r['source']}: "
              f"{' '.join((r.get('errors') or ['unknown error'])[-1].split())}", file=sys.stderr)
    if errors:
        print(f"ffs-bullet: {len(errors)} trial{'s' if len(errors) != 1 else ''} raised; fix the cause and rerun "
              "with --retry-failed to run them again", file=sys.stderr)
    return 1 if errors else 0


def batch_params(controllers: list[str], params_file: str | None, overrides: list[str] | None) -> tuple:
    """Per-controller parameter overrides from ``--params FILE`` and ``--param [CTRL.]NAME=VALUE``.

    A file with a section per controller (``gacrw: {sigma: 1.2}``) gives each controller its own
    section; a flat file applies to every controller. ``--param CTRL.NAME=VALUE`` sets one
    controller's parameter, ``--param NAME=VALUE`` every controller of the batch that has it."""
    data = load_yaml(params_file) if params_file else None
    sectioned = isinstance(data, dict) and (
        "controller" in data or any(c in data and isinstance(data[c], dict) for c in controllers))
    own = {c: [] for c in controllers}
    for item in overrides or []:
        name, sep, value = item.partition("=")
        target, dot, bare = name.strip().rpartition(".")
        if dot:
            if target not in own:
                raise InputError(f"'{target}' is not a controller of this batch", key="--param")
            own[target].append(f"{bare}={value}")
            continue
        takers = [c for c in controllers if bare in controller_class(c).Params.__dataclass_fields__]
        if not takers or not sep:
            known = sorted({n for c in controllers for n in controller_class(c).Params.__dataclass_fields__})
            raise InputError(f"expected [CONTROLLER.]NAME=VALUE naming a parameter of {', '.join(controllers)}, "
                             f"got '{item}'{did_you_mean(bare, known) if sep else ''}", key="--param")
        for c in takers:
            own[c].append(item)
    out = []
    for c in controllers:
        has_file = params_file and (not sectioned or c in data or data.get("controller") == c)
        params = controller_params(c, params_file if has_file else None, own[c])
        if params:
            out.append((c, params))
    return tuple(out)
