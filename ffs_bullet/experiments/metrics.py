"""Figures of a batch, per controller, from its trial rows (plain dicts as in ``trials.jsonl``).

Definitions (the cost indicator CI is travel over initial distance, paper 4.2.2):

- ``success_rate``: successes / trials.
- ``cost_indicator_median`` / ``_mean``: over every trial that produced a result; a failed trial
  enters with the CI it had when it stopped, a lower bound of its cost (a trial that ran out of
  its 60 x travel budget has CI >= 60). Error rows (no result) are left out.
- ``share_1_5``: successful trials with 1 <= CI <= 5, over all trials (the paper's Fig. 11 share).
- ``over_40``: trials with CI > 40, failed ones included (beyond the range of Fig. 11).
- ``failures``: failed trials by reason (``error`` for trials that raised or crashed twice).
- ``cost_indicator_p90``: the 90th percentile of the CIs (linear between order statistics).
- ``ci_ratio_oracle_median`` / ``_p90`` (when the oracle is among the rows): over the trials
  paired with the oracle's trial of the same world, source and trial index (the same start),
  the ratio of the trial's CI to the oracle's; ``ci_ratio_oracle_pairs`` counts them.

Every figure is a function of the set of rows, not of their order (sums are exact), so a
resumed batch reports the same figures as an uninterrupted one.
"""

from __future__ import annotations

import math
import statistics

#: The histogram range of the paper's Fig. 11 (cost indicator).
SHOWN_MAX = 40.0
BAND = (1.0, 5.0)
#: The controller other costs are divided by.
REFERENCE = "oracle"


def cost(row: dict) -> float | None:
    value = row.get("cost_indicator")
    return float(value) if value is not None and math.isfinite(value) else None


def in_band(row: dict) -> bool:
    c = cost(row)
    return bool(row.get("success")) and c is not None and BAND[0] <= c <= BAND[1]


def figures(rows: list[dict]) -> dict:
    """The figures of one controller's rows (definitions in the module docstring)."""
    n = len(rows)
    costs = sorted(c for c in map(cost, rows) if c is not None)
    successes = sum(1 for r in rows if r.get("success"))
    failures: dict[str, int] = {}
    for r in rows:
        if not r.get("success"):
            failures[r.get("reason", "error")] = failures.get(r.get("reason", "error"), 0) + 1
    return {
        "trials": n,
        "successes": successes,
        "success_rate": successes / n if n else None,
        "cost_indicator_median": statistics.median(costs) if costs else None,
        "cost_indicator_mean": math.fsum(costs) / len(costs) if costs else None,
        "share_1_5": sum(map(in_band, rows)) / n if n else None,
        "over_40": sum(1 for c in costs if c > SHOWN_MAX),
        "failures": dict(sorted(failures.items())),
        "cost_indicator_p90": p90(costs),
    }


def p90(values: list[float]) -> float | None:
    """The 90th percentile of ``values`` (linear between order statistics), None if empty."""
    values = sorted(values)
    if len(values) < 2:
        return values[0] if values else None
    return statistics.quantiles(values, n=10, method="inclusive")[-1]


def pair_key(row: dict) -> tuple:
    """What pairs trials of different controllers: the same world, source and trial (start)."""
    return (row.get("world"), row.get("source"), row.get("trial"))


def ratios(rows: list[dict], reference: list[dict]) -> list[float]:
    """CI over the reference's CI for each of ``rows`` that has a paired ``reference`` row, both
    with a result."""
    ref = {pair_key(r): cost(r) for r in reference}
    out = []
    for r in rows:
        c, d = cost(r), ref.get(pair_key(r))
        if c is not None and d is not None and d > 0:
            out.append(c / d)
    return sorted(out)


def ratio_figures(rows: list[dict], reference: list[dict]) -> dict:
    """``ci_ratio_oracle_median``, ``_p90`` and ``_pairs`` of ``rows`` against the oracle's rows."""
    r = ratios(rows, reference)
    return {"ci_ratio_oracle_median": statistics.median(r) if r else None, "ci_ratio_oracle_p90": p90(r),
            "ci_ratio_oracle_pairs": len(r)}


def summarize(rows: list[dict], controllers: list[str], sources: list[str] | None = None) -> dict:
    """Controller -> figures (with ``by_source`` -> figures when ``sources`` are given, and the
    ratios to the oracle when it is among the controllers)."""
    reference = [r for r in rows if r.get("controller") == REFERENCE] if REFERENCE in controllers else None

    def of(subset: list[dict]) -> dict:
        f = figures(subset)
        if reference is not None:
            f.update(ratio_figures(subset, reference))
        return f

    out = {}
    for c in controllers:
        mine = [r for r in rows if r.get("controller") == c]
        out[c] = of(mine)
        if sources:
            out[c]["by_source"] = {s: of([r for r in mine if r.get("source") == s]) for s in sources}
    return out


def throughput(computed: int, elapsed_s: float) -> float | None:
    """Trials per minute of wall time (None when nothing was computed)."""
    return 60.0 * computed / elapsed_s if computed and elapsed_s > 0 else None
