"""Scheduling a batch's trials on a pool, with one retry per trial."""

from __future__ import annotations

from collections import deque

from ..trial import TrialSpec

#: Attempts per trial: the first and one retry.
MAX_ATTEMPTS = 2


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
