"""Batches of paired trials, run in parallel and resumable.

A :class:`Batch` is a plan: every controller runs trials ``0 .. trials-1`` of every source, and
trial ``t`` of a source has the same start for every controller (the start depends only on
seed, trial and source), so the controllers are compared pair by pair. The plan's results do
not depend on the number of workers, the backend or the order in which trials finish.

Guarantees of :func:`run_batch` in a folder ``DIR``:

- ``DIR/batch.json`` holds the arguments that determine the results; a rerun in ``DIR`` with
  other arguments is refused (an :class:`InputError` naming what differs).
- ``DIR/trials.jsonl`` gets one JSON line per finished trial, appended by the parent process
  only and flushed to disk (fsync) at once. A rerun skips the trials already there and runs
  only the rest; a torn last line (the parent killed mid-write) is cut off first.
- A trial that raises, or whose worker process dies, is retried once; if the retry fails too
  it is recorded as an error row (``status: error``) with both messages, and the batch goes on.
- A lock (``DIR/.lock``) keeps two batches from writing one folder at the same time.

Backends: ``local`` runs worker processes of our own, one trial at a time each over a pipe, so
that a worker that dies is tied to exactly the trial it was running and replaced; ``ray`` runs
the same trials as Ray tasks (``pip install 'ffs-bullet[ray]'``; ``RAY_ADDRESS`` selects a
cluster, else a local Ray instance with ``workers`` CPUs is started).
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import signal
import sys
import time
from collections import deque
from contextlib import contextmanager
from dataclasses import dataclass, field
from multiprocessing.connection import wait
from pathlib import Path

from ..controllers import controller_class
from ..errors import InputError
from .files import atomic_write
from .metrics import throughput
from .outputs import describe
from .trial import TrialSettings, TrialSpec, run_trial

#: Attempts per trial: the first and one retry.
MAX_ATTEMPTS = 2
#: Seconds a worker process gets to exit after it is told to stop.
STOP_TIMEOUT = 5.0


@dataclass(frozen=True)
class Batch:
    """What a batch runs: ``trials`` paired trials per source for each controller, with
    per-controller parameter overrides ``params`` ((controller, ((name, value), ...)), ...)."""

    world: str
    controllers: tuple[str, ...]
    sources: tuple[str, ...]
    trials: int
    seed: int = 0
    params: tuple[tuple[str, tuple], ...] = ()
    settings: TrialSettings = field(default_factory=TrialSettings)

    def __post_init__(self):
        for name, items in (("--controllers", self.controllers), ("--sources", self.sources)):
            if not items:
                raise InputError("expected at least one name", key=name)
            if len(set(items)) != len(items):
                raise InputError(f"expected distinct names, got {', '.join(items)}", key=name)
        for c in self.controllers:
            controller_class(c)
        if not (isinstance(self.trials, int) and self.trials >= 1):
            raise InputError(f"expected a positive number of trials, got {self.trials}", key="--trials")
        if not 0 <= self.seed < 2**63:
            raise InputError(f"expected a non-negative integer, got {self.seed}", key="--seed")

    def plan(self) -> list[TrialSpec]:
        """Every trial, source by source, trial by trial, controller by controller."""
        overrides = dict(self.params)
        return [TrialSpec(world=self.world, source=s, controller=c, params=tuple(overrides.get(c, ())),
                          seed=self.seed, trial=t)
                for s in self.sources for t in range(self.trials) for c in self.controllers]

    def identity(self) -> dict:
        """Plain data of everything that determines the results (what ``batch.json`` holds)."""
        return json.loads(json.dumps(describe(self), default=str))


@dataclass
class BatchRun:
    """The rows of a batch in plan order, and what this run did (``elapsed_s`` wall time)."""

    rows: list[dict]
    computed: int
    skipped: int
    elapsed_s: float

    @property
    def trials_per_min(self) -> float | None:
        return throughput(self.computed, self.elapsed_s)


def run_one(spec: TrialSpec, settings: TrialSettings) -> dict:
    """The default runner: one trial in a worker, as ``{"status": "ok", "result": {...}}``."""
    return {"status": "ok", "result": run_trial(spec, settings).to_dict()}


def guarded(runner, spec: TrialSpec, settings: TrialSettings) -> dict:
    """``runner(spec, settings)``, or ``{"status": "error", "error": "Type: message"}`` if it raised."""
    try:
        return runner(spec, settings)
    except Exception as exc:  # noqa: BLE001 - any failure of one trial is that trial's error
        return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}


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
    with _lock(out):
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


def schedule(todo: list[TrialSpec], pool, record) -> None:
    """Run ``todo`` on ``pool`` (submit/room/busy/collect), retrying a failed attempt once, and
    ``record(row)`` each trial's final row as it comes."""
    queue = deque((spec, 1) for spec in todo)
    errors: dict[str, list[str]] = {}
    while queue or pool.busy():
        while queue and pool.room():
            pool.submit(*queue.popleft())
        for spec, attempt, payload in pool.collect():
            if payload.get("status") == "ok":
                record(_row(spec, attempt, errors.pop(spec.key, []), payload["result"]))
                continue
            errors.setdefault(spec.key, []).append(str(payload.get("error", "unknown error")))
            if attempt < MAX_ATTEMPTS:
                queue.appendleft((spec, attempt + 1))
            else:
                record(_row(spec, attempt, errors.pop(spec.key), None))


