"""The searcher's own radio model: how likely its readings are for a source in each cell.

Nothing here knows the simulator's radio model. For a source in cell c, an observation (the
readings of one step, :func:`aggregate`) taken at x is modelled as

    z = mu_k(x, c) + e,   mu_k = P0 - 10 n_k log10(r / d0) - L_k W(x, c),   r = sqrt(|x - c|^2 + h^2)

with P0 at d0 the transmitter's calibration, h the height between the antennas (the distance
never falls below it), W the walls on the straight path: those of the robot's own map it
crosses (:func:`~ffs_bullet.mapping.crossing_counts`, the two mapped faces of one wall counted
once) and, where it runs through space the laser has not seen, one wall per ``wall_spacing`` of
that stretch (unexplored space is not empty: a building has a wall every few metres, and a
source far in unexplored space is not in line of sight), and
(n_k, L_k) one of a few hypotheses on the path-loss exponent and the loss per wall, each equally
likely a priori and marginalised out. The error e has two parts: s, shared by nearby places
(shadowing, and where the simple law misfits the building), of variance sigma_s^2 and
correlation exp(-d / L) over a distance d; and u, independent between places (small-scale
fading, variance sigma_f^2 per spot, spots ``fading_length`` apart being independent; receiver
noise, sigma_n^2 per reading). So ten readings at one place are one draw of the fading, not ten,
and neighbouring observations share most of their error.

The joint density of the errors of all observations is taken in Vecchia's nearest-neighbour
form: each observation's error is conditioned on that of its nearest earlier observation (the
Gaussian conditional mean and variance of the pair), and the innovation is scored with a
Student-t of ``dof`` degrees of freedom, so a reading far off the law (a deep fade, a spike, a
wall the map has not seen) costs a bounded log-likelihood. The evidence is the sum of the
innovations' log densities per (hypothesis, cell), kept in one array and recomputed from the
stored observations when the grid grows or the map has grown enough to matter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...mapping import crossing_counts
from .grid import Window, unknown_lengths

#: Faces of one wall: crossings closer than this (m) along a path count as one wall.
WALL_MERGE_M = 0.4
#: Bearing sectors (rad) in which the walls between an observation and every cell are counted.
SECTOR_RAD = math.radians(0.25)
#: Cells whose evidence falls this far (nats) below the best are no longer scored.
DEAD_NATS = 60.0


@dataclass(frozen=True)
class LinkModel:
    """The path-loss law and its error (dBm, dB, m); ``exponents`` and ``wall_losses`` are the
    hypotheses' values, paired one to one."""

    p0_dbm: float
    d0: float
    exponents: tuple[float, ...]
    wall_losses: tuple[float, ...]
    height: float = 0.5
    wall_spacing: float = 5.0
    wall_loss_cap: float = 15.0
    sigma_shadow: float = 4.0
    corr_length: float = 3.0
    sigma_fading: float = 3.0
    fading_length: float = 0.1
    dof: float = 4.0

    @property
    def hypotheses(self) -> int:
        return len(self.exponents)

    def log_distance(self, distance: np.ndarray) -> np.ndarray:
        """log10(r / d0) for horizontal ``distance`` (m)."""
        return np.log10(np.sqrt(distance * distance + self.height * self.height) / self.d0)

    def mean_dbm(self, distance: np.ndarray, walls: np.ndarray) -> np.ndarray:
        """mu (K, n) in dBm for ``distance`` (n,) m and ``walls`` (n,) wall equivalents."""
        log_r = self.log_distance(distance)
        return -self.residual(0.0, log_r, self.wall_loss(walls, log_r.dtype))

    def wall_loss(self, walls: np.ndarray, dtype=np.float64) -> np.ndarray:
        """The walls' loss (dB; (K, n), or (1, n) when every hypothesis has the same loss per
        wall): L_k W for few walls, levelling off at ``wall_loss_cap``, cap (1 - exp(-L_k W / cap)),
        since behind many walls the power that arrives has come around them."""
        per_wall = np.unique(self.wall_losses)
        losses = per_wall if len(per_wall) == 1 else self.wall_losses
        rate = np.asarray(losses, dtype=dtype)[:, None] / self.wall_loss_cap
        return (-self.wall_loss_cap * np.expm1(-rate * np.asarray(walls, dtype=dtype)[None, :])).astype(dtype)

    def residual(self, z, log_r: np.ndarray, loss: np.ndarray, p0_share: float = 1.0) -> np.ndarray:
        """z - p0_share P0 + 10 n_k log_r + loss (K, n), in the precision of ``log_r``, with
        ``loss`` the walls' loss (K or 1, n): the error z - mu for a reading z (dBm), and with
        p0_share = 1 - beta and differences of log distances and losses, the innovation of
        z - beta z_parent."""
        dtype = log_r.dtype
        out = np.multiply(np.asarray(self.exponents, dtype=dtype)[:, None] * 10, log_r[None, :])
        out += loss
        out += dtype.type(z - p0_share * self.p0_dbm)
        return out

    def walls(self, crossings: np.ndarray, unseen: np.ndarray) -> np.ndarray:
        """Wall equivalents of paths with ``crossings`` mapped walls and ``unseen`` m of space
        the laser has not seen."""
        return crossings + unseen / self.wall_spacing

    def shared(self, distance: float) -> float:
        """Covariance (dB^2) of the shared error of two places ``distance`` (m) apart."""
        return self.sigma_shadow ** 2 * math.exp(-distance / self.corr_length)

    def log_density(self, innovation: np.ndarray, sd: float) -> np.ndarray:
        """Student-t log density of ``innovation`` (dB) with scale ``sd`` (dB), up to a constant
        that is the same for every cell and hypothesis (computed in place)."""
        dtype = innovation.dtype.type
        np.square(innovation, out=innovation)
        innovation *= dtype(1.0 / (sd * sd * self.dof))
        np.log1p(innovation, out=innovation)
        innovation *= dtype(-0.5 * (self.dof + 1.0))
        return innovation


