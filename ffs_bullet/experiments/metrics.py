"""Figures of a batch, per controller, from its trial rows (plain dicts as in ``trials.jsonl``).

The cost indicator is the travel to the source over the initial straight distance (paper 4.2.2;
1 is a straight run). Every trial row carries one, failed trials too (what it was when the
trial stopped); a failed trial never enters a cost figure, so giving up cannot score well.

- ``success_rate``: successes / trials (a trial that raised, an error row, is a failure).
- ``cost_indicator_median`` / ``_mean`` / ``_p90``: over the successful trials only (None when
  none succeeded); the 90th percentile is linear between order statistics.
- ``share_1_5``: successful trials with 1 <= cost indicator <= 5, over all trials (Fig. 11).
- ``over_40``: trials with a cost indicator > 40, failed ones included (beyond Fig. 11's range).
- ``failures``: failed trials by reason (``error`` for trials that raised or crashed twice).
- ``spl``: success weighted by path length (Anderson et al. 2018), the mean over all trials of
  success x geodesic / max(path driven, geodesic), the geodesic being the shortest path from
  the start to the success radius; a failed trial or an error counts 0.
- ``ci_ratio_oracle_mean`` / ``_median`` / ``_p90`` (when the oracle is among the rows): over the
  trials paired with the oracle's trial of the same world, source and trial index (the same
  start), the trial's cost indicator over the oracle's; a failed trial (or an error) counts at
  ``ratio_penalty`` (default 10). Pairs whose oracle trial failed are left out and counted in
  ``ci_ratio_oracle_excluded``; ``ci_ratio_oracle_pairs`` counts the pairs used and
  ``ci_ratio_oracle_penalized`` those of them counted at the penalty.
- ``success_rate_ci95``, ``cost_indicator_median_ci95``, ``ci_ratio_oracle_mean_ci95``: 95 %
  percentile bootstrap intervals ``[low, high]`` (:mod:`.bootstrap`), resampling the starts
  (world, source, trial) the same way for every controller (paired); None when undefined.

Every figure is a function of the set of rows, not of their order (sums are exact, the
bootstrap's seed is fixed and its starts sorted), so a resumed batch reports the same figures as
an uninterrupted one.
"""

from __future__ import annotations

import math
import statistics

import numpy as np

from .bootstrap import interval, resample_counts, weighted_means, weighted_medians

#: The histogram range of the paper's Fig. 11 (cost indicator).
SHOWN_MAX = 40.0
BAND = (1.0, 5.0)
#: The controller other costs are divided by.
REFERENCE = "oracle"
#: The ratio to the oracle a failed trial counts at.
RATIO_PENALTY = 10.0


def cost(row: dict) -> float | None:
    """The row's cost indicator (None for an error row or a non-finite value)."""
    value = row.get("cost_indicator")
    return float(value) if value is not None and math.isfinite(value) else None


def success_cost(row: dict) -> float | None:
    """The cost indicator of a successful trial; None for a failed one."""
    return cost(row) if row.get("success") else None


def in_band(row: dict) -> bool:
    c = success_cost(row)
    return c is not None and BAND[0] <= c <= BAND[1]


def success_weighted(success: bool, path_m: float, geodesic_m: float) -> float:
    """One trial's SPL term: success x geodesic / max(path, geodesic) (0 without a finite geodesic)."""
    if not success or geodesic_m is None or not math.isfinite(geodesic_m):
        return 0.0
    longest = max(path_m, geodesic_m)
    return geodesic_m / longest if longest > 0 else 1.0


def spl_of(row: dict) -> float:
    """The SPL term of a trial row (0 for a failed trial or an error row)."""
    return success_weighted(bool(row.get("success")), row.get("path_length_m") or 0.0, row.get("geodesic_m"))


def figures(rows: list[dict]) -> dict:
    """The figures of one controller's rows (definitions in the module docstring)."""
    n = len(rows)
    costs = sorted(c for c in map(success_cost, rows) if c is not None)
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
        "over_40": sum(1 for c in map(cost, rows) if c is not None and c > SHOWN_MAX),
        "failures": dict(sorted(failures.items())),
        "cost_indicator_p90": p90(costs),
        "spl": math.fsum(map(spl_of, rows)) / n if n else None,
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


