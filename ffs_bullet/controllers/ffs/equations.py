"""Force Field Search, paper section 2.1: the equations as pure functions.

Notation follows the paper: x_n is the robot's position (m), z readings in dBm, P0 the
received power at d0 (calibration, eq. 1), eps_hat the assumed lower bound of the multipath
factor, U(x) the unit vector of (x - x_n). Where the extracted text is garbled the reading taken
is stated on each function.
"""

from __future__ import annotations

import math

import numpy as np

from ...vectors import unit_vectors


def distance_lower_bound(p_star_dbm: float, p0_dbm: float, d0: float, eps_hat: float) -> float:
    """Eq. (3): d_hat = d0 * sqrt((1 + eps_hat) * P0 / P*) (m), P0 and P* as linear powers.

    Derivation: P* = P (1 + eps) with P = P0 (d0 / d)^2 (eqs. 1-2); if eps > eps_hat then
    P0 (d0 / d)^2 (1 + eps_hat) < P*, i.e. d > d_hat. In dB: d_hat = d0 * 10^((P0 - P* +
    10 log10(1 + eps_hat)) / 20). Returns 0 for a NaN average (no reading).
    """
    if not math.isfinite(p_star_dbm):
        return 0.0
    return d0 * 10.0 ** ((p0_dbm - p_star_dbm + 10.0 * math.log10(1.0 + eps_hat)) / 20.0)


def transfer_weight(g_hat: np.ndarray, u: np.ndarray, tau: float) -> np.ndarray:
    """Eqs. (9) and (12): w = tau^((1 - g_hat . U) / 2), in [tau, 1] for a unit g_hat.

    The transfer function maps g_hat^T U in [-1, 1] to [tau, 1]: a cell straight up the RSS
    gradient weighs 1, one straight down weighs tau. ``g_hat`` is the unit gradient (zero when
    no gradient is known, which weighs every cell sqrt(tau)).
    """
    return tau ** ((1.0 - u @ g_hat) / 2.0)


def attraction(points: np.ndarray, measure: np.ndarray | float, origin: np.ndarray, g_hat: np.ndarray,
               zeta: float, tau: float, min_distance: float) -> np.ndarray:
    """Eqs. (8)+(10) for cells of C, (11)+(13) for cells of B: F = sum_i w_i zeta m_i U_i / r_i^2.

    Reading taken: each cell's pull is scaled by its measure ``m_i`` (area in m^2 for cells of
    C, length in m for pieces of B), so that the field does not depend on the cell size; zeta
    is then per m^2 (C) or per m (B). ``min_distance`` (m) bounds r from below so a cell under
    the robot cannot dominate.
    """
    if len(points) == 0:
        return np.zeros(2)
    u, r = unit_vectors(points, origin)
    w = transfer_weight(g_hat, u, tau)
    r = np.maximum(r, min_distance)
    return (w * zeta * measure / (r * r)) @ u


def force_direction(f_b: np.ndarray, f_c: np.ndarray) -> np.ndarray:
    """Eq. (14): G = (F(B) + F(C)) / |F(B) + F(C)| (zero when the forces cancel)."""
    total = f_b + f_c
    norm = math.hypot(total[0], total[1])
    return total / norm if norm > 0 else np.zeros(2)


def target_scores(cells: np.ndarray, origin: np.ndarray, g: np.ndarray, tau_g: float, min_distance: float,
                  floor: float = 0.0) -> np.ndarray:
    """Eq. (15)'s objective for every candidate cell: tau_G^((1 - G . U) / 2) / |x_C - x_n|.

    Reading taken: the printed braces hold the transfer term over the distance, so the target is
    the nearest candidate cell roughly along G (tau_G = 0.1 makes a cell at right angles count
    like one sqrt(10) = 3.2 times farther). Cells closer than ``min_distance`` (m, the robot's
    own cell) score -inf; distances below ``floor`` (m) count as ``floor``.
    """
    if len(cells) == 0:
        return np.empty(0)
    u, r = unit_vectors(cells, origin)
    return np.where(r >= min_distance, tau_g ** ((1.0 - u @ g) / 2.0) / np.maximum(r, max(floor, 1e-9)), -np.inf)


def motion_target(cells: np.ndarray, origin: np.ndarray, g: np.ndarray, tau_g: float, min_distance: float,
                  floor: float = 0.0) -> int:
    """Eq. (15): the index of the candidate cell of highest :func:`target_scores`, -1 if none."""
    score = target_scores(cells, origin, g, tau_g, min_distance, floor)
    if not len(score):
        return -1
    i = int(score.argmax())
    return i if math.isfinite(score[i]) else -1