@dataclass(frozen=True)
class Sight:
    """What the map says about the paths from an observation: its ``lines`` (k, 4) in m and the
    cells of the window the laser has ``seen`` (flat mask: free or a line's)."""

    lines: np.ndarray
    seen: np.ndarray


@dataclass
class Reading:
    """One observation: position ``xy`` (m), central reading ``z`` (dBm), the variance of its
    independent error ``var_own`` (dB^2); its nearest earlier observation ``parent`` (-1: none)
    with the conditional factor ``beta`` and standard deviation ``sd`` (dB) of its error; the
    wall equivalents, their loss (dB; (K or 1, cells), :meth:`LinkModel.wall_loss`) and
    log10(r / d0) to every cell of the window when it was last evaluated."""

    xy: np.ndarray
    z: float
    var_own: float
    parent: int = -1
    beta: float = 0.0
    sd: float = 1.0
    walls: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.float32))
    loss: np.ndarray = field(default_factory=lambda: np.empty((1, 0), dtype=np.float32))
    log_r: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.float32))


def aggregate(positions: np.ndarray, readings: list[np.ndarray], fading_length: float):
    """The readings of one step as one observation, or None when every reading dropped out.

    ``positions`` (k, 2) in m hold the place of each array of ``readings`` (dBm; NaN for a
    reading that dropped out). The readings of one place are summarised by their median (a spike
    moves it little), the places by the mean of their medians as powers (the local mean power the
    path-loss law describes; a deep fade at one place drags it less than a mean in dB would).
    Returns the observation's position (m, the places' mean weighted by their readings), its
    reading (dBm), the number of readings and the number of spots at least ``fading_length`` (m)
    apart among the places."""
    keep = [i for i, r in enumerate(readings) if np.isfinite(r).any()]
    if not keep:
        return None
    values = [np.asarray(readings[i], dtype=float) for i in keep]
    values = [v[np.isfinite(v)] for v in values]
    counts = np.array([len(v) for v in values], dtype=float)
    medians = np.array([np.median(v) for v in values])
    xy = np.asarray(positions, dtype=float)[keep]
    spots = [xy[0]]
    for p in xy[1:]:
        if min(math.dist(p, q) for q in spots) >= fading_length:
            spots.append(p)
    centre = (counts[:, None] * xy).sum(axis=0) / counts.sum()
    power = float(10.0 * np.log10(np.average(10.0 ** (medians / 10.0), weights=counts)))
    return centre, power, int(counts.sum()), len(spots)