def ratio(row: dict, ref: dict, penalty: float = RATIO_PENALTY) -> float | None:
    """``row``'s cost indicator over its paired oracle trial ``ref``'s; ``penalty`` when ``row``
    failed; None (left out) when the oracle's trial failed."""
    d = success_cost(ref)
    if d is None or d <= 0:
        return None
    c = success_cost(row)
    return penalty if c is None else c / d


def ratios(rows: list[dict], reference: list[dict], penalty: float = RATIO_PENALTY) -> list[float]:
    """The ratios (:func:`ratio`) of ``rows`` that have a paired ``reference`` row whose trial
    succeeded, sorted."""
    ref = {pair_key(r): r for r in reference}
    out = (ratio(r, ref[pair_key(r)], penalty) for r in rows if pair_key(r) in ref)
    return sorted(v for v in out if v is not None)


def ratio_figures(rows: list[dict], reference: list[dict], penalty: float = RATIO_PENALTY) -> dict:
    """``ci_ratio_oracle_mean``, ``_median``, ``_p90``, ``_pairs``, ``_penalized`` and ``_excluded``
    of ``rows`` against the oracle's rows."""
    ref = {pair_key(r): r for r in reference}
    paired = [(x, ratio(x, ref[pair_key(x)], penalty)) for x in rows if pair_key(x) in ref]
    r = sorted(v for _, v in paired if v is not None)
    return {"ci_ratio_oracle_mean": math.fsum(r) / len(r) if r else None,
            "ci_ratio_oracle_median": statistics.median(r) if r else None, "ci_ratio_oracle_p90": p90(r),
            "ci_ratio_oracle_pairs": len(r),
            "ci_ratio_oracle_penalized": sum(1 for x, v in paired if v is not None and success_cost(x) is None),
            "ci_ratio_oracle_excluded": len(paired) - len(r)}


def summarize(rows: list[dict], controllers: list[str], sources: list[str] | None = None,
              ratio_penalty: float = RATIO_PENALTY) -> dict:
    """Controller -> figures (with ``by_source`` -> figures when ``sources`` are given, and the
    ratios to the oracle when it is among the controllers)."""
    out = _paired(rows, controllers, ratio_penalty)
    if sources:
        by = {s: _paired([r for r in rows if r.get("source") == s], controllers, ratio_penalty) for s in sources}
        for c in controllers:
            out[c]["by_source"] = {s: by[s][c] for s in sources}
    return out


def _paired(rows: list[dict], controllers: list[str], penalty: float) -> dict:
    """The figures of each controller's rows among ``rows``, with intervals from one resampling
    of the starts shared by all controllers."""
    reference = [r for r in rows if r.get("controller") == REFERENCE] if REFERENCE in controllers else None
    keys = sorted({pair_key(r) for r in rows if r.get("controller") in controllers}, key=repr)
    index = {k: i for i, k in enumerate(keys)}
    counts = resample_counts(len(keys))
    ref = {pair_key(r): r for r in reference or []}
    out = {}
    for c in controllers:
        mine = sorted((r for r in rows if r.get("controller") == c), key=lambda r: index[pair_key(r)])
        f = figures(mine)
        at = np.array([index[pair_key(r)] for r in mine], dtype=int)
        w = counts[:, at]
        f["success_rate_ci95"] = interval(weighted_means([bool(r.get("success")) for r in mine], w))
        ok = [i for i, r in enumerate(mine) if success_cost(r) is not None]
        f["cost_indicator_median_ci95"] = interval(weighted_medians([success_cost(mine[i]) for i in ok], w[:, ok]))
        if reference is not None:
            f.update(ratio_figures(mine, reference, penalty))
            pairs = [(i, ratio(r, ref[pair_key(r)], penalty)) for i, r in enumerate(mine) if pair_key(r) in ref]
            used = [(i, v) for i, v in pairs if v is not None]
            f["ci_ratio_oracle_mean_ci95"] = interval(weighted_means([v for _, v in used],
                                                                     w[:, [i for i, _ in used]]))
        out[c] = f
    return out


def throughput(computed: int, elapsed_s: float) -> float | None:
    """Trials per minute of wall time (None when nothing was computed)."""
    return 60.0 * computed / elapsed_s if computed and elapsed_s > 0 else None
