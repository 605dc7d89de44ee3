"""A batch's outputs: the cost-indicator histogram, tables and the summary; on the paper's
hallway (``steinman6``) this is the hallway study (4.2.2, Fig. 11), with the paper's figures
beside ours. Files are written atomically.

``summary.json``  the figures per controller (:mod:`.metrics`), the batch's throughput, and
                  where the files are (``files``)
``histogram.png`` Fig. 11: a panel per controller, bins 0.4 wide on [0, 40]; the caption of a
                  panel counts what is not drawn (above 40, failed, errors)
``table.md``, ``table.csv``  our figures (beside the paper's on its hallway), with 95 %
                  intervals; ``table.md`` ends with a legend (:func:`legend`)
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

from .. import __version__
from ..controllers import controller_class
from ..errors import InputError
from ..world import load_world
from .batch import Batch, BatchRun, finite
from .files import atomic_write, csv_text
from .bootstrap import LEVEL
from .metrics import BAND, RATIO_PENALTY, REFERENCE, SHOWN_MAX, cost, summarize

#: Fig. 11 of the paper and its text (50 trials x 3 sources per controller).
PAPER = {
    "ffs": {"share_1_5": 0.55, "failures": 3},
    "tgs": {"share_1_5": 0.42, "over_40": 2},
    "gacrw": {"share_1_5": 0.24, "over_40": 9},
    "chemotaxis": {"share_1_5": 0.19, "over_40": 16},
}
PAPER["ffs-paper"] = PAPER["ffs"]  # the paper's rules alone: compared with the paper's FFS as well
PAPER_TRIALS = 150
#: The world the paper's hallway study ran in: only its tables get the paper's columns.
PAPER_WORLD = "steinman6"
BIN_WIDTH = 0.4
TITLES = {"ffs": "Force field search", "bayes": "Belief search (infotaxis on its own map)",
          "ffs-paper": "Force field search, the paper's rules alone",
          "gacrw": "Gradient ascent with correlated random walks", "tgs": "Theseus gradient search",
          "chemotaxis": "Chemotaxis", "ga": "Gradient ascent",
          "oracle": "Oracle (privileged: geodesic path, knows the map and the source)",
          "bayes-map": "Belief search handed the floor plan (privileged reference)",
          "bayes-model": "Belief search handed the floor plan and the radio field (privileged reference)"}


def report(batch: Batch, run: BatchRun, folder: str | Path, ratio_penalty: float = RATIO_PENALTY) -> dict:
    """The batch summary: figures per controller, then what this run did (timings last)."""
    return finite({
        "controllers": summarize(run.rows, list(batch.controllers), list(batch.sources), ratio_penalty),
        "ratio_penalty": ratio_penalty,
        "world": load_world(batch.world).name, "sources": list(batch.sources), "trials_per_source": batch.trials,
        "seed": batch.seed, "version": __version__, **run_facts(run, batch.controllers, folder),
    })


def run_facts(run: BatchRun, controllers, folder: str | Path) -> dict:
    """What this run of a batch did: trials, computed, skipped, the folder, wall time, throughput
    and the mean wall time of a trial per controller."""
    walls = {c: [r["wall_time_s"] for r in run.rows if r.get("controller") == c and r.get("wall_time_s") is not None]
             for c in controllers}
    return {"trials": len(run.rows), "computed": run.computed, "skipped": run.skipped,
            "out": str(Path(folder).resolve()), "elapsed_s": run.elapsed_s, "trials_per_min": run.trials_per_min,
            "trial_wall_s_mean": {c: math.fsum(w) / len(w) if w else None for c, w in walls.items()}}


def write_study(folder: str | Path, batch: Batch, run: BatchRun, ratio_penalty: float = RATIO_PENALTY) -> dict:
    """Write summary.json, histogram.png, table.md and table.csv into ``folder``; the summary
    (a failed trial's ratio to the oracle counts at ``ratio_penalty``)."""
    folder = Path(folder)
    summary = report(batch, run, folder, ratio_penalty)
    files = {name: str((folder / name).resolve()) for name in ("summary.json", "table.md", "table.csv",
                                                                "histogram.png")}
    summary["files"] = files
    world = load_world(batch.world).name
    atomic_write(folder / "histogram.png", histogram_png(run.rows, list(batch.controllers), world))
    paper = world == PAPER_WORLD
    table = table_rows(summary["controllers"], paper)
    atomic_write(folder / "table.csv", csv_text(table))
    atomic_write(folder / "table.md", markdown(summary, table, paper))
    atomic_write(folder / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def histogram_png(rows: list[dict], controllers: list[str], world: str) -> bytes:
    """Fig. 11 as PNG bytes: successful trials by cost indicator, a panel per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import MaxNLocator

    edges = np.linspace(0.0, SHOWN_MAX, round(SHOWN_MAX / BIN_WIDTH) + 1)
    fig, axes = plt.subplots(len(controllers), 1, figsize=(8, 1.9 * len(controllers) + 0.6), sharex=True,
                             squeeze=False)
    for ax, c in zip(axes[:, 0], controllers):
        mine = [r for r in rows if r.get("controller") == c]
        shown = [cost(r) for r in mine if r.get("success") and cost(r) is not None and cost(r) <= SHOWN_MAX]
        ax.hist(shown, bins=edges, color="#3b6ea8", edgecolor="white", linewidth=0.3)
        ax.axvspan(*BAND, color="#f2c14e", alpha=0.18, linewidth=0, zorder=0)
        ax.set_ylabel("Frequency")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(TITLES.get(c, c), fontsize=10, loc="left")
        ax.text(0.99, 0.93, _caption(mine), transform=ax.transAxes, ha="right", va="top", fontsize=8)
    axes[-1, 0].set_xlabel("Cost indicator")
    axes[-1, 0].set_xlim(0, SHOWN_MAX)
    fig.suptitle(f"Cost indicator on {world} (bins {BIN_WIDTH} wide; shaded: [1, 5])", fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _caption(rows: list[dict]) -> str:
    costs = [cost(r) for r in rows]
    above = sum(1 for c in costs if c is not None and c > SHOWN_MAX)
    above_failed = sum(1 for r, c in zip(rows, costs) if c is not None and c > SHOWN_MAX and not r.get("success"))
    failed_low = sum(1 for r, c in zip(rows, costs) if c is not None and c <= SHOWN_MAX and not r.get("success"))
    errors = sum(1 for c in costs if c is None)
    parts = [f"{len(rows)} trials; not shown: {above} above {SHOWN_MAX:g} ({above_failed} of them failed)"]
    if failed_low:
        parts.append(f"{failed_low} failed below {SHOWN_MAX:g}")
    if errors:
        parts.append(f"{errors} errors")
    return ", ".join(parts)


def table_rows(figures: dict, paper: bool = False) -> list[dict]:
    """One row per controller: our figures with their intervals (the ratio to the oracle when it
    is in the batch) and, with ``paper``, the paper's (None where it gives none)."""
    ratios = REFERENCE in figures
    out = []
    for c, f in figures.items():
        row = {"controller": c, "trials": f["trials"], "success_rate": f["success_rate"],
               **bounds("success_rate", f), "cost_indicator_median": f["cost_indicator_median"],
               **bounds("cost_indicator_median", f), "cost_indicator_mean": f["cost_indicator_mean"],
               "share_1_5": f["share_1_5"], "over_40": f["over_40"], "failed": f["trials"] - f["successes"],
               "spl": f["spl"]}
        if ratios:
            row.update(ci_ratio_oracle_mean=f["ci_ratio_oracle_mean"], **bounds("ci_ratio_oracle_mean", f),
                       ci_ratio_oracle_median=f["ci_ratio_oracle_median"])
        if paper:
            theirs = PAPER.get(c, {})
            row.update(paper_share_1_5=theirs.get("share_1_5"), paper_over_40=theirs.get("over_40"),
                       paper_failed=theirs.get("failures"), paper_trials=PAPER_TRIALS if theirs else None)
        row["privileged"] = privileged(c)
        out.append(row)
    return out


def bounds(key: str, f: dict) -> dict:
    """``KEY_ci95_low`` and ``KEY_ci95_high`` of the figure ``KEY``'s interval (None without one)."""
    low, high = f.get(f"{key}_ci95") or (None, None)
    return {f"{key}_ci95_low": low, f"{key}_ci95_high": high}


def pct(v) -> str:
    return "—" if v is None else f"{100 * v:.0f} %"


def num(v) -> str:
    return "—" if v is None else f"{v:.2f}"


def with_interval(row: dict, key: str, fmt) -> str:
    """A figure with its 95 % interval in brackets (``fmt`` formats each number)."""
    low, high = row.get(f"{key}_ci95_low"), row.get(f"{key}_ci95_high")
    text = fmt(row.get(key))
    return text if low is None else f"{text} [{fmt(low)}, {fmt(high)}]"


def privileged(controller: str) -> bool:
    """Whether ``controller`` is a privileged reference (False for a name that no longer loads,
    e.g. a plug-in uninstalled since its batch ran)."""
    try:
        return bool(controller_class(controller).privileged)
    except InputError:
        return False


def label(controller: str) -> str:
    """A controller's name as the tables show it: a privileged reference (handed what a robot
    cannot know) is marked so."""
    return f"{controller} (privileged)" if privileged(controller) else controller


def legend(ratio_penalty: float, ratios: bool, privileged: bool = False) -> list[str]:
    """The lines that say what the tables' figures are (and what "privileged" means, if shown)."""
    lines = ["Cost indicator: the path driven to the source over the initial straight distance (1 is a straight "
             "run). The cost figures (median, mean, p90) are over the successful trials only; a failed trial has "
             "none. In [1, 5]: the successful trials whose cost indicator is in [1, 5], over all trials. SPL: the "
             "mean over all trials of success x geodesic / max(path driven, geodesic), the geodesic being the "
             "shortest path from the start to the success radius (a failed trial counts 0)."]
    if ratios:
        lines.append(f"Ratio to the oracle: a trial's cost indicator over the oracle's from the same start; a "
                     f"failed trial counts at {ratio_penalty:g}, and starts where the oracle failed are left out.")
    lines.append(f"In brackets: {100 * LEVEL:.0f} % bootstrap intervals over the starts, paired across the "
                 "controllers (the same resampled starts for each).")
    if privileged:
        lines.append("Privileged: a reference handed what a robot cannot know (the floor plan, the source or the "
                     "simulator's radio field), a bound to compare with, not a searcher a robot could run.")
    return lines


def markdown(summary: dict, table: list[dict], paper: bool = False) -> str:
    """The table in Markdown (ours beside the paper's with ``paper``), the per-source figures and
    the legend."""
    def count(v, n):
        return "—" if v is None else f"{v}/{n}"

    ratios = bool(table) and "ci_ratio_oracle_mean" in table[0]
    title = "Hallway study (paper Fig. 11)" if paper else "Batch"
    lines = [f"{title} on {summary['world']}: sources {', '.join(summary['sources'])}, "
             f"{summary['trials_per_source']} trials each, seed {summary['seed']}.", ""]
    head = ["controller", "trials", "success", "median cost indicator", "mean cost indicator", "SPL"]
    head += ["mean ratio to the oracle"] if ratios else []
    head += ["in [1, 5]", "paper", "above 40", "paper", "failed", "paper"] if paper else \
        ["in [1, 5]", "above 40", "failed"]
    lines += ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
    for r in table:
        n = r["trials"]
        cells = [label(r["controller"]), str(n), with_interval(r, "success_rate", pct),
                 with_interval(r, "cost_indicator_median", num), num(r["cost_indicator_mean"]), num(r["spl"])]
        if ratios:
            cells.append(with_interval(r, "ci_ratio_oracle_mean", num))
        cells.append(pct(r["share_1_5"]))
        if paper:
            pn = r["paper_trials"]
            cells += [pct(r["paper_share_1_5"]), count(r["over_40"], n), count(r["paper_over_40"], pn),
                      count(r["failed"], n), count(r["paper_failed"], pn)]
        else:
            cells += [count(r["over_40"], n), count(r["failed"], n)]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "| controller | source | success | median cost indicator | SPL | in [1, 5] | above 40 |",
              "|---|---|---:|---:|---:|---:|---:|"]
    for c, f in summary["controllers"].items():
        for s, g in f.get("by_source", {}).items():
            lines.append(f"| {label(c)} | {s} | {pct(g['success_rate'])} | {num(g['cost_indicator_median'])} | "
                         f"{num(g['spl'])} | {pct(g['share_1_5'])} | {g['over_40']} |")
    lines += [""] + legend(summary.get("ratio_penalty", RATIO_PENALTY), ratios,
                           any(privileged(r["controller"]) for r in table))
    return "\n".join(lines) + "\n"
