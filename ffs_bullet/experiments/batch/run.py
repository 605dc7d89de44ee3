"""Running a batch in a folder: lock it, claim it, skip what is done, run the rest on a backend."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from ...errors import InputError
from .local import LocalPool
from .lock import folder_lock
from .plan import Batch, BatchRun
from .ray_pool import RayPool
from .schedule import schedule
from .store import TrialStore, claim
from .tasks import run_one

BACKENDS = {"local": LocalPool, "ray": RayPool}


def run_batch(batch: Batch, out: str | Path, *, workers: int = 1, backend: str = "local", progress: bool = True,
              runner=run_one) -> BatchRun:
    """Run the trials of ``batch`` not yet in ``out/trials.jsonl`` on ``workers`` workers.
    ``runner(spec, settings) -> dict`` runs one trial in a worker (it must be importable there)."""
    if backend not in BACKENDS:
        raise InputError(f"expected one of {', '.join(BACKENDS)}, got '{backend}'", key="--backend")
    if workers < 1:
        raise InputError(f"expected at least 1 worker, got {workers}", key="--workers")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    plan = batch.plan()
    with folder_lock(out):
        claim(batch, out / "batch.json")
        store = TrialStore(out / "trials.jsonl")
        todo = [spec for spec in plan if spec.key not in store.rows]
        start = time.perf_counter()
        bar = _progress(len(plan), len(plan) - len(todo), progress and bool(todo))
        try:
            if todo:
                with BACKENDS[backend](min(workers, len(todo)), batch.settings, runner) as pool:
                    schedule(todo, pool, lambda row: (store.append(row), bar.update()))
        finally:
            bar.close()
            store.close()
        elapsed = time.perf_counter() - start
    return BatchRun(rows=[store.rows[spec.key] for spec in plan], computed=len(todo),
                    skipped=len(plan) - len(todo), elapsed_s=elapsed)


def _progress(total: int, done: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="trial", desc="batch", file=sys.stderr, disable=not enabled,
                mininterval=1.0, smoothing=0.05)
