"""Traced maps cached by content under the user's cache folder (``cache_dir("sionna")``).

A map's key is a hash of everything it is computed from: the walls (geometry, thickness,
material), the source (position, height, power), the radio settings the tracer reads (carrier,
bandwidth and frequencies, antenna gain and height), the engine's settings and Sionna's version.
The world's name and its other sources are not part of it. A map is written to a temporary file
and renamed into place, so a reader never meets half a file and two processes computing the same
map at once both leave a whole one.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from ...cache import cache_dir
from ..mapfield import MapGrid

FORMAT = 4  # bump when what a map file holds, or how it is computed, changes


def map_key(plan, source, radio_cfg, cfg, version: str) -> str:
    """The content hash (hex) of one traced map (module docstring)."""
    radio = {name: getattr(radio_cfg, name) for name in ("frequency_hz", "bandwidth_hz", "n_frequencies",
                                                         "antenna_gain_dbi", "rx_height_m")}
    content = {"format": FORMAT, "sionna": version, "walls": [dataclasses.astuple(w) for w in plan.walls],
               "source": [list(source.position), source.height, source.power_dbm], "radio": radio,
               "engine": dataclasses.asdict(cfg)}
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:24]


def map_path(key: str) -> Path:
    return cache_dir("sionna") / f"map-{key}.npz"


def load_map(path: Path) -> tuple[MapGrid, np.ndarray] | None:
    """The grid and power (dBm) stored at ``path``, or ``None`` if there is no readable map there."""
    try:
        with np.load(path) as data:
            grid = MapGrid(*(float(v) for v in data["grid"][:3]), *(int(v) for v in data["grid"][3:]))
            dbm = np.array(data["dbm"], dtype=float)
    except (OSError, KeyError, ValueError):
        return None
    return (grid, dbm) if dbm.shape == (grid.ny, grid.nx) else None


def save_map(path: Path, grid: MapGrid, dbm: np.ndarray, meta: dict) -> Path:
    """Write a map to ``path`` atomically (module docstring)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.stem, suffix=".tmp.npz", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, grid=np.array([grid.x0, grid.y0, grid.cell, grid.nx, grid.ny], dtype=float), dbm=dbm,
                     meta=json.dumps(meta))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
