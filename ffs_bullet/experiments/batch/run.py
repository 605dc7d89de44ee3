"""Running a batch in a folder: lock it, claim it, skip what is done, run the rest on a backend."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from ...errors import InputError
from ...world import load_world
from ..trial import prepare_controllers
from .local import LocalPool
from .lock import folder_lock
from .plan import Batch, BatchRun, slot
from .ray_pool import RayPool, require_ray
from .schedule import schedule
from .store import TrialStore, claim
from .tasks import run_one

BACKENDS = {"local": LocalPool, "ray": RayPool}


def check_backend(backend: str) -> str:
    """``backend`` once it is a known one whose requirements are installed (one-line InputError)."""
    if backend not in BACKENDS:
        raise InputError(f"expected one of {', '.join(BACKENDS)}, got '{backend}'", key="--backend")
    if backend == "ray":
        require_ray()
    return backend


#: The files that make a folder a batch's: what ``fresh`` removes (its figures are rewritten).
BATCH_FILES = ("batch.json", "trials.jsonl")


def run_batch(batch: Batch, out: str | Path, *, workers: int = 1, backend: str = "local", progress: bool = True,
              runner=run_one, fresh: bool = False, retry_failed: bool = False) -> BatchRun:
    """Run the trials of ``batch`` not yet in ``out/trials.jsonl`` on ``workers`` workers.
    ``runner(spec, settings) -> dict`` runs one trial in a worker (it must be importable there).
    ``fresh`` first removes the folder's batch (:data:`BATCH_FILES`, nothing else), so that a
    folder of another batch or other code is started again; ``retry_failed`` runs the plan's
    trials recorded as errors again, their new rows replacing the old. Privileged controllers
    first build what their trials share (:func:`~ffs_bullet.experiments.trial.prepare_controllers`)."""
    check_backend(backend)
    if workers < 1:
        raise InputError(f"expected at least 1 worker, got {workers}", key="--workers")
    plan = batch.plan()
    prepare_controllers(plan, batch.settings)  # e.g. bayes-model's radio field, once and with every core
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with folder_lock(out):
        if fresh:
            for name in BATCH_FILES:
                (out / name).unlink(missing_ok=True)
        claim(batch, out / "batch.json")
        store = TrialStore(out / "trials.jsonl")
        names = {world: load_world(world).name for world in {spec.world for spec in plan}}
        slots = {spec.key: (names[spec.world], spec.source, spec.controller, spec.trial) for spec in plan}
        if retry_failed:
            mine = set(slots.values())
            store.discard([k for k, row in store.rows.items() if row.get("status") == "error" and slot(row) in mine])
        done = {slot(row): row for row in reversed(store.rows.values())}  # the first row of a slot wins
        todo = [spec for spec in plan if slots[spec.key] not in done]
        start = time.perf_counter()
        bar = _progress(len(plan), len(plan) - len(todo), progress and bool(todo))

        def record(row: dict) -> None:
            where = slots[row["key"]]
            row["world"] = where[0]  # an error row names the world as it was given
            done.setdefault(where, store.append(row))
            bar.update()

        try:
            if todo:
                with BACKENDS[backend](min(workers, len(todo)), batch.settings, runner) as pool:
                    schedule(todo, pool, record)
        finally:
            bar.close()
            store.close()
        elapsed = time.perf_counter() - start
    return BatchRun(rows=[done[slots[spec.key]] for spec in plan], computed=len(todo),
                    skipped=len(plan) - len(todo), elapsed_s=elapsed)


def _progress(total: int, done: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="trial", desc="batch", file=sys.stderr, disable=not enabled,
                mininterval=1.0, smoothing=0.05)