class NoiseEstimate:
    """The receiver's per-reading standard deviation (dB), pooled from the spread of the readings
    taken at one place, starting from ``prior_sd`` worth ``prior_dof`` degrees of freedom."""

    def __init__(self, prior_sd: float = 1.5, prior_dof: float = 10.0):
        self.ss = prior_sd ** 2 * prior_dof
        self.dof = prior_dof

    def add(self, readings: np.ndarray) -> None:
        r = np.asarray(readings, dtype=float)
        r = r[np.isfinite(r)]
        if len(r) >= 2:
            self.ss += float(((r - r.mean()) ** 2).sum())
            self.dof += len(r) - 1

    @property
    def sd(self) -> float:
        return math.sqrt(self.ss / self.dof)


class Evidence:
    """The log-likelihood (K hypotheses, cells of a window) of all observations so far, relative
    to its largest value: ``scores`` (K, len(live)) on the flat cells ``live``.

    Cells more than ``DEAD_NATS`` below the best are dropped and no longer scored, so the work of
    an observation follows the cells still in play; a full evaluation (whenever the observations
    have grown fourfold since the last one) scores every cell again from the stored
    observations, with the walls of the current map. When the grid grows, its new cells are
    scored for every observation and the others keep their scores."""

    def __init__(self, model: LinkModel):
        self.model = model
        self.readings: list[Reading] = []
        self._places = np.empty((0, 2))
        self.window: Window | None = None
        self.scores = np.zeros((model.hypotheses, 0), dtype=np.float32)
        self.live = np.empty(0, dtype=np.int64)
        self._offset = 0.0  # what has been taken off the scores to keep the best at 0
        self._evaluated = 0  # observations at the last full evaluation

    @property
    def total(self) -> np.ndarray:
        """The scores on every cell of the window (K, cells), -inf where dropped."""
        out = np.full((self.model.hypotheses, self.window.count if self.window else 0), -np.inf, dtype=np.float32)
        out[:, self.live] = self.scores
        return out

    def add(self, xy: np.ndarray, z: float, var_own: float, window: Window, sight: Sight) -> None:
        """Add an observation at ``xy`` (m) with central reading ``z`` (dBm) and independent
        error variance ``var_own`` (dB^2), and bring the evidence onto ``window`` with the walls
        of ``sight``: the new term on the live cells, or a full evaluation when the window changed
        or the evidence is :meth:`stale`."""
        m = self.model
        reading = Reading(xy=np.asarray(xy, dtype=float), z=float(z), var_own=float(var_own))
        var = m.sigma_shadow ** 2 + reading.var_own
        k = int(self.nearest(reading.xy[None])[0])
        if k >= 0:
            cov = m.shared(math.dist(reading.xy, self.readings[k].xy))
            if cov > 1e-3 * var:
                var_parent = m.sigma_shadow ** 2 + self.readings[k].var_own
                reading.parent, reading.beta = k, cov / var_parent
                var -= cov * cov / var_parent
        reading.sd = math.sqrt(var)
        self.readings.append(reading)
        self._places = np.vstack([self._places, reading.xy[None]])
        if self.window is None or self.stale():
            self.evaluate(window, sight)
            return
        if window != self.window:
            self._grow(window, sight, len(self.readings) - 1)
        self.scores += self._term(reading, sight, self.live)
        self._settle()

    def evaluate(self, window: Window, sight: Sight) -> None:
        """Score every cell of ``window`` again for every observation, the walls counted on
        ``sight``."""
        self.window = window
        self.live = np.arange(window.count)
        self.scores = np.zeros((self.model.hypotheses, window.count), dtype=np.float32)
        self._offset = 0.0
        for reading in self.readings:
            self.scores += self._term(reading, sight, self.live)
        self._evaluated = len(self.readings)
        self._settle()

    def _grow(self, window: Window, sight: Sight, upto: int) -> None:
        """Move the evidence onto ``window``, which holds the current one: the cells it adds are
        scored for the first ``upto`` observations, the others keep their scores."""
        where = window.index_in(self.window)  # each current cell's index in the new window
        for reading in self.readings[:upto]:
            for name in ("walls", "loss", "log_r"):
                kept = getattr(reading, name)
                moved = np.zeros(kept.shape[:-1] + (window.count,), dtype=np.float32)
                moved[..., where] = kept
                setattr(reading, name, moved)
        fresh = np.ones(window.count, dtype=bool)
        fresh[where] = False
        fresh = np.flatnonzero(fresh)
        self.window = window
        scores = np.zeros((self.model.hypotheses, len(fresh)), dtype=np.float32)
        for reading in self.readings[:upto]:
            scores += self._term(reading, sight, fresh)
        self.live = np.concatenate([where[self.live], fresh])
        self.scores = np.concatenate([self.scores, scores - np.float32(self._offset)], axis=1)

    def nearest(self, points: np.ndarray) -> np.ndarray:
        """Index of the observation nearest to each of ``points`` (n, 2) in m (-1: none yet)."""
        if not len(self._places):
            return np.full(len(points), -1)
        d = np.hypot(points[:, None, 0] - self._places[None, :, 0], points[:, None, 1] - self._places[None, :, 1])
        return np.argmin(d, axis=1)

    def stale(self) -> bool:
        """Whether the observations have grown fourfold since the last full evaluation:
        evaluating then keeps every observation's walls close to the current map, and the dropped
        cells' scores exact, at an amortised cost of a third of a scoring per observation."""
        return len(self.readings) >= 4 * max(self._evaluated, 1)

    def _settle(self) -> None:
        """Make the best score 0 and drop the cells more than ``DEAD_NATS`` below it."""
        if not self.scores.size:
            return
        best = float(self.scores.max())
        self.scores -= np.float32(best)
        self._offset += best
        keep = self.scores.max(axis=0) >= -DEAD_NATS
        if not keep.all():
            self.scores = np.compress(keep, self.scores, axis=1)
            self.live = self.live[keep]

    def _term(self, reading: Reading, sight: Sight, cells: np.ndarray) -> np.ndarray:
        """The observation's log-density term (K, len(cells)) on the flat ``cells``, its walls
        and log distances computed now and kept (an earlier observation's are known on every cell
        still scored: the live cells only shrink between full evaluations)."""
        centres = np.take(self.window.centres, cells, axis=0)
        rel = centres - reading.xy
        distance = np.hypot(rel[:, 0], rel[:, 1])
        bearing = np.arctan2(rel[:, 1], rel[:, 0])
        walls = self.model.walls(crossing_counts(reading.xy, centres, sight.lines, WALL_MERGE_M, SECTOR_RAD),
                                 unknown_lengths(self.window, sight.seen, reading.xy, bearing, distance))
        log_r = self.model.log_distance(distance.astype(np.float32))
        walls = walls.astype(np.float32)
        loss = self.model.wall_loss(walls, np.float32)
        if len(reading.walls) != self.window.count:
            reading.walls = np.zeros(self.window.count, dtype=np.float32)
            reading.loss = np.zeros((len(loss), self.window.count), dtype=np.float32)
            reading.log_r = np.zeros(self.window.count, dtype=np.float32)
        reading.walls[cells] = walls
        reading.loss[:, cells] = loss
        reading.log_r[cells] = log_r
        z, share = reading.z, 1.0
        if reading.parent >= 0:
            parent = self.readings[reading.parent]
            beta = np.float32(reading.beta)
            z -= reading.beta * parent.z
            share -= reading.beta
            log_r = log_r - beta * parent.log_r[cells]
            loss = loss - beta * np.take(parent.loss, cells, axis=1)
        return self.model.log_density(self.model.residual(z, log_r, loss, share), reading.sd)
