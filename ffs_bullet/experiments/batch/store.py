"""The resumable store of a batch folder: ``batch.json`` (what the batch is) and
``trials.jsonl`` (one fsynced line per finished trial)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from ... import __version__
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

    def discard(self, keys) -> None:
        """Remove the rows of ``keys`` (the file rewritten atomically), so that they run again."""
        keys = set(keys) & set(self.rows)
        if not keys:
            return
        self._fh.close()
        self.rows = {k: row for k, row in self.rows.items() if k not in keys}
        atomic_write(self.path, "".join(json.dumps(row, sort_keys=True) + "\n" for row in self.rows.values()))
        self._fh = open(self.path, "ab", buffering=0)

    def close(self) -> None:
        self._fh.close()


#: How a refused folder can be used anyway.
PROCEED = "rerun with --fresh to start again in this folder, or choose another --out"


def claim(batch: Batch, path: Path) -> None:
    """Write ``batch.json`` for a new folder, or check that the folder's batch is this one (the
    same :meth:`Batch.identity`, code included; the number of trials may differ). The file also
    notes the package version and, for people, the world as last given and the largest number of
    trials run. A folder written by code that recorded no identity of its own is refused."""
    mine = batch.identity()
    trials = batch.trials
    if path.exists():
        try:
            data = json.loads(path.read_text())
            theirs = data["batch"]
            trials = max(trials, int(data.get("trials", 0)))
        except (OSError, ValueError, KeyError, TypeError):
            raise InputError(f"not a batch description; {PROCEED}", source=str(path)) from None
        if not isinstance(theirs, dict) or "code" not in theirs:
            raise InputError("this folder holds a batch of an older ffs-bullet, which recorded neither its version "
                             f"nor its controllers' code, so its trials cannot be resumed; {PROCEED}",
                             source=str(path))
        if theirs != mine:
            raise InputError(_refusal(theirs, mine), source=str(path))
    atomic_write(path, json.dumps({"batch": mine, "version": __version__, **batch.note(), "trials": trials},
                                  indent=2, sort_keys=True) + "\n")


def _refusal(theirs: dict, mine: dict) -> str:
    """Why a folder's batch is not this one: the arguments that differ, else the code."""
    keys = [k for k in sorted(set(theirs) | set(mine)) if k != "code" and theirs.get(k) != mine.get(k)]
    if keys:
        diffs = "; ".join(_difference(k, theirs.get(k), mine.get(k)) for k in keys)
        return (f"this folder holds a batch with other arguments ({diffs[:300]}); rerun with the same arguments to "
                "resume it (more --trials extend it), or with --fresh to start again in this folder, or choose "
                "another --out")
    diffs = "; ".join(_code_differences(theirs["code"], mine["code"]))
    return f"this folder holds a batch run by other code ({diffs[:300]}): its trials cannot be resumed; {PROCEED}"


def _difference(key: str, theirs, mine) -> str:
    if key == "world":
        return f"world: another floor plan (content {theirs} there, {mine} now)"
    return f"{key} {json.dumps(theirs)} there, {json.dumps(mine)} now"


def _code_differences(theirs: dict, mine: dict) -> list[str]:
    """What changed in the code of a batch: the package version, a controller's source, its
    parameters (a controller of one batch only is an argument that differs, not code)."""
    out = []
    if theirs.get("version") != mine["version"]:
        out.append(f"package version {theirs.get('version')} there, {mine['version']} now")
    for name, now in mine["controllers"].items():
        then = theirs.get("controllers", {}).get(name, {})
        if then.get("sha256") != now.get("sha256"):
            out.append(f"controller {name}: its source changed (digest {str(then.get('sha256'))[:12]} there, "
                       f"{str(now.get('sha256'))[:12]} now)")
        elif then.get("params") != now.get("params"):
            changed = sorted(k for k in set(then.get("params", {})) | set(now["params"])
                             if then.get("params", {}).get(k) != now["params"].get(k))
            out.append(f"controller {name}: its parameters changed ({', '.join(changed)})")
        elif then != now:
            out.append(f"controller {name}: {json.dumps(then)} there, {json.dumps(now)} now")
    return out or [f"code {json.dumps(theirs)} there, {json.dumps(mine)} now"]
