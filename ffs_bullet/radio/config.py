"""Radio-model settings: one frozen, validated dataclass, readable from a YAML mapping.

Every field has a unit and a documented range; :meth:`RadioConfig.from_mapping` rejects unknown
keys with a "did you mean" hint and names the file and key of any bad value. Defaults are the
calibrated model (docs/radio.md, "Calibration").
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import check_limits, from_limits
from ..world import MATERIALS


@dataclass(frozen=True)
class RadioConfig:
    """Settings of the multipath RSS model and the sensor (SI units: Hz, m, s, dB, dBm)."""

    frequency_hz: float = 2.44e9  # carrier
    bandwidth_hz: float = 20e6  # channel bandwidth over which |E|^2 is averaged
    n_frequencies: int = 5  # frequencies sampled across the bandwidth
    reflection_order: int = 2  # highest order of specular wall reflections (0, 1 or 2)
    floor_reflection: bool = True  # add the floor-reflected twin of the direct ray
    floor_material: str = "concrete"
    antenna_gain_dbi: float = 2.15  # each end: vertical half-wave dipoles, omnidirectional
    rx_height_m: float = 0.45  # receiver height of maps and surveys (the robot's antenna link)
    wall_loss_concrete_db: float = 12.0  # transmission loss per wall crossed, 10-15 dB
    wall_loss_brick_db: float = 7.0  # 6-8 dB
    wall_loss_drywall_db: float = 4.0  # 3-5 dB
    wall_loss_glass_db: float = 2.0
    wall_loss_wood_db: float = 3.0
    wall_loss_metal_db: float = 25.0  # 20-30 dB
    path_cutoff_db: float = 40.0  # reflected paths losing more than this in walls before the last bounce are dropped
    diffuse: bool = True  # add the diffuse component
    rician_k_db: float = 6.0  # direct-ray power over diffuse power in line of sight
    diffuse_wall_factor: float = 0.25  # share (in dB) of the direct ray's wall loss the diffuse power suffers
    diffuse_waves: int = 64  # random plane waves in the diffuse sum
    delay_spread_s: float = 30e-9  # mean excess delay of the diffuse waves
    shadow_sigma_db: float = 3.0  # log-normal shadowing standard deviation, 2-4 dB
    shadow_corr_m: float = 5.0  # shadowing correlation length (exponential, Gudmundson), 3-10 m
    noise_sigma_db: float = 1.5  # per-reading measurement noise, 1-2 dB
    quantum_db: float = 1.0  # readings are rounded to this step
    floor_dbm: float = -95.0  # receiver floor: readings are clipped here
    readings_per_position: int = 10  # readings per sensed position (the paper's ten per cell)
    field_seed: int = 0  # seeds the building's fixed field (diffuse waves, shadowing), not the trial

    def __post_init__(self):
        check_limits(self, _LIMITS)

    @classmethod
    def from_mapping(cls, mapping, source: str = "<radio>") -> RadioConfig:
        """Settings from a YAML mapping (missing keys keep their defaults)."""
        return from_limits(cls, mapping, source, _LIMITS)

    def wall_loss_db(self, material: str) -> float:
        """Transmission loss (dB) of one wall of ``material``."""
        return getattr(self, f"wall_loss_{material}_db")


#: field -> (type, low, high) of the valid range (for a str: its choices).
_LIMITS = {
    "frequency_hz": (float, 1e8, 1e11),
    "bandwidth_hz": (float, 0.0, 1e9),
    "n_frequencies": (int, 1, 64),
    "reflection_order": (int, 0, 2),
    "floor_reflection": (bool, None, None),
    "floor_material": (str, MATERIALS, None),
    "antenna_gain_dbi": (float, -20.0, 30.0),
    "rx_height_m": (float, 0.0, 20.0),
    **{f"wall_loss_{m}_db": (float, 0.0, 100.0) for m in MATERIALS},
    "path_cutoff_db": (float, 0.0, 200.0),
    "diffuse": (bool, None, None),
    "rician_k_db": (float, -30.0, 40.0),
    "diffuse_wall_factor": (float, 0.0, 1.0),
    "diffuse_waves": (int, 1, 4096),
    "delay_spread_s": (float, 0.0, 1e-5),
    "shadow_sigma_db": (float, 0.0, 20.0),
    "shadow_corr_m": (float, 0.1, 1000.0),
    "noise_sigma_db": (float, 0.0, 20.0),
    "quantum_db": (float, 0.0, 10.0),
    "floor_dbm": (float, -200.0, 0.0),
    "readings_per_position": (int, 1, 1000),
    "field_seed": (int, 0, 2**63 - 1),
}
