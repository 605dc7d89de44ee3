"""Atomic file writes (a kill leaves either the old file or the new one, never half of one),
output folders checked before any work, and folders a failed command created left behind
only if it wrote something into them."""

from __future__ import annotations

import csv
import io
import os
import secrets
import tempfile
from contextlib import contextmanager
from pathlib import Path

from ..errors import InputError


def atomic_write(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder (fsynced), then
    rename it over ``path``; the temporary file is removed if the write fails. The file gets the
    permissions of any new file (0666 less the umask)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def output_dir(path: str | Path, key: str = "--out") -> Path:
    """``path`` as a folder that exists and takes files (created if need be), checked before any
    work; an :class:`InputError` naming the option and the path if it cannot be."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError("is a file: expected a folder (or a path to create one)", source=str(path), key=key)
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write-test-", dir=path)
    except (FileExistsError, NotADirectoryError):
        raise InputError("lies under a file: expected a folder (or a path to create one)", source=str(path),
                         key=key) from None
    except OSError as exc:
        raise InputError(f"cannot write here ({exc.strerror or type(exc).__name__}): expected a writable folder",
                         source=str(path), key=key) from None
    os.close(fd)
    os.unlink(probe)
    return path


@contextmanager
def removed_if_empty_on_failure(path: str | Path | None):
    """Run a block that may create the folder ``path`` (and missing parents); if the block
    raises, the folders it created and left empty are removed again (deepest first) before the
    exception goes on, so a rejected command leaves no empty output folder behind."""
    if path is None:
        yield
        return
    missing = []
    folder = Path(path).absolute()
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    try:
        yield
    except BaseException:
        for folder in missing:
            try:
                folder.rmdir()
            except OSError:  # not empty, or not there: keep what is
                break
        raise


def csv_text(rows: list[dict]) -> str:
    """CSV text of ``rows`` (their keys, in the first row's order, as the header); None as an
    empty field."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows([{k: "" if v is None else v for k, v in row.items()} for row in rows])
    return buf.getvalue()
