"""An advisory lock that keeps two batches from writing one folder at the same time."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

from ...errors import InputError


@contextmanager
def folder_lock(folder: Path):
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
