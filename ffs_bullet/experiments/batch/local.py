"""The local backend: worker processes of our own, one trial at a time each over a pipe."""

from __future__ import annotations

import multiprocessing
import os
import signal
from dataclasses import dataclass
from multiprocessing.connection import wait

from ..trial import TrialSettings, TrialSpec
from .tasks import guarded

#: Seconds a worker process gets to exit after it is told to stop.
STOP_TIMEOUT = 5.0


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
