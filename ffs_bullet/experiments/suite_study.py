"""The study of a batch over a suite of worlds: figures over all trials, per world and per world
kind, and the ratio of each controller's cost indicator to the oracle's. Files are written
atomically into the batch folder.

``summary.json``  the keys of a one-world batch summary (``controllers`` over all trials,
                  ``world`` = the suite's name, ``sources`` = ``world/source`` labels, ...), and
                  ``suite``, ``kinds`` {kind: {worlds, controllers}} and ``worlds`` {world:
                  {kind, sources, controllers}}; figures as in :mod:`.metrics`
``ratio_by_kind.png``  per controller, its cost indicator over the oracle's on paired starts per
                  world kind (a failed trial at the ratio penalty)
``histogram.png`` the Fig. 11 histogram over all trials
``table.md``, ``table.csv``  per kind and controller; per world in ``table.md``, and its legend
"""

from __future__ import annotations

import io
import json
from pathlib import Path

from .. import __version__
from .batch import BatchRun, SuiteBatch, finite
from .files import atomic_write, csv_text
from .metrics import RATIO_PENALTY, REFERENCE, ratios, summarize
from .study import bounds, histogram_png, label, legend, num, pct, privileged, run_facts, with_interval

#: Columns of the tables: (key in the figures, heading).
COLUMNS = (("trials", "trials"), ("success_rate", "success"), ("cost_indicator_median", "median cost indicator"),
           ("cost_indicator_p90", "p90 cost indicator"), ("share_1_5", "in [1, 5]"), ("spl", "SPL"),
           ("ci_ratio_oracle_mean", "ratio to the oracle: mean"), ("ci_ratio_oracle_median", "median"),
           ("ci_ratio_oracle_p90", "p90"))
#: The columns shown with their 95 % intervals.
INTERVALS = ("success_rate", "cost_indicator_median", "ci_ratio_oracle_mean")


def suite_report(batch: SuiteBatch, run: BatchRun, folder: str | Path, ratio_penalty: float = RATIO_PENALTY) -> dict:
    controllers = list(batch.controllers)
    by_world = {w.name: [r for r in run.rows if r.get("world") == w.name] for w in batch.suite.worlds}
    kinds = {k: [w for w in batch.suite.worlds if w.kind == k] for k in batch.suite.kinds}
    return finite({
        "controllers": summarize(run.rows, controllers, ratio_penalty=ratio_penalty),
        "ratio_penalty": ratio_penalty,
        "world": batch.suite.name, "sources": [f"{w.name}/{s}" for w in batch.suite.worlds for s in w.sources],
        "trials_per_source": batch.trials, "seed": batch.seed, "version": __version__,
        **run_facts(run, controllers, folder),
        "suite": {"name": batch.suite.name, "file": batch.suite.path, "worlds": len(batch.suite.worlds)},
        "kinds": {k: {"worlds": [w.name for w in ws],
                      "controllers": summarize([r for w in ws for r in by_world[w.name]], controllers,
                                               ratio_penalty=ratio_penalty)}
                  for k, ws in kinds.items()},
        "worlds": {w.name: {"kind": w.kind, "sources": list(w.sources),
                            "controllers": summarize(by_world[w.name], controllers, list(w.sources),
                                                     ratio_penalty)}
                   for w in batch.suite.worlds},
    })


