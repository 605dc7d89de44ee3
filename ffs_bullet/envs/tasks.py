"""The worlds and sources an environment's episodes are drawn from.

A :class:`TaskPool` holds a list of worlds (names or YAML paths, or the worlds a suite file
lists) and, optionally, the names of the sources to search for; without names every source of
each world is a task. An episode's world and source are drawn from the pool by its seed and
trial alone (a generator of its own, ``SeedSequence([seed, trial, TASK_TAG])``, apart from the
trial's streams), so the same seed gives the same task, and a pool of one world and one source
leaves the trial exactly as ``ffs-bullet run`` runs it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..config import Reader, load_yaml
from ..errors import InputError
from ..world import FloorPlan, load_world

#: Entropy word that sets the task draw's generator apart from the trial's own streams.
TASK_TAG = 0x7A5C


def suite_worlds(path: str | Path) -> list[str]:
    """The worlds (YAML paths) a suite file lists: a mapping whose ``worlds`` key lists world
    names or paths, paths relative to the suite file. The one place that reads suite files, so a
    richer suite format needs only this function changed."""
    path = Path(path)
    doc = Reader(load_yaml(path), str(path))
    doc.reject_unknown(["name", "description", "worlds"])
    out = []
    for i, entry in enumerate(doc.sequence("worlds", min_len=1)):
        if not isinstance(entry, str) or not entry.strip():
            doc.fail(f"expected a world name or path, got {entry!r}", f"worlds[{i}]")
        relative = path.parent / entry
        out.append(str(relative) if relative.suffix in (".yaml", ".yml") and relative.exists() else entry)
    return out


def _names(value, field: str) -> list[str]:
    """One name or path, or a non-empty list of them, as a list of strings."""
    items = [value] if isinstance(value, (str, Path)) else value
    if not isinstance(items, Sequence) or isinstance(items, (str, bytes)) or not items:
        raise InputError(f"expected a name or a non-empty list of names, got {value!r}", key=field)
    for item in items:
        if not isinstance(item, (str, Path)) or not str(item).strip():
            raise InputError(f"expected a name, got {item!r}", key=field)
    return [str(item) for item in items]


def load_plan(world: str, field: str) -> FloorPlan:
    """The world ``world`` (name or path), its errors keyed by the environment's ``field``."""
    try:
        return load_world(world)
    except InputError as exc:
        if exc.key == "--world":
            raise InputError(exc.message, key=field) from None
        raise


class TaskPool:
    """Worlds and sources to draw episodes from; every world is loaded and checked at once, so
    a bad name fails when the environment is made, with the keyword named."""

    def __init__(self, world=None, source=None, suite: str | Path | None = None):
        if suite is not None and world is not None:
            raise InputError("give world or suite, not both", key="suite")
        worlds = suite_worlds(suite) if suite is not None else _names("steinman6" if world is None else world, "world")
        self.worlds = worlds
        self.plans = {w: load_plan(w, "suite" if suite is not None else "world") for w in worlds}
        self.sources = None if source is None else _names(source, "source")
        for w, plan in self.plans.items():
            for name in self.sources or ():
                if name not in plan.source_names:
                    plan.source(name)  # raises: names the world, the source and the choices

    def plan(self, world: str) -> FloorPlan:
        """A world of the pool, or any other world by name or path (loaded once)."""
        if world not in self.plans:
            self.plans[world] = load_plan(world, "options['world']")
        return self.plans[world]

    def draw(self, seed: int, trial: int, world: str | None = None, source: str | None = None) -> tuple[str, str]:
        """The (world, source) of trial ``trial`` of ``seed``; ``world`` or ``source`` fix that
        part (an unknown one raises, naming the option)."""
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([int(seed), int(trial), TASK_TAG])))
        if world is None:
            world = self.worlds[int(rng.integers(len(self.worlds)))]
        plan = self.plan(world)
        if source is None:
            names = [s for s in plan.source_names if self.sources is None or s in self.sources]
            if not names:
                raise InputError(f"world '{plan.name}' has none of the sources {', '.join(self.sources)}",
                                 key="options['world']")
            source = names[int(rng.integers(len(names)))]
        elif source not in plan.source_names:
            try:
                plan.source(source)
            except InputError as exc:
                raise InputError(exc.message, source=exc.source, key="options['source']") from None
        return world, source
