"""Tables and figures of a gradient-field sweep: CSV, a text table, and the Figs. 8/9 style plot."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from matplotlib.figure import Figure

from ..errors import InputError

#: Columns of the CSV, in order (costs in steps).
COLUMNS = (
    "value", "N", "m", "k", "trials",
    "ffs_sim", "ffs_sim_lo", "ffs_sim_hi", "ffs_analytic", "ffs_failure_rate",
    "gacrw_sim", "gacrw_sim_lo", "gacrw_sim_hi", "gacrw_analytic", "gacrw_analytic_paper", "gacrw_failure_rate",
    "p_meet", "chi", "escapes_sim", "escapes_analytic",
)
LABELS = {"m": "local basin size m (steps)", "k": "local basin number k"}


def write_csv(rows: list[dict], path: Path) -> Path:
    """Write the sweep table; floats with 6 significant digits."""
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(COLUMNS)
        for row in rows:
            writer.writerow([f"{row[c]:.6g}" if isinstance(row[c], float) else row[c] for c in COLUMNS])
    return path


def _fmt(x: float) -> str:
    return "-" if math.isnan(x) else ("inf" if math.isinf(x) else f"{x:.1f}")


def format_table(rows: list[dict], vary: str) -> str:
    """A Markdown table: simulated means [95 % interval] next to the analytic costs (steps)."""
    lines = [
        f"| {vary} | FFS sim [95 %] | FFS bound | FFS fail | GACRW sim [95 %] | GACRW analytic "
        "| eq. 29 as printed | GACRW fail |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['value']} | {_fmt(r['ffs_sim'])} [{_fmt(r['ffs_sim_lo'])}, {_fmt(r['ffs_sim_hi'])}] | "
            f"{_fmt(r['ffs_analytic'])} | {100 * r['ffs_failure_rate']:.1f} % | "
            f"{_fmt(r['gacrw_sim'])} [{_fmt(r['gacrw_sim_lo'])}, {_fmt(r['gacrw_sim_hi'])}] | "
            f"{_fmt(r['gacrw_analytic'])} | {_fmt(r['gacrw_analytic_paper'])} | {100 * r['gacrw_failure_rate']:.1f} % |"
        )
    return "\n".join(lines)


def plot(rows: list[dict], vary: str, path: Path) -> Path:
    """Analytic curves and simulated means with 95 % intervals against the varied parameter."""
    x = [r["value"] for r in rows]
    fixed = {"m": f"N = {rows[0]['N']}, k = {rows[0]['k']}", "k": f"N = {rows[0]['N']}, m = {rows[0]['m']}"}[vary]
    fig = Figure(figsize=(6.4, 4.6))
    ax = fig.subplots()
    ax.plot(x, [r["ffs_analytic"] for r in rows], "b-", label=r"$S_k^{FFS}$ bound (eq. 18)")
    ax.plot(x, [r["gacrw_analytic"] for r in rows], "r-", label=r"$S_k^{GACRW}$ (model)")
    ax.plot(x, [r["gacrw_analytic_paper"] for r in rows], "r:", label=r"$S_k^{GACRW}$, eq. 29 as printed")
    for algo, style in (("ffs", "bs"), ("gacrw", "ro")):
        mean = [r[f"{algo}_sim"] for r in rows]
        err = [[m - r[f"{algo}_sim_lo"] for m, r in zip(mean, rows)],
               [r[f"{algo}_sim_hi"] - m for m, r in zip(mean, rows)]]
        ax.errorbar(x, mean, yerr=err, fmt=style, mfc="none", capsize=3,
                    label=f"simulation, {algo.upper()} (95 % CI)")
    ax.set_xlabel(LABELS[vary])
    ax.set_ylabel("travel cost (steps)")
    ax.set_title(f"Travel cost vs {vary} ({fixed}, {rows[0]['trials']} trials/point)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return path


def write_outputs(rows: list[dict], vary: str, out_dir) -> tuple[Path, Path]:
    """Write ``gradient_field_<vary>.csv`` and ``.png`` into ``out_dir`` (created if needed)."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output directory ({exc.strerror})", key="--out") from None
    stem = f"gradient_field_{vary}"
    return write_csv(rows, out / f"{stem}.csv"), plot(rows, vary, out / f"{stem}.png")