def _row(spec: TrialSpec, attempts: int, errors: list[str], result: dict | None) -> dict:
    row = {"key": spec.key, "status": "ok" if result is not None else "error", "attempts": attempts}
    if errors:
        row["errors"] = errors
    if result is None:
        result = {"success": False, "reason": "error", "cost_indicator": None, "world": spec.world,
                  "source": spec.source, "controller": spec.controller, "seed": spec.seed, "trial": spec.trial}
    return {**row, **result, "params": [list(p) for p in spec.params]}


def claim(batch: Batch, path: Path) -> None:
    """Write ``batch.json`` for a new folder, or check that the folder's batch is this one."""
    mine = batch.identity()
    if not path.exists():
        atomic_write(path, json.dumps({"batch": mine}, indent=2, sort_keys=True) + "\n")
        return
    try:
        theirs = json.loads(path.read_text())["batch"]
    except (OSError, ValueError, KeyError, TypeError):
        raise InputError("not a batch description; remove the folder or choose another --out", source=str(path)) \
            from None
    if theirs != mine:
        diffs = [f"{k} {json.dumps(theirs.get(k))} there, {json.dumps(mine.get(k))} now"
                 for k in sorted(set(theirs) | set(mine)) if theirs.get(k) != mine.get(k)]
        raise InputError(f"this folder holds a batch with other arguments ({'; '.join(diffs)[:300]}); rerun with "
                         "the same arguments to resume it, or choose another --out", source=str(path))


@contextmanager
def _lock(folder: Path):
    try:
        import fcntl
    except ImportError:  # no advisory locks on this platform
        yield
        return
    with open(folder / ".lock", "w") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise InputError("another batch is running in this folder", source=str(folder)) from None
        yield


def _progress(total: int, done: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="trial", desc="batch", file=sys.stderr, disable=not enabled,
                mininterval=1.0, smoothing=0.05)


def finite(value):
    """``value`` as strict JSON data: numpy scalars as Python numbers, non-finite floats as None."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value


class TrialStore:
    """``trials.jsonl``: the rows already there (by key, first wins) and an append-only writer
    that writes each line unbuffered and fsyncs it. A torn last line (from a crash of the machine
    mid-write) is cut off when the file is opened."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.rows: dict[str, dict] = {}
        data = self.path.read_bytes() if self.path.exists() else b""
        *lines, torn = data.split(b"\n")
        for n, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                self.rows.setdefault(row["key"], row)
            except (ValueError, KeyError, TypeError):
                raise InputError(f"line {n} is not a trial row; remove the file to start over",
                                 source=str(self.path)) from None
        self._fh = open(self.path, "ab", buffering=0)
        if torn:
            self._fh.truncate(len(data) - len(torn))

    def append(self, row: dict) -> None:
        """Write ``row`` as one line in one system call (looping only on a short write), then fsync."""
        line = json.dumps(finite(row), sort_keys=True) + "\n"
        rest = memoryview(line.encode())
        while rest:
            rest = rest[self._fh.write(rest):]
        os.fsync(self._fh.fileno())
        self.rows.setdefault(row["key"], json.loads(line))

    def close(self) -> None:
        self._fh.close()


