"""The likelihood of ``bayes-model``: the readings around the simulator's own mean field.

For a source in cell c, an observation (:func:`~.likelihood.aggregate`) at x, in the cell of
field row r(x), is modelled as

    z = max(F[r(x), c], floor) + t(x, c) s + u,   t = 1 - exp(-|x - c| / L)

with F the radio model's mean power (:mod:`ffs_bullet.radio.field`), ``floor`` the receiver's
floor, s the model's shadowing (sd ``shadow_sd``, correlation exp(-d / L) between places d
apart, L = ``shadow_corr``; tapered by t near the source, as the model tapers it) and u the
observation's own error: the spread of the model's power within a cell (the diffuse fading and
the rays' interference, ``spread_sd``) and the receiver noise (``noise_sd`` per
reading, quantisation included, through the median of the readings of a place). The joint
density takes Vecchia's nearest-neighbour form as :mod:`.likelihood` does, each observation's
error conditioned on that of its nearest earlier observation, now cell by cell (the taper makes
the covariances depend on the cell), and the innovation is scored with a Student-t of ``dof``
degrees of freedom whose variance is the conditional variance. One hypothesis: the field is the
model's, so there is no exponent or wall loss to infer. Nothing here reads the source's position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .grid import Window
from .likelihood import DEAD_NATS
from .planner import BIN_DB

#: Variance of the median of n Gaussian readings over that of their mean (large n).
MEDIAN_EFFICIENCY = math.pi / 2


@dataclass(frozen=True)
class FieldNoise:
    """The radio model's error around its mean field (dB, m; module docstring)."""

    shadow_sd: float
    shadow_corr: float
    spread_sd: float
    noise_sd: float
    floor_dbm: float
    dof: float = 4.0

    def own_variance(self, count: int, spots: int) -> float:
        """Variance (dB^2) of an observation's own error: the spread within a cell (not averaged
        over the step's spots, which share the source's place in its cell) and the receiver noise
        of ``count`` readings."""
        return self.spread_sd ** 2 + MEDIAN_EFFICIENCY * self.noise_sd ** 2 / count

    def shared(self, taper: np.ndarray, other: np.ndarray) -> np.ndarray:
        """Covariance (dB^2) of the shadowing of two places of tapers ``taper`` and ``other`` (on
        the same cells), before their correlation."""
        return self.shadow_sd ** 2 * taper * other

    @property
    def t_factor(self) -> float:
        """Variance of the Student-t of ``dof`` degrees of freedom over its squared scale."""
        return self.dof / (self.dof - 2.0) if self.dof > 2.5 else 5.0


@dataclass
class FieldReading:
    """One observation at ``xy`` (m): its errors ``error`` z - mean (dB) and tapers ``taper`` on
    every field place, its own error variance ``var_own`` (dB^2) and its nearest earlier
    observation ``parent`` (-1: none)."""

    xy: np.ndarray
    error: np.ndarray
    taper: np.ndarray
    var_own: float
    parent: int = -1


