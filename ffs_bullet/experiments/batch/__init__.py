"""Batches of paired trials, run in parallel and resumable: the plan (:mod:`.plan`), the
resumable store (:mod:`.store`), the folder lock (:mod:`.lock`), what a worker does with a
trial (:mod:`.tasks`), retries (:mod:`.schedule`), the local and Ray pools (:mod:`.local`,
:mod:`.ray_pool`) and the run that ties them together (:mod:`.run`).

A :class:`Batch` is a plan: every controller runs trials ``0 .. trials-1`` of every source, and
trial ``t`` of a source has the same start for every controller (the start depends only on
seed, trial and source), so the controllers are compared pair by pair. The plan's results do
not depend on the number of workers, the backend or the order in which trials finish.

Guarantees of :func:`run_batch` in a folder ``DIR``:

- ``DIR/batch.json`` holds the arguments that determine the results (:meth:`Batch.identity`:
  the world by its content, not by the name or path given; not the number of trials) and the
  code (the package version, each controller's identity: a plugged-in one by its source's
  digest); a rerun in ``DIR`` with other arguments or other code, or in a folder of older code
  that recorded none, is refused (an :class:`InputError` naming what differs). ``fresh`` starts
  the batch again in ``DIR`` (only ``batch.json`` and ``trials.jsonl`` are removed).
- ``DIR/trials.jsonl`` gets one JSON line per finished trial, appended by the parent process
  only and flushed to disk (fsync) at once. A rerun skips the trials already there (matched by
  source, controller and trial) and runs only the rest, so a larger ``trials`` extends the
  batch; a torn last line (the parent killed mid-write) is cut off first.
- A trial that raises, or whose worker process dies, is retried once; if the retry fails too
  it is recorded as an error row (``status: error``) with both messages, and the batch goes on;
  ``retry_failed`` runs the error rows of the plan again, their new rows replacing them.
- A lock (``DIR/.lock``) keeps two batches from writing one folder at the same time.

Backends: ``local`` runs worker processes of our own, one trial at a time each over a pipe, so
that a worker that dies is tied to exactly the trial it was running and replaced; ``ray`` runs
the same trials as Ray tasks (``pip install 'ffs-bullet[ray]'``; ``RAY_ADDRESS`` selects a
cluster, else a local Ray instance with ``workers`` CPUs is started).
"""

from .plan import Batch, BatchRun
from .run import BACKENDS, check_backend, run_batch
from .schedule import MAX_ATTEMPTS, schedule
from .store import TrialStore, claim, finite
from .suite import SuiteBatch
from .tasks import guarded, run_one

__all__ = ["BACKENDS", "MAX_ATTEMPTS", "Batch", "BatchRun", "SuiteBatch", "TrialStore", "check_backend", "claim",
           "finite", "guarded", "run_batch", "run_one", "schedule"]
