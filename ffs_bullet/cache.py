"""The user's cache folder for results worth keeping between runs (traced radio maps, kernels)."""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir(*parts: str) -> Path:
    """``$XDG_CACHE_HOME/ffs_bullet/<parts>`` (``~/.cache/ffs_bullet/<parts>`` when the variable is
    unset or empty), created if missing."""
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    path = Path(root, "ffs_bullet", *parts)
    path.mkdir(parents=True, exist_ok=True)
    return path
