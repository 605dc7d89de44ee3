"""Percentile bootstrap intervals over a batch's starts, paired across controllers.

A resampling draws the batch's ``n`` starts (world, source, trial) ``n`` times with replacement;
it is kept as counts, ``(resamples, n)``: how often each start was drawn. The same counts weigh
every controller's trial of a start, so the intervals of controllers that share starts are
paired. The seed is fixed, so a summary is the same at every run.
"""

from __future__ import annotations

import numpy as np

RESAMPLES = 2000
LEVEL = 0.95
SEED = 0


def resample_counts(n: int, resamples: int = RESAMPLES, seed: int = SEED) -> np.ndarray:
    """``(resamples, n)`` integer counts: how often each of ``n`` starts is drawn in each resample."""
    if n == 0:
        return np.zeros((resamples, 0), dtype=np.int64)
    picks = np.random.default_rng(seed).integers(0, n, size=(resamples, n))
    flat = (picks + n * np.arange(resamples)[:, None]).ravel()
    return np.bincount(flat, minlength=resamples * n).reshape(resamples, n)


def weighted_means(values, counts: np.ndarray) -> np.ndarray:
    """Per resample, the mean of ``values`` with each taken ``counts[:, i]`` times; NaN where none
    was drawn."""
    values = np.asarray(values, dtype=float)
    total = counts.sum(axis=1)
    sums = counts @ values if len(values) else np.zeros(len(counts))
    return np.divide(sums, total, out=np.full(len(counts), np.nan), where=total > 0)


def weighted_medians(values, counts: np.ndarray) -> np.ndarray:
    """Per resample, the median of ``values`` with each taken ``counts[:, i]`` times (the mean of
    the two middle ones for an even count, as :func:`statistics.median`); NaN where none was drawn."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return np.full(len(counts), np.nan)
    order = np.argsort(values, kind="stable")
    v, cum = values[order], np.cumsum(counts[:, order], axis=1)
    total = cum[:, -1]
    lo = (cum <= ((total - 1) // 2)[:, None]).sum(axis=1)
    hi = (cum <= (total // 2)[:, None]).sum(axis=1)
    mid = 0.5 * (v[np.minimum(lo, len(v) - 1)] + v[np.minimum(hi, len(v) - 1)])
    return np.where(total > 0, mid, np.nan)


def interval(estimates: np.ndarray, level: float = LEVEL) -> list[float] | None:
    """The percentile interval ``[low, high]`` of the resamples' finite ``estimates`` (None if none)."""
    finite = np.asarray(estimates, dtype=float)
    finite = finite[np.isfinite(finite)]
    if len(finite) == 0:
        return None
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(finite, [tail, 100.0 - tail])
    return [float(low), float(high)]
