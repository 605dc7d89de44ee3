"""The plan of a batch over a suite of worlds: a :class:`Batch` per world, run as one.

Every world of the suite gets the same controllers, trials, seed, parameters and settings; trial
``t`` of a world's source starts in the same place for every controller (paired starts). The
whole plan runs through :func:`run_batch` like a one-world batch (one ``trials.jsonl``, resumable,
refused in a folder that holds another batch), and ``batch.json`` records each world's file
digest, so a rerun over worlds that changed is refused.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from ...worldgen.suite import Suite
from ..outputs import describe
from ..trial import TrialSettings, TrialSpec
from .plan import Batch, code_identity


@dataclass(frozen=True)
class SuiteBatch:
    """``trials`` paired trials per source of every world of ``suite`` for each controller."""

    suite: Suite
    controllers: tuple[str, ...]
    trials: int
    seed: int = 0
    params: tuple[tuple[str, tuple], ...] = ()
    settings: TrialSettings = field(default_factory=TrialSettings)

    def __post_init__(self):
        self.batches()  # validates controllers, trials and seed as a one-world batch does

    def batches(self) -> list[Batch]:
        """The one-world batch of each world, in suite order."""
        return [Batch(world=w.world, controllers=self.controllers, sources=w.sources, trials=self.trials,
                      seed=self.seed, params=self.params, settings=self.settings) for w in self.suite.worlds]

    def plan(self) -> list[TrialSpec]:
        """Every trial, world by world (then as :meth:`Batch.plan`)."""
        return [spec for b in self.batches() for spec in b.plan()]

    def identity(self) -> dict:
        """Plain data of everything that determines the results (what ``batch.json`` holds); the
        suite file's own path is left out, its worlds' names, files, sources and digests are in,
        and the code as in :meth:`Batch.identity`."""
        data = json.loads(json.dumps({**describe(self), "code": code_identity(self.controllers, self.params)},
                                     default=str))
        data.pop("trials")
        data["suite"].pop("path", None)
        data["suite"].pop("description", None)
        return data

    def note(self) -> dict:
        """What ``batch.json`` notes for people beside the identity: the suite's name and file."""
        return {"suite": self.suite.name, "suite_file": str(self.suite.path) if self.suite.path else None}
