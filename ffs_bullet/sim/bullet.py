"""PyBullet, imported without the ``pybullet build time: ...`` line its C module prints on stderr
at import, and a guard for the other lines its C code prints (``argv[0]=`` on connect)."""

from __future__ import annotations

import contextlib
import os
import sys


@contextlib.contextmanager
def c_output_silenced(fd: int):
    """Send what anything (C code included) writes to file descriptor ``fd`` (1 stdout, 2 stderr)
    to the null device meanwhile; a no-op when ``fd`` is not open."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(AttributeError, OSError, ValueError):
            stream.flush()
    try:
        saved = os.dup(fd)
    except OSError:
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), fd)
        yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


with c_output_silenced(2):
    import pybullet
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["BulletClient", "c_output_silenced", "pybullet"]
