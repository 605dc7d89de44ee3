"""The resumable store of a batch folder: ``batch.json`` (what the batch is) and
``trials.jsonl`` (one fsynced line per finished trial)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from ...errors import InputError
from ..files import atomic_write
from .plan import Batch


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

    def append(self, row: dict) -> dict:
        """Write ``row`` as one line in one system call (looping only on a short write), then fsync;
        the row as it reads back."""
        line = json.dumps(finite(row), sort_keys=True) + "\n"
        rest = memoryview(line.encode())
        while rest:
            rest = rest[self._fh.write(rest):]
        os.fsync(self._fh.fileno())
        return self.rows.setdefault(row["key"], json.loads(line))

    def close(self) -> None:
        self._fh.close()


def claim(batch: Batch, path: Path) -> None:
    """Write ``batch.json`` for a new folder, or check that the folder's batch is this one (the
    same :meth:`Batch.identity`; the number of trials may differ). The file also notes, for
    people, the world as last given and the largest number of trials run."""
    mine = batch.identity()
    trials = batch.trials
    if path.exists():
        try:
            data = json.loads(path.read_text())
            theirs = data["batch"]
            trials = max(trials, int(data.get("trials", 0)))
        except (OSError, ValueError, KeyError, TypeError):
            raise InputError("not a batch description; remove the folder or choose another --out",
                             source=str(path)) from None
        if theirs != mine:
            diffs = [_difference(k, theirs.get(k), mine.get(k)) for k in sorted(set(theirs) | set(mine))
                     if theirs.get(k) != mine.get(k)]
            raise InputError(f"this folder holds a batch with other arguments ({'; '.join(diffs)[:300]}); rerun "
                             "with the same arguments to resume it (more --trials extend it), or choose another "
                             "--out", source=str(path))
    atomic_write(path, json.dumps({"batch": mine, **batch.note(), "trials": trials}, indent=2,
                                  sort_keys=True) + "\n")


def _difference(key: str, theirs, mine) -> str:
    if key == "world":
        return f"world: another floor plan (content {theirs} there, {mine} now)"
    return f"{key} {json.dumps(theirs)} there, {json.dumps(mine)} now"
