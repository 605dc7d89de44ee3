"""Settings of the ray-traced engine: one frozen, validated dataclass, readable from a YAML mapping."""

from __future__ import annotations

from dataclasses import dataclass

from ...config import check_limits, from_limits

SOLVERS = ("map", "paths")


@dataclass(frozen=True)
class SionnaConfig:
    """How Sionna RT traces a map (SI units: m).

    ``solver`` ``map`` (default) is ``RadioMapSolver``: ray tubes' powers added per cell without
    phase, so no multipath fading, seconds per building. ``paths`` is ``PathSolver`` with a
    receiver at every free-space cell centre: the rays' complex amplitudes summed, averaged over
    the radio settings' channel bandwidth like the image model, minutes per building."""

    solver: str = "map"
    cell_m: float = 0.25  # side of a map cell; the robot reads the cell it stands in
    samples: int = 10_000_000  # rays launched from the transmitter (per pass for ``paths``)
    passes: int = 5  # ``map``: independent runs of samples / passes rays each, averaged (the progress bar's steps)
    max_depth: int = 5  # interactions (reflections, refractions) per ray
    refraction: bool = True  # rays pass through walls (ITU slab transmission)
    diffraction: bool = False  # edge diffraction
    ceiling_m: float = 2.5  # wall and ceiling height (the simulator's walls are 2.5 m tall)
    slab_m: float = 0.2  # floor and ceiling thickness (concrete)
    receivers_per_call: int = 256  # ``paths``: receivers traced at once
    max_paths: int = 20_000_000  # ``paths``: paths kept per source and call (Sionna's default, 1e6, drops paths)
    seed: int = 42

    def __post_init__(self):
        check_limits(self, _LIMITS)

    @classmethod
    def from_mapping(cls, mapping, source: str = "<sionna>") -> SionnaConfig:
        """Settings from a YAML mapping (missing keys keep their defaults)."""
        return from_limits(cls, mapping, source, _LIMITS)


#: field -> (type, low, high) of the valid range (for a str: its choices).
_LIMITS = {
    "solver": (str, SOLVERS, None),
    "cell_m": (float, 0.05, 5.0),
    "samples": (int, 1000, 10**10),
    "passes": (int, 1, 1000),
    "max_depth": (int, 0, 20),
    "refraction": (bool, None, None),
    "diffraction": (bool, None, None),
    "ceiling_m": (float, 0.5, 50.0),
    "slab_m": (float, 0.01, 2.0),
    "receivers_per_call": (int, 1, 100_000),
    "max_paths": (int, 1000, 10**9),
    "seed": (int, 0, 2**31 - 1),
}
