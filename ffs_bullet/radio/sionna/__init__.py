"""The ray-traced radio engine: Sionna RT maps of a floor plan, cached by content.

This package is imported only when ``--radio-engine sionna`` is chosen, so the default install
never loads Sionna, and a cached map loads without importing Sionna (under a second).
:func:`traced_field` gives a source's :class:`~ffs_bullet.radio.mapfield.MapField`: loaded from
the cache (:mod:`.store`) or traced (:mod:`.solve`, with a progress bar) and stored. See
docs/radio.md, "Ray-traced engine".
"""

from __future__ import annotations

import functools
import time

from ..config import RadioConfig
from ..mapfield import MapField
from .config import SOLVERS, SionnaConfig
from .runtime import available, sionna_version

__all__ = ["SOLVERS", "SionnaConfig", "available", "traced_field"]

MAPS_KEPT = 16  # traced maps a process keeps (the most recently used)


def traced_field(plan, source, radio_cfg: RadioConfig | None = None, cfg: SionnaConfig | None = None,
                 progress: bool = True) -> MapField:
    """The traced map of ``source`` in ``plan``, from this process's maps, the cache, or traced now."""
    return _field(plan, source, radio_cfg or RadioConfig(), cfg or SionnaConfig(), progress)


@functools.lru_cache(maxsize=MAPS_KEPT)
def _field(plan, source, radio_cfg: RadioConfig, cfg: SionnaConfig, progress: bool) -> MapField:
    from .store import load_map, map_key, map_path, save_map

    path = map_path(map_key(plan, source, radio_cfg, cfg, sionna_version()))
    stored = load_map(path)
    if stored is None:
        from .solve import trace_map

        start = time.perf_counter()
        grid, dbm = trace_map(plan, source, radio_cfg, cfg, progress)
        save_map(path, grid, dbm, {"world": plan.name, "source": source.name, "seconds": time.perf_counter() - start})
        stored = grid, dbm
    return MapField(plan, source, *stored, engine=f"sionna-{cfg.solver}")
