"""``ffs-bullet tune``: tune a controller's parameters over a scenario set with Optuna (TPE, or
a grid sweep), resumable and shareable by several processes, with a held-out evaluation."""

from __future__ import annotations

from dataclasses import replace

from ..errors import InputError
from ..experiments.batch import check_backend
from ..experiments.files import output_dir
from ..experiments.options import add_localization_option, check_seed, settings_from_args
from ..experiments.tuning.scenarios import DEFAULT_SCENARIOS, load_scenarios
from ..experiments.tuning.space import load_space, parse_grid
from ..sim.scene import SimConfig
from ..world import world_names
from .common import add_controller, add_json, add_workers, emit_json

HELP = "tune a controller's parameters over a scenario set (Optuna TPE or a grid; resumable, parallel)"
EPILOG = """\
Parameters (names, defaults and declared ranges: ffs-bullet controllers NAME): every tunable
one is searched over its declared range unless a --space FILE narrows it:
  tune: [eps_hat, tau_G]           search only these
  ranges: {tau_G: [0.02, 0.5]}     inside the declared ranges
  fixed: {zeta_B: 50}              held at a value, not searched
The best parameters land in OUT/best_params.yaml, a --params FILE for run and batch (where
--param [CONTROLLER.]NAME=VALUE sets one more)."""


def add_arguments(p) -> None:
    add_controller(p)
    worlds = ", ".join(world_names())
    p.add_argument("--scenarios", default=str(DEFAULT_SCENARIOS), metavar="FILE",
                   help="scenario set YAML: worlds, sources, starts, tuning/held-out split, objective (default: "
                        f"the shipped steinman6_office set); its worlds are shipped names ({worlds}) or YAML paths")
    p.add_argument("--trials", type=int, help="evaluations in the study (default: 60; a grid runs its points)")
    p.add_argument("--space", metavar="FILE",
                   help="YAML that narrows the search space (tune, ranges, fixed; default: every tunable parameter "
                        "over its declared range)")
    p.add_argument("--grid", metavar="P=A:B:N[,P2=A:B:N]",
                   help="sweep one or two parameters over N values from A to B (on their scale) instead of TPE "
                        "(default: TPE)")
    p.add_argument("--seed", type=int, default=0, help="seed of the trials' starts and of the sampler")
    add_workers(p, "parallel trial workers (processes or Ray tasks)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local worker processes or Ray tasks (pip install 'ffs-bullet[ray]')")
    p.add_argument("--out", "--study", dest="out", default="out/tune", metavar="DIR",
                   help="output folder, which is also the resumable study store (SQLite study, trial rows; "
                        "--study is another name for it): rerun to resume; best parameters, report and figures")
    p.add_argument("--no-progress", action="store_true", help="no progress lines on stderr")
    add_json(p)
    p.add_argument("--physics-hz", type=int, help=f"physics rate (Hz, default {SimConfig.physics_hz})")
    p.add_argument("--control-hz", type=int, help=f"control rate (Hz, default {SimConfig.control_hz})")
    p.add_argument("--radio", metavar="FILE", help="YAML file of radio-model settings (default: the model's own)")
    p.add_argument("--faults", metavar="FILE", help="YAML file of faults to inject in every trial (default: none)")
    p.add_argument("--fault", action="append", metavar="NAME=VALUE", help="set one fault (repeatable)")
    add_localization_option(p)


def run(args) -> int:
    from ..experiments.tuning.report import write_report
    from ..experiments.tuning.runner import Tuning, require_optuna, run_tuning

    require_optuna()
    check_backend(args.backend)
    controller = args.controller
    out = output_dir(args.out)
    scenarios = load_scenarios(args.scenarios, out / "worlds")
    space = load_space(controller, args.space)
    grid = parse_grid(args.grid, space) if args.grid else ()
    settings = settings_from_args(args)
    if scenarios.budget is not None:
        settings = replace(settings, budget=scenarios.budget)
    tuning = Tuning(controller=controller, scenarios=scenarios, space=space, seed=check_seed(args.seed), grid=grid,
                    settings=settings)
    if grid and args.trials is not None:
        raise InputError("a grid runs one evaluation per point; leave --trials out", key="--trials")
    trials = len(tuning.grid_points()) if grid else (60 if args.trials is None else args.trials)
    evaluated = run_tuning(tuning, out, trials, workers=args.workers, backend=args.backend,
                           progress=not args.no_progress)
    summary = write_report(tuning, out, evaluated, trials)
    if args.json:
        emit_json(summary)
        return 0
    print(f"{controller} on {scenarios.name}: best objective {summary['best_objective']:.3f} "
          f"(evaluation #{summary['best_evaluation']} of {summary['evaluations']}), defaults "
          f"{summary['default_objective']:.3f}")
    if summary["heldout_best"] is not None:
        print(f"held-out: tuned {summary['heldout_best']:.3f}, defaults {summary['heldout_default']:.3f}")
    print(f"objective: {summary['objective']}")
    print(f"best parameters: {out}/best_params.yaml; {summary['trials_run']} trials run in "
          f"{summary['elapsed_s']:.0f} s")
    return 0