def write_suite_study(folder: str | Path, batch: SuiteBatch, run: BatchRun,
                      ratio_penalty: float = RATIO_PENALTY) -> dict:
    """Write summary.json, ratio_by_kind.png, histogram.png, table.md and table.csv; the summary
    (a failed trial's ratio to the oracle counts at ``ratio_penalty``)."""
    folder = Path(folder)
    summary = suite_report(batch, run, folder, ratio_penalty)
    ratios = REFERENCE in batch.controllers and len(batch.controllers) > 1
    names = ("summary.json", "table.md", "table.csv", "histogram.png") + (("ratio_by_kind.png",) if ratios else ())
    summary["files"] = {name: str((folder / name).resolve()) for name in names}
    atomic_write(folder / "histogram.png", histogram_png(run.rows, list(batch.controllers), batch.suite.name))
    if ratios:
        atomic_write(folder / "ratio_by_kind.png", ratio_png(batch, run.rows, ratio_penalty))
    table = table_rows(summary)
    atomic_write(folder / "table.csv", csv_text(table))
    atomic_write(folder / "table.md", markdown(summary, table))
    atomic_write(folder / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def table_rows(summary: dict) -> list[dict]:
    """One row per (kind, controller), then per controller over all worlds (kind "all")."""
    out = []
    for kind, k in [*summary["kinds"].items(), ("all", summary)]:
        for c, f in k["controllers"].items():
            row = {"kind": kind, "controller": c, "privileged": privileged(c)}
            for key, _ in COLUMNS:
                row[key] = f.get(key)
                if key in INTERVALS:
                    row.update(bounds(key, f))
            out.append(row)
    return out


def _cell(key: str, figures: dict) -> str:
    """A table cell: the figure ``key`` of a table row or of a summary's figures (with its
    interval for the keys of ``INTERVALS``)."""
    if key == "trials":
        return str(figures[key])
    fmt = pct if key in ("success_rate", "share_1_5") else num
    if key not in INTERVALS:
        return fmt(figures.get(key))
    row = figures if f"{key}_ci95_low" in figures else {key: figures.get(key), **bounds(key, figures)}
    return with_interval(row, key, fmt)


def markdown(summary: dict, table: list[dict]) -> str:
    """The per-kind table, then a line per world and controller, then the legend."""
    head = "| kind | controller | " + " | ".join(h for _, h in COLUMNS) + " |"
    rule = "|---|---|" + "---:|" * len(COLUMNS)
    lines = [f"Suite {summary['world']}: {summary['suite']['worlds']} worlds, {summary['trials_per_source']} paired "
             f"starts per source, seed {summary['seed']}.", "", head, rule]
    lines += ["| " + " | ".join([r["kind"], label(r["controller"])] + [_cell(k, r) for k, _ in COLUMNS]) + " |"
              for r in table]
    lines += ["", "| world | kind | controller | " + " | ".join(h for _, h in COLUMNS) + " |",
              "|---|---|---|" + "---:|" * len(COLUMNS)]
    for name, w in summary["worlds"].items():
        for c, f in w["controllers"].items():
            lines.append("| " + " | ".join([name, w["kind"], label(c)] + [_cell(k, f) for k, _ in COLUMNS]) + " |")
    paired = any("ci_ratio_oracle_mean" in f for f in summary["controllers"].values())
    lines += [""] + legend(summary.get("ratio_penalty", RATIO_PENALTY), paired,
                           any(map(privileged, summary["controllers"])))
    return "\n".join(lines) + "\n"


def ratio_png(batch: SuiteBatch, rows: list[dict], penalty: float = RATIO_PENALTY) -> bytes:
    """Per controller (not the oracle), the distribution of its cost indicator over the oracle's
    on paired starts per world kind: a box (quartiles, whiskers at the 10th and 90th
    percentiles) over the trials, succeeded ones as dots and failed ones as crosses at the
    ``penalty`` they count at (starts where the oracle failed are left out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    kinds = list(batch.suite.kinds)
    kind_of = {w.name: w.kind for w in batch.suite.worlds}
    others = [c for c in batch.controllers if c != REFERENCE]
    reference = [r for r in rows if r.get("controller") == REFERENCE]
    fig, axes = plt.subplots(1, len(others), figsize=(max(6.0, 1.0 + 1.5 * len(kinds) * len(others)), 4.6),
                             sharey=True, squeeze=False)
    rng = np.random.default_rng(0)  # jitter of the dots only
    for ax, c in zip(axes[0], others):
        labels = []
        for x, kind in enumerate(kinds):
            mine = [r for r in rows if r.get("controller") == c and kind_of.get(r.get("world")) == kind]
            ok = ratios([r for r in mine if r.get("success")], reference, penalty)
            failed = ratios([r for r in mine if not r.get("success")], reference, penalty)
            values = ok + failed
            labels.append(f"{kind}\nn={len(values)}" + (f", med {np.median(values):.2f}" if values else ""))
            if values:
                ax.boxplot([values], positions=[x], widths=0.5, whis=(10, 90), showfliers=False,
                           medianprops={"color": "#c0392b"})
            ax.scatter(x + rng.uniform(-0.18, 0.18, len(ok)), ok, s=8, color="#3b6ea8", alpha=0.6, zorder=3)
            ax.scatter(x + rng.uniform(-0.18, 0.18, len(failed)), failed, s=22, marker="x", color="#c0392b",
                       zorder=4)
        ax.set_xticks(range(len(kinds)), labels, fontsize=8)
        ax.set_xlim(-0.6, len(kinds) - 0.4)
        ax.set_yscale("log")
        ax.axhline(1.0, color="grey", linewidth=0.6)
        ax.set_title(c, fontsize=10)
        ax.grid(axis="y", which="both", alpha=0.25)
    axes[0, 0].set_ylabel("cost indicator / the oracle's (paired starts)")
    fig.suptitle(f"{batch.suite.name}: cost relative to the oracle per world kind\n(box 25-75 %, whiskers 10-90 %; "
                 f"dots: succeeded, crosses: failed, counted at {penalty:g}; starts the oracle failed left out)",
                 fontsize=9)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
