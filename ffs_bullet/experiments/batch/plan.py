"""The plan of a batch: which paired trials it runs, and what one run of it did."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from ... import __version__
from ...controllers import controller_class, controller_identity
from ...errors import InputError
from ..metrics import throughput
from ..outputs import describe
from ...world import load_world
from ..trial import TrialSettings, TrialSpec


@dataclass(frozen=True)
class Batch:
    """What a batch runs: ``trials`` paired trials per source for each controller, with
    per-controller parameter overrides ``params`` ((controller, ((name, value), ...)), ...)."""

    world: str
    controllers: tuple[str, ...]
    sources: tuple[str, ...]
    trials: int
    seed: int = 0
    params: tuple[tuple[str, tuple], ...] = ()
    settings: TrialSettings = field(default_factory=TrialSettings)

    def __post_init__(self):
        for name, items in (("--controllers", self.controllers), ("--sources", self.sources)):
            if not items:
                raise InputError("expected at least one name", key=name)
            if len(set(items)) != len(items):
                raise InputError(f"expected distinct names, got {', '.join(items)}", key=name)
        for c in self.controllers:
            controller_class(c)
        if not (isinstance(self.trials, int) and self.trials >= 1):
            raise InputError(f"expected a positive number of trials, got {self.trials}", key="--trials")
        if not 0 <= self.seed < 2**63:
            raise InputError(f"expected a non-negative integer, got {self.seed}", key="--seed")
        if self.settings.survey:
            from ...radio.survey import check_survey

            check_survey(self.settings.survey, load_world(self.world), self.sources)
        if self.settings.radio_engine != "image":
            from ..options import prepare_radio

            prepare_radio(self.settings, load_world(self.world), self.sources)

    def plan(self) -> list[TrialSpec]:
        """Every trial, source by source, trial by trial, controller by controller."""
        overrides = dict(self.params)
        return [TrialSpec(world=self.world, source=s, controller=c, params=tuple(overrides.get(c, ())),
                          seed=self.seed, trial=t)
                for s in self.sources for t in range(self.trials) for c in self.controllers]

    def identity(self) -> dict:
        """Plain data of everything that determines each trial's result (what ``batch.json``
        holds): the world by its content, not by the name or path it was given as; the code
        (:func:`code_identity`); not the number of trials, so that a rerun with more trials
        extends the batch."""
        data = json.loads(json.dumps({**describe(self), "code": code_identity(self.controllers, self.params)},
                                     default=str))
        data.pop("trials")
        data["world"] = load_world(self.world).fingerprint
        return data

    def note(self) -> dict:
        """What ``batch.json`` notes for people beside the identity: the world as last given."""
        return {"world": self.world}


def code_identity(controllers, params) -> dict:
    """The code a batch's results come from: the package version, and each controller's
    identity and parameters (:func:`~ffs_bullet.controllers.controller_identity`; a plugged-in
    controller by the digest of its module's source) with the batch's ``params`` overrides."""
    overrides = dict(params)
    return {"version": __version__,
            "controllers": {c: controller_identity(c, dict(overrides.get(c, ()))) for c in controllers}}


def slot(row: dict) -> tuple:
    """Where a row of ``trials.jsonl`` sits in a batch folder, which holds one seed: (world,
    source, controller, trial), the world by its floor plan's name (a suite's worlds have
    different names; the same plan given by another path is the same world)."""
    return row["world"], row["source"], row["controller"], row["trial"]


@dataclass
class BatchRun:
    """The rows of a batch in plan order, and what this run did (``elapsed_s`` wall time)."""

    rows: list[dict]
    computed: int
    skipped: int
    elapsed_s: float

    @property
    def trials_per_min(self) -> float | None:
        return throughput(self.computed, self.elapsed_s)
