"""Realism statistics of an RSS field: log-distance fit, multipath factor, local maxima and basins.

Definitions (docs/radio.md, "Realism statistics"):

* The *1 m-averaged field* P*(x) is the mean linear power over the free space within eta1 = 1 m
  of x (paper eq. 4 with every point of the disc visited), from the noise-free model on a fine
  grid (``step`` = 5 cm, under half a wavelength at 2.4 GHz).
* The *survey grid* is the square grid of 0.6096 m cells (the paper's 2 ft tiles) whose
  centres lie in the free space; statistics are taken at the cell centres.
* *Line of sight* (LOS) cells are those whose direct ray crosses no wall. The log-distance fit
  P*(d) = A - 10 n log10(d / 1 m) is least squares over LOS cells at d >= 1 m, and
  ``shadow_sigma_db`` is its residual standard deviation (the ITU-R P.1238 corridor-LOS
  quantities). eps = P* / P_fit - 1 on the same cells (paper eq. 2); ``eps_p01`` is its 1st
  percentile, to compare with the paper's lower bound eps_hat = -0.65.
* A *local maximum* is a cell whose P* exceeds that of all its (up to 8) neighbours; its *basin*
  is the set of cells whose steepest-ascent walk on the grid ends there. The source's own
  maximum (the one whose basin holds the cell nearest the source) is not counted. Its
  *prominence* is the descent (dB) needed to reach higher ground; ``prominent_maxima`` counts
  those of at least 1 dB. Maxima are listed in order of decreasing P*.
* ``rician_k_db`` is the median over LOS cells of specular over diffuse power.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import shapely

SURVEY_CELL_M = 0.6096  # the paper's 2 ft survey cells
ETA1_M = 1.0  # averaging radius, paper section 4.2
FINE_STEP_M = 0.05
EPS_HAT = -0.65  # the paper's lower bound of the multipath factor
FIELDS_KEPT = 8  # averaged fields a process keeps (the most recently used)
PROMINENT_DB = 1.0  # a maximum this far above the saddle to higher ground is a basin a noisy searcher feels


def grid_cells(plan, spacing: float = SURVEY_CELL_M) -> np.ndarray:
    """Centres (m, (n, 2)) of the square grid of ``spacing`` cells that lie in the free space,
    aligned with the lower-left corner of the plan's bounds, in row-major order."""
    x, y = _axes(plan.bounds, spacing)
    gx, gy = np.meshgrid(x, y)
    inside = shapely.contains_xy(plan.free_space, gx, gy)
    return np.column_stack([gx[inside], gy[inside]])


def _axes(bounds, step: float):
    minx, miny, maxx, maxy = bounds
    return (minx + step / 2 + step * np.arange(max(1, int((maxx - minx) / step))),
            miny + step / 2 + step * np.arange(max(1, int((maxy - miny) / step))))


@dataclass(frozen=True)
class AveragedField:
    """P* on a fine grid: node axes ``x``, ``y`` (m), ``dbm`` (ny, nx), NaN where no free space
    lies within the radius; ``inside`` marks nodes in the free space."""

    x: np.ndarray
    y: np.ndarray
    dbm: np.ndarray
    inside: np.ndarray
    radius: float

    def at(self, xy: np.ndarray) -> np.ndarray:
        """P* (dBm) at the grid node nearest each point of ``xy`` (m)."""
        step = self.x[1] - self.x[0] if len(self.x) > 1 else 1.0
        i = np.clip(np.rint((xy[:, 1] - self.y[0]) / step).astype(int), 0, len(self.y) - 1)
        j = np.clip(np.rint((xy[:, 0] - self.x[0]) / step).astype(int), 0, len(self.x) - 1)
        return self.dbm[i, j]


@functools.lru_cache(maxsize=FIELDS_KEPT)
def averaged_field(model, plan, radius: float = ETA1_M, step: float = FINE_STEP_M) -> AveragedField:
    """The 1 m-averaged field of ``model`` over ``plan``'s free space, computed once per process
    for each (model, plan, radius, step) (models are shared, see :func:`~.model.model_for`)."""
    x, y = _axes(plan.bounds, step)
    gx, gy = np.meshgrid(x, y)
    inside = shapely.contains_xy(plan.free_space, gx, gy)
    power = np.zeros(gx.shape)
    power[inside] = 10.0 ** (model.power_dbm(np.column_stack([gx[inside], gy[inside]])) / 10.0)
    r = int(math.ceil(radius / step))
    k = np.arange(-r, r + 1) * step
    disc = (k[None, :] ** 2 + k[:, None] ** 2 <= radius**2).astype(float)
    total, count = _convolve(power, disc), _convolve(inside.astype(float), disc)
    with np.errstate(invalid="ignore", divide="ignore"):
        dbm = np.where(count > 0.5, 10.0 * np.log10(total / np.maximum(count, 1e-12)), np.nan)
    return AveragedField(x=x, y=y, dbm=dbm, inside=inside, radius=radius)