def _serve(conn, settings: TrialSettings, runner, parent: int) -> None:
    """A local worker: run each spec received on ``conn`` and send back the runner's answer."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops us
    _die_with(parent)
    while True:
        try:
            spec = conn.recv()
        except EOFError:  # the parent is gone
            return
        if spec is None:
            return
        conn.send(guarded(runner, spec, settings))


def _die_with(parent: int) -> None:
    """On Linux, have the kernel kill this worker when the batch process ``parent`` dies, even by
    SIGKILL, instead of letting it finish a trial nobody will record."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the worker stops at its next receive
        return
    if os.getppid() != parent:
        os._exit(1)


@dataclass
class _Worker:
    process: object
    conn: object
    job: tuple | None = None  # (spec, attempt) being run


class LocalPool:
    """Worker processes of our own (spawned, each with its own DIRECT clients), one trial at a
    time each; a worker that dies is replaced and its trial reported as an error."""

    def __init__(self, workers: int, settings: TrialSettings, runner):
        self.ctx = multiprocessing.get_context("spawn")
        self.settings, self.runner = settings, runner
        self.workers = [self._start() for _ in range(workers)]

    def _start(self) -> _Worker:
        parent, child = self.ctx.Pipe()
        process = self.ctx.Process(target=_serve, args=(child, self.settings, self.runner, os.getpid()),
                                   daemon=True)
        process.start()
        child.close()
        return _Worker(process, parent)

    def room(self) -> bool:
        return any(w.job is None for w in self.workers)

    def busy(self) -> bool:
        return any(w.job is not None for w in self.workers)

    def submit(self, spec: TrialSpec, attempt: int) -> None:
        i = next(i for i, w in enumerate(self.workers) if w.job is None)
        if not self.workers[i].process.is_alive():
            self.workers[i] = self._start()
        self.workers[i].job = (spec, attempt)
        try:
            self.workers[i].conn.send(spec)
        except OSError:  # it died just now: collect() reports the trial
            pass

    def collect(self) -> list[tuple]:
        busy = [w for w in self.workers if w.job is not None]
        ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy]))
        done = []
        for i, w in enumerate(self.workers):
            if w.job is None or not ({w.conn, w.process.sentinel} & ready):
                continue
            try:
                payload = w.conn.recv()
            except (EOFError, OSError):
                w.process.join(STOP_TIMEOUT)
                payload = {"status": "error", "error": f"worker process died (exit code {w.process.exitcode})"}
                self.workers[i] = self._start()
            done.append((*w.job, payload))
            w.job = None
        return done

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        for w in self.workers:
            try:
                w.conn.send(None)
            except OSError:
                pass
        for w in self.workers:
            w.process.join(STOP_TIMEOUT if w.job is None else 0)
            if w.process.is_alive():
                w.process.terminate()
                w.process.join()
            w.conn.close()


class RayPool:
    """The same trials as Ray tasks, at most ``workers`` in flight; a task whose worker dies is
    reported as that trial's error (Ray's own retries are off, so the batch's rule applies)."""

    def __init__(self, workers: int, settings: TrialSettings, runner):
        try:
            import ray
        except ImportError:
            raise InputError("the ray backend needs Ray: pip install 'ffs-bullet[ray]'", key="--backend") from None
        self.ray = ray
        self.owner = not ray.is_initialized()
        if self.owner:
            options = {} if os.environ.get("RAY_ADDRESS") else {"num_cpus": workers}
            ray.init(include_dashboard=False, log_to_driver=False, **options)
        self.task = ray.remote(num_cpus=1, max_retries=0)(guarded)
        self.runner, self.settings = runner, ray.put(settings)
        self.limit = workers
        self.pending: dict = {}

    def room(self) -> bool:
        return len(self.pending) < self.limit

    def busy(self) -> bool:
        return bool(self.pending)

    def submit(self, spec: TrialSpec, attempt: int) -> None:
        self.pending[self.task.remote(self.runner, spec, self.settings)] = (spec, attempt)

    def collect(self) -> list[tuple]:
        ready, _ = self.ray.wait(list(self.pending), num_returns=1)
        done = []
        for ref in ready:
            try:
                payload = self.ray.get(ref)
            except self.ray.exceptions.RayError as exc:
                payload = {"status": "error", "error": f"ray task failed ({type(exc).__name__})"}
            done.append((*self.pending.pop(ref), payload))
        return done

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        for ref in self.pending:
            self.ray.cancel(ref, force=True)
        if self.owner:
            self.ray.shutdown()


BACKENDS = {"local": LocalPool, "ray": RayPool}
