"""The RSS model of one source in one building: received power (dBm) at any 3D point.

    P(x) = Pt + Gt + Gr + 10 log10( mean_f |S_f(x) + D_f(x)|^2 ) + X(x)

with S_f the specular rays (:mod:`.propagation`) at frequency f of ``n_frequencies`` spread over
the channel bandwidth, D_f the diffuse component and X the shadowing (:mod:`.fading`). The
diffuse power follows the direct ray's free-space power, ``rician_k_db`` below it, and suffers
only ``diffuse_wall_factor`` of the direct ray's wall loss in dB (scattered energy flows around
obstacles): Rician in line of sight (K of 7-9 dB once the wall reflections join the direct
ray), Rayleigh-like (K <= 0 dB) behind 10 dB of walls or more. The shadowing is tapered by
1 - exp(-d / shadow_corr_m) with the distance d from the source: a metre of open path has
nothing to shadow it, and the calibration P0 at d0 = 1 m is unshadowed by definition.

The field is a fixed function of position for a (building, source, ``field_seed``), the same in
every trial; only the sensor's per-reading noise uses the trial's generator. :func:`model_for`
builds a model (its image tree included) once per process for each (walls, source,
configuration, world name) and hands the same model to every trial after that.
"""

from __future__ import annotations

import functools
import zlib
from dataclasses import dataclass

import numpy as np

from ..observation import Calibration
from ..world import MATERIALS
from .config import RadioConfig
from .fading import DiffuseField, ShadowField
from .images import Walls, build_images
from .materials import C0, complex_permittivity
from .propagation import RayTracer

CHUNK = 256  # points evaluated at once (bounds the (points x rays x walls) temporaries)
#: Models a process keeps (the most recently used): a batch worker meets a few worlds and sources.
MODELS_KEPT = 32


@dataclass(frozen=True)
class FieldParts:
    """The model's components at some points: ``total_dbm``, ``specular_dbm`` (rays only,
    bandwidth-averaged), ``diffuse_dbm`` (mean diffuse power), ``shadow_db`` and the direct ray's
    wall loss ``los_loss_db`` (0 in line of sight)."""

    total_dbm: np.ndarray
    specular_dbm: np.ndarray
    diffuse_dbm: np.ndarray
    shadow_db: np.ndarray
    los_loss_db: np.ndarray


def wall_arrays(walls, cfg: RadioConfig) -> Walls:
    """Walls (:class:`~ffs_bullet.world.Wall`) as arrays, with each one's transmission loss from ``cfg``."""
    material = np.array([MATERIALS.index(w.material) for w in walls], dtype=np.int64)
    loss = np.array([cfg.wall_loss_db(m) for m in MATERIALS])[material]
    seg = np.array([[*w.start, *w.end] for w in walls], dtype=float).reshape(-1, 4)
    return Walls(seg=seg, thickness=np.array([w.thickness for w in walls]), material=material, loss_db=loss)


def field_rng(cfg: RadioConfig, world: str, source: str, part: int) -> np.random.Generator:
    """The generator of one fixed random field: from ``field_seed``, the world and source names."""
    key = [cfg.field_seed, zlib.crc32(world.encode()), zlib.crc32(source.encode()), part]
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(key)))