def _convolve(image: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """'Same'-size 2D convolution by FFT (kernel of odd size, centred)."""
    ky, kx = kernel.shape
    shape = (image.shape[0] + ky - 1, image.shape[1] + kx - 1)
    out = np.fft.irfft2(np.fft.rfft2(image, shape) * np.fft.rfft2(kernel, shape), shape)
    return out[ky // 2: ky // 2 + image.shape[0], kx // 2: kx // 2 + image.shape[1]]


def basins(cells: np.ndarray, values: np.ndarray, spacing: float = SURVEY_CELL_M):
    """Steepest ascent on the cell lattice: (indices of the local maxima, basin label of every
    cell = index of the maximum its walk ends at). Neighbours are the 8 adjacent cells."""
    ij = np.rint((cells - cells.min(axis=0)) / spacing).astype(int)
    grid = np.full(ij.max(axis=0) + 3, -1)
    grid[ij[:, 0] + 1, ij[:, 1] + 1] = np.arange(len(cells))
    best, best_value = np.arange(len(cells)), values.astype(float).copy()
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                nb = grid[ij[:, 0] + 1 + di, ij[:, 1] + 1 + dj]
                ok = nb >= 0
                higher = ok & (values[np.where(ok, nb, 0)] > best_value)
                best[higher], best_value[higher] = nb[higher], values[nb[higher]]
    label = best.copy()
    for _ in range(len(cells)):
        nxt = best[label]
        if np.array_equal(nxt, label):
            break
        label = nxt
    return np.flatnonzero(best == np.arange(len(cells))), label


def prominences(cells: np.ndarray, values: np.ndarray, spacing: float = SURVEY_CELL_M) -> dict[int, float]:
    """Topographic prominence (dB) of every local maximum on the cell lattice: how far one must
    descend from it to reach higher ground (the global maximum: infinity). Union-find over the
    cells in decreasing order; where two regions meet, the one with the lower peak ends."""
    ij = np.rint((cells - cells.min(axis=0)) / spacing).astype(int)
    index = {(int(a), int(b)): k for k, (a, b) in enumerate(ij)}
    parent, peak, out = {}, {}, {}

    def root(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for k in np.argsort(-values, kind="stable"):
        k = int(k)
        parent[k], peak[k] = k, k
        a, b = ij[k]
        roots = {root(n) for n in (index.get((a + da, b + db)) for da in (-1, 0, 1) for db in (-1, 0, 1))
                 if n is not None and n != k and n in parent}
        if not roots:
            continue
        best = max(roots, key=lambda r: values[peak[r]])
        for r in roots - {best}:
            out[peak[r]] = float(values[peak[r]] - values[k])
            parent[r] = best
        parent[k] = best
    for k in parent:
        if root(k) == k:
            out[peak[k]] = math.inf
    return out


def log_distance_fit(d: np.ndarray, p_dbm: np.ndarray) -> tuple[float, float, float]:
    """Least-squares P(d) = A - 10 n log10(d / 1 m): (A dBm, n, residual sigma dB)."""
    x = -10.0 * np.log10(d)
    n, a = np.polyfit(x, p_dbm, 1)
    resid = p_dbm - (a + n * x)
    return float(a), float(n), float(np.std(resid, ddof=2)) if len(d) > 2 else math.nan


def realism_stats(model, plan, source, eta1: float = ETA1_M, spacing: float = SURVEY_CELL_M) -> dict:
    """The statistics of the module docstring for ``model`` of ``source`` in ``plan``."""
    cells = grid_cells(plan, spacing)
    field = averaged_field(model, plan, eta1)
    p_star = field.at(cells)
    parts = model.parts(cells)
    d = np.hypot(*(cells - np.asarray(source.position)).T)
    los = parts.los_loss_db == 0
    fit = los & (d >= 1.0) & np.isfinite(p_star)
    out = {"cells": int(len(cells)), "los_cells": int(los.sum()), "p0_dbm": model.calibration.p0_dbm}
    fit_keys = ("path_loss_exponent", "shadow_sigma_db", "fit_intercept_dbm", "eps_p01", "eps_p05", "eps_min",
                "share_below_eps_hat")
    out.update(dict.fromkeys(fit_keys, math.nan))  # too few line-of-sight cells to fit: NaN (null in JSON)
    if fit.sum() >= 3:
        a, n, sigma = log_distance_fit(d[fit], p_star[fit])
        eps = 10.0 ** ((p_star[fit] - a + 10.0 * n * np.log10(d[fit])) / 10.0) - 1.0
        out.update(path_loss_exponent=n, shadow_sigma_db=sigma, fit_intercept_dbm=a,
                   eps_p01=float(np.percentile(eps, 1)), eps_p05=float(np.percentile(eps, 5)),
                   eps_min=float(eps.min()), share_below_eps_hat=float(np.mean(eps < EPS_HAT)))
    values = np.nan_to_num(p_star, nan=-np.inf)
    maxima, label = basins(cells, values, spacing)
    prominence = prominences(cells, values, spacing)
    own = label[np.argmin(d)]
    others = sorted((int(m) for m in maxima if m != own), key=lambda m: -values[m])
    sizes = {m: int(np.sum(label == m)) * spacing**2 for m in maxima}
    k_ratio = parts.specular_dbm - parts.diffuse_dbm
    out.update(local_maxima=len(others),
               prominent_maxima=sum(prominence[m] >= PROMINENT_DB for m in others),
               basin_sizes_m2=[round(sizes[m], 3) for m in others],
               prominence_db=[round(prominence[m], 2) for m in others],
               source_basin_m2=round(sizes[own], 3),
               local_maxima_xy=[[round(float(v), 3) for v in cells[m]] for m in others],
               rician_k_db=float(np.median(k_ratio[los])) if los.any() else math.nan,
               rician_k_nlos_db=float(np.median(k_ratio[~los])) if (~los).any() else math.nan)
    return out