class FieldEvidence:
    """The log-likelihood of all observations on the cells ``cells`` (flat indices of
    ``window``, the field's places in order), with the interface of :class:`~.likelihood.Evidence`:
    ``scores`` (1, len(live)) relative to the best, ``live`` the cells still scored."""

    hypotheses = 1

    def __init__(self, mean_dbm: np.ndarray, window: Window, cells: np.ndarray, noise: FieldNoise):
        self.noise = noise
        self.window = window
        self.cells = np.asarray(cells, dtype=np.int64)
        self.places = window.centres[self.cells]
        self.mean = np.maximum(np.asarray(mean_dbm, dtype=np.float64), noise.floor_dbm)
        self.row_of = np.full(window.count, -1, dtype=np.int64)
        self.row_of[self.cells] = np.arange(len(self.cells))
        self.readings: list[FieldReading] = []
        self._xy = np.empty((0, 2))
        self.live = self.cells.copy()
        self.scores = np.zeros((1, len(self.cells)))

    def row(self, xy: np.ndarray) -> np.ndarray:
        """The field rows of points ``xy`` (n, 2) in m: their cells' places, or the nearest place."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        cell = self.window.cell_of(xy)
        rows = np.where(cell >= 0, self.row_of[np.maximum(cell, 0)], -1)
        for k in np.flatnonzero(rows < 0):
            rows[k] = int(np.argmin(np.hypot(*(self.places - xy[k]).T)))
        return rows

    def taper(self, xy: np.ndarray) -> np.ndarray:
        """t (n, places) of the module docstring for points ``xy`` (n, 2) in m."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        d = np.hypot(self.places[None, :, 0] - xy[:, :1], self.places[None, :, 1] - xy[:, 1:])
        return -np.expm1(-d / self.noise.shadow_corr)

    def nearest(self, points: np.ndarray) -> np.ndarray:
        """Index of the observation nearest to each of ``points`` (n, 2) in m (-1: none yet)."""
        if not len(self._xy):
            return np.full(len(points), -1)
        d = np.hypot(points[:, None, 0] - self._xy[None, :, 0], points[:, None, 1] - self._xy[None, :, 1])
        return np.argmin(d, axis=1)

    def add(self, xy: np.ndarray, z: float, var_own: float, window: Window, sight=None) -> None:
        """Add an observation at ``xy`` (m) of reading ``z`` (dBm) and own error variance
        ``var_own`` (dB^2) and score it on the live cells."""
        xy = np.asarray(xy, dtype=float).reshape(2)
        reading = FieldReading(xy=xy, error=float(z) - self.mean[self.row(xy)[0]], taper=self.taper(xy)[0],
                               var_own=float(var_own), parent=int(self.nearest(xy[None])[0]))
        self.readings.append(reading)
        self._xy = np.vstack([self._xy, xy[None]])
        self.scores = self.scores + self._term(reading, self.row_of[self.live])[None, :]
        self._settle()

    def evaluate(self, window: Window, sight=None) -> None:
        """Score every cell again for every observation."""
        self.live = self.cells.copy()
        self.scores = np.zeros((1, len(self.cells)))
        for reading in self.readings:
            self.scores += self._term(reading, np.arange(len(self.cells)))[None, :]
        self._settle()

    def _settle(self) -> None:
        """Make the best score 0 and drop the cells more than ``DEAD_NATS`` below it."""
        self.scores -= self.scores.max()
        keep = self.scores[0] >= -DEAD_NATS
        if not keep.all():
            self.scores = self.scores[:, keep]
            self.live = self.live[keep]

    def _conditional(self, xy: np.ndarray, taper: np.ndarray, var_own: float, parent: int, at: np.ndarray):
        """The error (dB) expected on field places ``at`` of an observation at ``xy`` (m) whose
        shadowing tapers ``taper`` (on ``at``), given the error of the observation ``parent``
        (-1: none), and its conditional variance (dB^2)."""
        n = self.noise
        var = n.shared(taper, taper) + var_own
        if parent < 0:
            return np.zeros(len(at)), var
        known = self.readings[parent]
        rho = math.exp(-math.dist(xy, known.xy) / n.shadow_corr)
        cov = rho * n.shared(taper, known.taper[at])
        var_known = n.shared(known.taper[at], known.taper[at]) + known.var_own
        return cov / var_known * known.error[at], var - cov * cov / var_known

    def _term(self, reading: FieldReading, at: np.ndarray) -> np.ndarray:
        """The observation's log density on field places ``at``."""
        n = self.noise
        expected, var = self._conditional(reading.xy, reading.taper[at], reading.var_own, reading.parent, at)
        scale2 = var / n.t_factor
        innovation = reading.error[at] - expected
        return -0.5 * np.log(scale2) - 0.5 * (n.dof + 1.0) * np.log1p(innovation ** 2 / (n.dof * scale2))

    def information(self, joint: np.ndarray, cells: np.ndarray, targets: np.ndarray, var_own: np.ndarray) -> np.ndarray:
        """Mutual information (nats) between the source's cell and one observation at each of
        ``targets`` (n, 2) in m, of own error variance ``var_own`` (n,) in dB^2, given the belief
        ``joint`` (1, m) on the flat ``cells`` (m,): the entropy of the predictive mixture of
        Gaussians (on bins of ``BIN_DB``) minus the mean entropy of one Gaussian, each reading's
        mean and variance conditioned on the nearest earlier observation as the likelihood is."""
        weights = joint.sum(axis=0)
        weights = weights / weights.sum()
        at = self.row_of[cells]
        targets = np.asarray(targets, dtype=float).reshape(-1, 2)
        rows = self.row(targets)
        tapers = self.taper(targets)[:, at]
        parents = self.nearest(targets)
        out = np.zeros(len(targets))
        for i, target in enumerate(targets):
            expected, var = self._conditional(target, tapers[i], float(var_own[i]), int(parents[i]), at)
            mean = self.mean[rows[i], at] + expected
            own = float(0.5 * np.log(2 * math.pi * math.e * var) @ weights)
            out[i] = max(0.0, _mixture_entropy(mean, np.sqrt(var), weights) - own)
        return out


def _mixture_entropy(mean: np.ndarray, sd: np.ndarray, weights: np.ndarray) -> float:
    """Differential entropy (nats) of sum w N(mean, sd^2), on bins of ``BIN_DB``."""
    z = np.arange(float((mean - 4 * sd).min()), float((mean + 4 * sd).max()) + BIN_DB, BIN_DB)
    density = (weights / sd) @ np.exp(-0.5 * ((z[None, :] - mean[:, None]) / sd[:, None]) ** 2)
    p = density / density.sum()
    q = p[p > 0]
    return float(-(q * np.log(q)).sum()) + math.log(BIN_DB)
