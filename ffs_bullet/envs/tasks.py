"""The worlds and sources an environment's episodes are drawn from.

A :class:`TaskPool` holds a list of worlds (names or YAML paths, or the worlds of a suite: a
shipped suite's name such as ``generated``, or a suite file, with the sources it names for each
world) and, optionally, the names of the sources to search for; without names every source of
each world (of the suite's sources) is a task. An episode's world and source are drawn from the pool by its seed and
trial alone (a generator of its own, ``SeedSequence([seed, trial, TASK_TAG])``, apart from the
trial's streams), so the same seed gives the same task, and a pool of one world and one source
leaves the trial exactly as ``ffs-bullet run`` runs it.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..world import FloorPlan, load_world
from ..worldgen.suite import Suite, load_suite, resolve_suite

#: Entropy word that sets the task draw's generator apart from the trial's own streams.
TASK_TAG = 0x7A5C


def read_suite(suite: str | Path, worlds_dir: str | Path) -> Suite:
    """The suite ``suite`` (a shipped suite's name or a suite file), its generated worlds written
    into ``worlds_dir``; errors keyed by the environment's ``suite`` keyword."""
    try:
        return load_suite(resolve_suite(suite), worlds_dir)
    except InputError as exc:
        if exc.key == "--suite":
            raise InputError(exc.message, key="suite") from None
        raise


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
        self.suite_sources: dict[str, tuple[str, ...]] = {}
        if suite is not None:
            self._generated = tempfile.TemporaryDirectory(prefix="ffs_bullet_suite_")  # lives as long as the pool
            entries = read_suite(suite, self._generated.name).worlds
            worlds = [w.world for w in entries]
            self.suite_sources = {w.world: w.sources for w in entries}
        else:
            worlds = _names("steinman6" if world is None else world, "world")
        self.worlds = worlds
        self.plans = {w: load_plan(w, "suite" if suite is not None else "world") for w in worlds}
        self.sources = None if source is None else _names(source, "source")
        for plan in self.plans.values():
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
            allowed = self.suite_sources.get(world, plan.source_names)
            names = [s for s in plan.source_names if s in allowed and (self.sources is None or s in self.sources)]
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
