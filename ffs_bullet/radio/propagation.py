"""Specular propagation: the direct ray, its floor-reflected twin and the wall-image rays, summed
as complex phasors at several frequencies across the channel (vectorised over points).

Each ray of 3D length L (an unfolded image path is straight) carries the amplitude

    a = prod(Gamma) * 10^(-loss / 20) * lambda / (4 pi L),   phase exp(-j k_f L),

relative to sqrt(Pt Gt Gr) (antennas omnidirectional, gains G in every direction): Gamma the
Fresnel coefficient of each bounce at its 3D angle of incidence (TE off walls, TM off the
floor), ``loss`` the transmission loss of every wall the ray crosses. Free space without walls
or floor is exactly Friis: |a|^2 = (lambda / (4 pi L))^2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .images import ImageTree, Walls
from .materials import fresnel_te, fresnel_tm

MIN_PATH_M = 0.05  # rays shorter than this are treated as this long (no singularity at the source)


@dataclass(frozen=True)
class Specular:
    """Per point: ``field`` (points, frequencies) complex sum of all rays, ``los_loss_db`` the
    wall loss of the direct ray, ``los_amp2`` its free-space power gain (lambda / 4 pi L)^2."""

    field: np.ndarray
    los_loss_db: np.ndarray
    los_amp2: np.ndarray


@dataclass(frozen=True)
class RayTracer:
    """The specular rays from one source: geometry, image tree and material coefficients."""

    walls: Walls
    images: ImageTree
    source: np.ndarray  # (2,) m
    source_height: float  # m
    wavelength: float  # carrier (m)
    wavenumbers: np.ndarray  # (frequencies,) rad/m
    eta_walls: np.ndarray  # (walls,) complex permittivity
    eta_floor: complex | None  # None: no floor ray
    cutoff: float  # amplitude ratio to the free direct ray below which image rays are dropped

    def trace(self, xy: np.ndarray, z: np.ndarray) -> Specular:
        """Rays to receivers at ``xy`` (m, (n, 2)) and heights ``z`` (m, (n,))."""
        n = len(xy)
        dz = self.source_height - z
        d = xy - self.source
        d2 = np.hypot(d[:, 0], d[:, 1])
        length = np.maximum(np.hypot(d2, dz), MIN_PATH_M)
        los_free = self._free(length)
        los_loss = self.walls.crossing_loss(np.broadcast_to(self.source, xy.shape), xy)
        gain = 10.0 ** (-los_loss / 20.0)
        rays = [(los_free * gain, length, np.arange(n))]
        if self.eta_floor is not None:
            rise = self.source_height + z
            flen = np.maximum(np.hypot(d2, rise), MIN_PATH_M)
            gamma = fresnel_tm(self.eta_floor, rise / flen)
            rays.append((self._free(flen) * gamma * gain, flen, np.arange(n)))
        if len(self.images):
            rays.append(self._images(xy, dz, los_free))
        amp, length_all, point = (np.concatenate(a) for a in zip(*rays))
        f = len(self.wavenumbers)
        ph = (amp[:, None] * np.exp(length_all[:, None] * (-1j * self.wavenumbers))).ravel()  # (rays x f)
        bins = (point[:, None] * f + np.arange(f)).ravel()  # point i at frequency m: bin i f + m
        field = (np.bincount(bins, ph.real, n * f) + 1j * np.bincount(bins, ph.imag, n * f)).reshape(n, f)
        return Specular(field=field, los_loss_db=los_loss, los_amp2=los_free**2)

    def _free(self, length: np.ndarray) -> np.ndarray:
        return self.wavelength / (4 * np.pi * length)

    def _images(self, xy: np.ndarray, dz: np.ndarray, los_free: np.ndarray):
        """Image rays to ``xy``: (amplitudes, lengths, point index) of every visible image whose
        ray, before its last leg's wall losses, is within ``cutoff`` of the free direct ray."""
        im = self.images
        x, y = xy[:, :1], xy[:, 1:]
        s_rx = x * im.normal[:, 0] + y * im.normal[:, 1] - im.offset  # (n, M): > 0 on the lit side
        s_apex = im.apex_side  # < 0
        lit = s_rx > 0
        frac = -s_apex / np.where(lit, s_rx - s_apex, -s_apex)
        hx = im.apex[:, 0] + frac * (x - im.apex[:, 0])
        hy = im.apex[:, 1] + frac * (y - im.apex[:, 1])
        t = ((hx - im.p[:, 0]) * im.u[:, 0] + (hy - im.p[:, 1]) * im.u[:, 1]) / im.length
        r, m = np.nonzero(lit & (t >= 0.0) & (t <= 1.0))
        hit = np.stack([hx[r, m], hy[r, m]], axis=1)
        ray = xy[r] - im.apex[m]
        d2 = np.hypot(ray[:, 0], ray[:, 1])
        length = np.maximum(np.hypot(d2, dz[r]), MIN_PATH_M)
        horizontal = d2 / length  # the horizontal share of every leg of the unfolded path
        cos_last = np.abs(ray[:, 0] * im.normal[m, 0] + ray[:, 1] * im.normal[m, 1]) / np.maximum(d2, 1e-12)
        gamma = fresnel_te(self.eta_walls[im.wall[m]], cos_last * horizontal)
        second = np.flatnonzero(im.order[m] == 2)
        if len(second):
            parent = im.parent[m[second]]
            leg = hit[second] - im.apex[parent]
            cos_first = np.abs(leg[:, 0] * im.normal[parent, 0] + leg[:, 1] * im.normal[parent, 1]) / \
                np.maximum(np.hypot(leg[:, 0], leg[:, 1]), 1e-12)
            gamma[second] *= fresnel_te(self.eta_walls[im.wall[parent]], cos_first * horizontal[second])
        amp = self._free(length) * gamma * 10.0 ** (-im.prefix_loss(m, t[r, m]) / 20.0)
        strong = np.flatnonzero(np.abs(amp) > los_free[r] * self.cutoff)
        r, amp, length = r[strong], amp[strong], length[strong]
        amp = amp * 10.0 ** (-self.walls.crossing_loss(hit[strong], xy[r]) / 20.0)
        return amp, length, r
