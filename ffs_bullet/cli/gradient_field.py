"""``ffs-bullet gradient-field``: the paper's Figs. 8/9, analytic travel costs against Monte Carlo."""

from __future__ import annotations

import argparse

from ..analysis.crw import SIGMA
from ..analysis.report import format_table, write_outputs
from ..analysis.study import SweepConfig, run_sweep
from ..experiments.files import output_dir
from .common import add_json, add_out, add_workers, emit_json, parse_values

HELP = "gradient fields (N, m, k): analytic FFS/GACRW costs and their simulation (Figs. 8 and 9)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--vary", required=True, choices=("m", "k"), help="parameter swept on the x axis")
    parser.add_argument("--values", default="2,3,4,5,6,7,8,9,10", help="comma-separated integer values of --vary "
                                                                       "(default 2,...,10)")
    parser.add_argument("--N", type=int, default=100, help="searching-space size in steps (default 100)")
    parser.add_argument("--m", type=int, default=10, help="local basin size in steps when --vary k (default 10)")
    parser.add_argument("--k", type=int, default=15, help="number of local basins when --vary m (default 15)")
    parser.add_argument("--trials", type=int, default=500, help="trials per point (default 500)")
    parser.add_argument("--seed", type=int, default=0, help="master seed (default 0)")
    add_workers(parser)
    parser.add_argument("--max-steps", type=int, default=None, help="step budget per trial (default 30 N)")
    parser.add_argument("--sigma", type=float, default=SIGMA, help="GACRW turning-angle spread in rad (default pi/2)")
    add_out(parser, "out/gradient-field", "output folder for the table (CSV) and the figure (PNG)")
    add_json(parser)


def run(args: argparse.Namespace) -> int:
    sweep = SweepConfig(
        vary=args.vary,
        values=tuple(parse_values(args.values, "--values")),
        N=args.N,
        m=args.m,
        k=args.k,
        trials=args.trials,
        seed=args.seed,
        workers=args.workers,
        max_steps=args.max_steps,
        sigma=args.sigma,
    )
    out = output_dir(args.out)
    rows = run_sweep(sweep, progress=True)
    csv_path, png_path = write_outputs(rows, sweep.vary, out)
    print(format_table(rows, sweep.vary))
    print(f"wrote {csv_path} and {png_path}")
    if args.json:
        emit_json({"vary": sweep.vary, "seed": sweep.seed, "points": rows})
    return 0
