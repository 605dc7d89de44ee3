"""The Ray backend: the batch's trials as Ray tasks (``pip install 'ffs-bullet[ray]'``)."""

from __future__ import annotations

import os

from ...errors import InputError
from ..trial import TrialSettings, TrialSpec
from .tasks import guarded


def require_ray():
    """The ``ray`` module, or a one-line :class:`InputError` naming ``--backend`` if it is not installed
    (checked with the arguments, before any file is written)."""
    try:
        import ray
    except ImportError:
        raise InputError("the ray backend needs Ray: pip install 'ffs-bullet[ray]'", key="--backend") from None
    return ray


class RayPool:
    """The same trials as Ray tasks, at most ``workers`` in flight; a task whose worker dies is
    reported as that trial's error (Ray's own retries are off, so the batch's rule applies)."""

    def __init__(self, workers: int, settings: TrialSettings, runner):
        ray = self.ray = require_ray()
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
