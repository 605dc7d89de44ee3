"""The radio model's mean power between every pair of places of a grid, cached on disk by content.

For places p_0 .. p_{n-1} (m) of one floor, :func:`radio_field` gives F[r, c], the model's mean
received power (dBm) at p_r at the robot's antenna height from a source at p_c at the source's
height: the specular rays (bandwidth-averaged) plus the mean diffuse power, without the random
diffuse waves and without the shadowing (both are the per-source randomness the model draws
around that mean, :mod:`.model`). By reciprocity (every ray's path, wall losses and reflection
coefficients are the same run backwards), row r is one model with its transmitter at p_r at the
antenna height, evaluated at every p_c at the source's height; so n model builds make the whole
field, one per row, spread over a process pool. Rows are independent and each is seeded by its
index alone, so the bytes are the same whatever the number of workers.

Each row also measures how far the model's power at a point drawn uniformly within a cell of
side ``cell`` around p_c (the diffuse waves included, for a fixed set of waves per row) falls
from F at its centre, on every ``SPREAD_EVERY``-th column: the spread of the fading and of the
rays' interference within a cell that a likelihood around F has to allow (``spread_db``, the
root mean square over the sampled pairs).

The field is stored under the user's cache folder (``$XDG_CACHE_HOME/ffs_bullet`` or
``~/.cache/ffs_bullet``, in ``radio-fields/``), named by a hash of what it is made of (the walls
with their materials, the radio configuration, the source's height and power, the antenna
height, the cell and the places), written to a temporary file and renamed, so a reader never
sees half a file and two builders of one field leave one.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..cache import cache_dir
from .config import RadioConfig
from .model import RadioModel, wall_arrays

#: Bumped whenever the stored arrays change meaning.
FORMAT = 1
#: Every this many columns of a row are sampled for the spread within a cell.
SPREAD_EVERY = 4
#: Rows a worker computes per task.
ROWS_PER_TASK = 8


@dataclass(frozen=True)
class RadioField:
    """``mean_dbm`` (n, n) float32: the mean power (dBm) at ``places[r]`` from a source at
    ``places[c]``; ``spread_db`` the RMS (dB) of the model's power within a cell around it
    (module docstring); ``path`` the file it was read from or written to."""

    places: np.ndarray
    mean_dbm: np.ndarray
    spread_db: float
    path: str


def field_key(walls, places: np.ndarray, cfg: RadioConfig, source_height: float, power_dbm: float,
              antenna_height: float, cell: float) -> str:
    """The hash naming a field: everything it is computed from."""
    content = json.dumps({"format": FORMAT, "walls": [dataclasses.astuple(w) for w in walls],
                          "radio": dataclasses.asdict(cfg), "source_height": float(source_height),
                          "power_dbm": float(power_dbm), "antenna_height": float(antenna_height),
                          "cell": float(cell)}, sort_keys=True)
    digest = hashlib.sha256(content.encode())
    digest.update(np.ascontiguousarray(places, dtype=np.float64).tobytes())
    return digest.hexdigest()[:24]


def radio_field(plan, places, cfg: RadioConfig, source_height: float, power_dbm: float, antenna_height: float,
                cell: float, workers: int | None = None, progress: bool = True) -> RadioField:
    """The field of ``places`` (n, 2) in m on ``plan``'s walls (module docstring): read from the
    cache when it holds it, else built with ``workers`` processes (``os.cpu_count()`` by
    default; 1 builds in this process) and stored. ``progress`` shows a bar on stderr and a line
    with the build time."""
    places = np.ascontiguousarray(places, dtype=np.float64).reshape(-1, 2)
    key = field_key(plan.walls, places, cfg, source_height, power_dbm, antenna_height, cell)
    path = cache_dir("radio-fields") / f"{key}.npz"
    if path.exists():
        return _load(path, places)
    with _building(path):
        if path.exists():  # another process built it while this one waited
            return _load(path, places)
        return _build_and_save(plan, places, path, cfg, source_height, power_dbm, antenna_height, cell, workers,
                               progress)


def _load(path: Path, places: np.ndarray) -> RadioField:
    with np.load(path) as stored:
        return RadioField(places, stored["mean_dbm"], float(stored["spread_db"]), str(path))


@contextmanager
def _building(path: Path):
    """Hold an exclusive lock beside ``path`` while it is built, so that concurrent trials of one
    field (a batch's workers) build it once and the others wait for it."""
    try:
        import fcntl
    except ImportError:  # no advisory locks on this platform: each builder builds
        yield
        return
    with open(path.with_suffix(".lock"), "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        yield


def _build_and_save(plan, places, path: Path, cfg, source_height, power_dbm, antenna_height, cell, workers,
                    progress) -> RadioField:
    # a batch's worker process may not start processes of its own
    workers = 1 if multiprocessing.current_process().daemon else workers or os.cpu_count() or 1
    t0 = time.perf_counter()
    task = (plan.walls, places, cfg, float(source_height), float(power_dbm), float(antenna_height), float(cell))
    mean, squares, samples = _build(task, workers, progress, plan.name)
    spread = float(np.sqrt(squares / samples)) if samples else 0.0
    _save(path, mean_dbm=mean, spread_db=np.float64(spread))
    if progress:
        print(f"radio field of '{plan.name}': {len(places)} places, built in {time.perf_counter() - t0:.1f} s "
              f"with {workers} workers, cached at {path}", file=sys.stderr)
    return RadioField(places, mean, spread, str(path))


def _build(task: tuple, workers: int, progress: bool, name: str):
    """Every row of the field, its spread's sum of squares and sample count (summed in row order)."""
    from tqdm import tqdm

    n = len(task[1])
    starts = list(range(0, n, ROWS_PER_TASK))
    bar = tqdm(total=n, unit="row", desc=f"radio field {name}", file=sys.stderr, disable=not progress)
    chunks = []
    if workers == 1:
        for first in starts:
            chunks.append(_rows(task, first))
            bar.update(len(chunks[-1][0]))
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for chunk in pool.map(_rows, [task] * len(starts), starts):
                chunks.append(chunk)
                bar.update(len(chunk[0]))
    bar.close()
    mean = np.vstack([c[0] for c in chunks]) if chunks else np.zeros((0, 0), dtype=np.float32)
    squares = sum((c[1] for c in chunks), 0.0)
    return mean, squares, sum(c[2] for c in chunks)


def _rows(task: tuple, first: int):
    """Rows ``first`` .. ``first + ROWS_PER_TASK`` of the field and their spread's sums."""
    walls, places, cfg, source_height, power_dbm, antenna_height, cell = task
    quiet = dataclasses.replace(cfg, shadow_sigma_db=0.0)
    arrays = wall_arrays(walls, quiet)
    n = len(places)
    rows, squares, samples = [], 0.0, 0
    for r in range(first, min(first + ROWS_PER_TASK, n)):
        model = RadioModel(arrays, places[r], antenna_height, power_dbm, quiet, world="radio-field", source=str(r))
        sampled = np.arange(r % SPREAD_EVERY, n, SPREAD_EVERY)
        jitter = np.random.default_rng([cfg.field_seed, r]).uniform(-0.5 * cell, 0.5 * cell, (len(sampled), 2))
        parts = model.parts(np.vstack([places, places[sampled] + jitter]), source_height)
        mean = parts.specular_dbm[:n]
        if cfg.diffuse:
            mean = 10 * np.log10(10 ** (mean / 10) + 10 ** (parts.diffuse_dbm[:n] / 10))
        error = parts.total_dbm[n:] - mean[sampled]
        rows.append(mean.astype(np.float32))
        squares += float(np.square(error).sum())
        samples += len(error)
    return np.vstack(rows), squares, samples


def _save(path: Path, **arrays) -> None:
    """Write ``arrays`` to ``path`` (.npz) through a temporary file in its folder, then rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.npz")
    try:
        np.savez(tmp, **arrays)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
