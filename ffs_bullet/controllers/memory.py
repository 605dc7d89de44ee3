"""What a searcher remembers of the RSS it measured, and the gradient estimate built on it.

Every RSS searcher (FFS, GACRW, TGS, chemotaxis, GA) keeps an :class:`RssMemory` of the visited
positions (m) and the mean reading there (dBm), and estimates the gradient with paper eq. (7):

    g_n = sum over visited x_i with 0 < |x_n - x_i| < eta2 of (z_n - z_i) (x_n - x_i) / |x_n - x_i|^2

(dB/m), evaluated where the robot is: x_n is its position and z_n the mean of the readings it
took there, so when every reading at x_n dropped out there is no z_n and no gradient (zero).
Readings that dropped out (NaN) are ignored; a position where every reading dropped out is not
remembered. Readings are averaged as powers (mW), at one position and over a neighbourhood
alike (:func:`ffs_bullet.observation.mean_dbm`, paper eq. 4).
"""

from __future__ import annotations

import math

import numpy as np

from ..observation import mean_dbm


def rss_gradient(x_n: np.ndarray, z_n: float, xs: np.ndarray, zs: np.ndarray, eta2: float) -> np.ndarray:
    """Paper eq. (7): the RSS gradient (dB/m) at ``x_n`` (m), where ``z_n`` (dBm) was read, from
    the places ``xs`` (m) read ``zs`` (dBm) within ``eta2`` (m); places at x_n itself add nothing."""
    if len(xs) == 0:
        return np.zeros(2)
    d = x_n - xs
    r2 = np.einsum("ij,ij->i", d, d)
    near = (r2 < eta2 * eta2) & (r2 > 1e-12)
    if not near.any():
        return np.zeros(2)
    return ((z_n - zs[near]) / r2[near]) @ d[near]


def mean_power(x: np.ndarray, xs: np.ndarray, zs: np.ndarray, eta1: float) -> float:
    """Paper eq. (4): the mean power (dBm) of the readings of visited positions within ``eta1``
    (m) of ``x``. The text calls it "the mean power value", so the readings are averaged as
    powers (mW) and the mean is returned in dBm; a mean of dBm values would let one deep fade
    drag the average down and make d_hat (eq. 3) overshoot the true distance. NaN without one."""
    d = xs - x
    return mean_dbm(zs[np.einsum("ij,ij->i", d, d) < eta1 * eta1])


class RssMemory:
    """Visited positions (m) and mean readings (dBm), in visiting order, and where the robot was
    at the latest :meth:`observe` with the mean it read there (None if every reading dropped out)."""

    def __init__(self, capacity: int = 256):
        self._xs = np.empty((capacity, 2))
        self._zs = np.empty(capacity)
        self.count = 0
        self.here: np.ndarray | None = None
        self.here_reading: float | None = None

    @property
    def positions(self) -> np.ndarray:
        return self._xs[: self.count]

    @property
    def readings(self) -> np.ndarray:
        return self._zs[: self.count]

    def add(self, position, readings: np.ndarray) -> float | None:
        """Remember the mean (:func:`~ffs_bullet.observation.mean_dbm`) of the finite ``readings``
        (dBm) at ``position``; returns the mean, or None when every reading dropped out."""
        z = mean_dbm(readings)
        if math.isnan(z):
            return None
        if self.count == len(self._zs):
            self._xs = np.concatenate([self._xs, np.empty_like(self._xs)])
            self._zs = np.concatenate([self._zs, np.empty_like(self._zs)])
        self._xs[self.count] = position
        self._zs[self.count] = z
        self.count += 1
        return z

    def observe(self, obs) -> float | None:
        """Remember an observation's trail (readings taken while driving), then its position's
        readings; returns the mean (dBm) at the position, or None if they all dropped out."""
        for xy, readings in zip(obs.trail_positions, obs.trail_rss):
            self.add(xy, readings)
        self.here = np.array(obs.position, dtype=float)
        self.here_reading = self.add(self.here, obs.rss)
        return self.here_reading

    def gradient(self, eta2: float, among: np.ndarray | None = None) -> np.ndarray:
        """Eq. (7) (dB/m) where the robot was at the latest :meth:`observe`, against the remembered
        places (those indexed by ``among``, if given); zero when it read nothing there."""
        if self.here_reading is None:
            return np.zeros(2)
        xs, zs = (self.positions, self.readings) if among is None else (self.positions[among], self.readings[among])
        return rss_gradient(self.here, self.here_reading, xs, zs, eta2)