class RadioModel:
    """Received power of one source (``xy`` m, ``height`` m, ``power_dbm``) in a set of walls."""

    def __init__(self, walls: Walls, xy, height: float, power_dbm: float, cfg: RadioConfig,
                 world: str = "", source: str = ""):
        self.cfg = cfg
        self.world, self.source_name = world, source
        self.source = np.asarray(xy, dtype=float)
        self.height = float(height)
        self.tx_power_dbm = float(power_dbm)
        lam = C0 / cfg.frequency_hz
        df = (np.arange(cfg.n_frequencies) + 0.5) / cfg.n_frequencies - 0.5
        df = df * cfg.bandwidth_hz
        eta = np.array([complex_permittivity(m, cfg.frequency_hz) for m in MATERIALS])
        self.tracer = RayTracer(
            walls=walls, images=build_images(walls, self.source, cfg.reflection_order, cfg.path_cutoff_db),
            source=self.source, source_height=self.height, wavelength=lam,
            wavenumbers=2 * np.pi * (cfg.frequency_hz + df) / C0, eta_walls=eta[walls.material],
            eta_floor=complex_permittivity(cfg.floor_material, cfg.frequency_hz) if cfg.floor_reflection else None,
            cutoff=10.0 ** (-cfg.path_cutoff_db / 20.0))
        self.diffuse = DiffuseField(field_rng(cfg, world, source, 1), 2 * np.pi / lam, cfg.diffuse_waves, df,
                                    cfg.delay_spread_s)
        self.shadow = ShadowField(field_rng(cfg, world, source, 2), cfg.shadow_sigma_db, cfg.shadow_corr_m)
        self.eirp_dbm = self.tx_power_dbm + 2 * cfg.antenna_gain_dbi  # Pt + Gt + Gr

    def _taper(self, xy: np.ndarray) -> np.ndarray:
        """Shadowing builds up with distance, 1 - exp(-d / L): none at the calibration distance."""
        d = np.hypot(xy[:, 0] - self.source[0], xy[:, 1] - self.source[1])
        return -np.expm1(-d / self.cfg.shadow_corr_m)

    @property
    def calibration(self) -> Calibration:
        """Free-space calibration (paper eq. 1): Friis power at d0 = 1 m between the antennas,
        P0 = Pt + Gt + Gr + 20 log10(lambda / (4 pi d0)) (dBm)."""
        return Calibration(p0_dbm=float(self.eirp_dbm + 20 * np.log10(self.tracer.wavelength / (4 * np.pi))), d0=1.0)

    def power_dbm(self, xy, z=None) -> np.ndarray:
        """Received power (dBm) at points ``xy`` (m, (n, 2)) at heights ``z`` (m; scalar or (n,);
        default ``cfg.rx_height_m``), without measurement noise."""
        return self.parts(xy, z).total_dbm

    def parts(self, xy, z=None) -> FieldParts:
        """Every component at ``xy`` (m) and heights ``z`` (m), evaluated in chunks."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        z = np.broadcast_to(np.asarray(self.cfg.rx_height_m if z is None else z, dtype=float), (len(xy),))
        chunks = [self._parts(xy[i:i + CHUNK], z[i:i + CHUNK]) for i in range(0, len(xy), CHUNK)]
        if not chunks:
            empty = np.empty(0)
            return FieldParts(empty, empty, empty, empty, empty)
        return FieldParts(*(np.concatenate(col) for col in zip(*chunks)))

    def _parts(self, xy: np.ndarray, z: np.ndarray):
        cfg = self.cfg
        spec = self.tracer.trace(xy, z)
        diffuse_gain = spec.los_amp2 * 10.0 ** (-(cfg.rician_k_db + cfg.diffuse_wall_factor * spec.los_loss_db) / 10)
        total = spec.field + np.sqrt(diffuse_gain)[:, None] * self.diffuse.phasors(xy) if cfg.diffuse else spec.field
        shadow = self.shadow.db(xy) * self._taper(xy) if cfg.shadow_sigma_db > 0 else np.zeros(len(xy))
        tiny = 1e-30
        total_dbm = self.eirp_dbm + 10 * np.log10(np.mean(np.abs(total) ** 2, axis=1) + tiny) + shadow
        specular_dbm = self.eirp_dbm + 10 * np.log10(np.mean(np.abs(spec.field) ** 2, axis=1) + tiny)
        return total_dbm, specular_dbm, self.eirp_dbm + 10 * np.log10(diffuse_gain + tiny), shadow, spec.los_loss_db


def model_for(plan, source, cfg: RadioConfig) -> RadioModel:
    """The model of ``source`` (a :class:`~ffs_bullet.world.Source`) in ``plan``, shared by every
    caller in this process that asks for the same one. It is found by what it is made of: the
    plan's walls, the source, ``cfg`` and the plan's name (which seeds the fixed random fields),
    so a world loaded again, in any trial, reuses it, and two different worlds of one name never
    share one."""
    return _model(plan.walls, plan.name, source, cfg)


@functools.lru_cache(maxsize=MODELS_KEPT)
def _model(walls: tuple, world: str, source, cfg: RadioConfig) -> RadioModel:
    return RadioModel(wall_arrays(walls, cfg), source.position, source.height, source.power_dbm, cfg, world=world,
                      source=source.name)


def measure(power_dbm, rng: np.random.Generator, cfg: RadioConfig, count: int) -> np.ndarray:
    """``count`` receiver readings (dBm) of a true power (dBm, scalar or (n,)): Gaussian
    measurement noise ``noise_sigma_db`` from ``rng``, rounded to ``quantum_db``, clipped at
    ``floor_dbm``; shape (count,) or (n, count)."""
    p = np.asarray(power_dbm, dtype=float)
    return quantised(p[..., None] + rng.normal(0.0, cfg.noise_sigma_db, p.shape + (count,)), cfg)


def quantised(noisy_dbm: np.ndarray, cfg: RadioConfig) -> np.ndarray:
    """Noisy powers (dBm) as the receiver reports them: rounded to ``quantum_db``, clipped at
    ``floor_dbm``."""
    if cfg.quantum_db > 0:
        noisy_dbm = np.round(noisy_dbm / cfg.quantum_db) * cfg.quantum_db
    return np.maximum(noisy_dbm, cfg.floor_dbm)
