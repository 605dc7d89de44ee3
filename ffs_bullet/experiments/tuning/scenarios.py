"""Scenario sets: the worlds and sources a controller is tuned on, and those held out.

A scenario is one source of one world. It runs ``starts`` seeded trials, trial indices
``0 .. starts-1`` of the study's seed, so every evaluation of a study meets the same starts
(a paired comparison). The file format::

    name: steinman6_office        # required
    description: free text        # optional
    starts: 3                     # trials per tuning scenario (required, 1..1000)
    heldout_starts: 6             # trials per held-out scenario (default: starts)
    tuning:                       # at least one entry
      - {world: steinman6, sources: [A, C]}
    heldout:                      # optional; no scenario may be in both splits
      - {world: office, sources: [C, D]}
      - corridor                  # a world alone: all its sources
    objective:                    # optional, see Objective
      statistic: mean
      failure_penalty: 60
    budget: {travel_factor: 30}   # optional: Budget fields for every trial (trial.Budget)

``world`` is a shipped world's name or a YAML path, relative to the scenario file.

A set may draw its worlds from a suite (:mod:`ffs_bullet.worldgen.suite`) and hold out whole
worlds: with ``suite: FILE`` (a path relative to the scenario file, or a shipped suite's name),
an entry may name a world of the suite (its sources default to the suite's), and one split may
be ``rest``, every world of the suite that the other split does not name::

    suite: ../suites/generated.yaml
    tuning: [hallway_0, office_0, {world: hall_0, sources: [A]}]
    heldout: rest

The suite's generated worlds are written into the folder the caller gives (the study's).
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

from ... import WORLDS_DIR
from ...config import Reader, did_you_mean, load_yaml
from ...errors import InputError
from ...world import load_world
from ...worldgen.suite import Suite, load_suite, named_world, resolve_suite, suite_names
from ..trial import Budget, TrialSpec

#: The shipped scenario set.
DEFAULT_SCENARIOS = WORLDS_DIR / "scenarios" / "steinman6_office.yaml"
STATISTICS = ("mean", "median")
MAX_STARTS = 1000


@dataclass(frozen=True)
class Objective:
    """What a study minimises: ``statistic`` (mean or median) of the trials' scores. A successful
    trial scores its cost indicator, capped at ``failure_penalty``; a failed one max(``failure_penalty``,
    its cost indicator when it stopped), and a trial that raised (an error row) the penalty. So a
    failed trial never scores better than a success, however early it gave up. The penalty is a
    cost indicator (dimensionless, >= 1); the default 60 is what a trial that drives its whole
    default travel budget (60 x the initial distance) would score."""

    statistic: str = "mean"
    failure_penalty: float = 60.0

    def __post_init__(self):
        if self.statistic not in STATISTICS:
            raise InputError(f"expected one of {', '.join(STATISTICS)}, got '{self.statistic}'",
                             key="objective.statistic")
        if not (isinstance(self.failure_penalty, (int, float)) and math.isfinite(self.failure_penalty)
                and self.failure_penalty >= 1):
            raise InputError(f"expected a number >= 1, got {self.failure_penalty!r}", key="objective.failure_penalty")

    def score(self, row: dict) -> float:
        ci = row.get("cost_indicator")
        finite = isinstance(ci, (int, float)) and math.isfinite(ci)
        if row.get("success") and finite:
            return min(float(ci), self.failure_penalty)
        return max(self.failure_penalty, float(ci)) if finite else self.failure_penalty

    def value(self, rows: list[dict]) -> float:
        """The objective of a set of trial rows (independent of their order)."""
        if not rows:
            raise ValueError("no trials to score")
        scores = sorted(self.score(r) for r in rows)
        return math.fsum(scores) / len(scores) if self.statistic == "mean" else statistics.median(scores)

    def describe(self) -> str:
        return (f"{self.statistic} over the trials of the cost indicator (at most {self.failure_penalty:g} for a "
                f"success); a failed trial counts max({self.failure_penalty:g}, its cost indicator)")


@dataclass(frozen=True)
class Scenario:
    """One source of one world; ``world`` is what a TrialSpec takes (a name or a path)."""

    world: str
    source: str
    world_name: str

    @property
    def label(self) -> str:
        return f"{self.world_name}/{self.source}"


@dataclass(frozen=True)
class ScenarioSet:
    """A validated scenario file (see the module docstring)."""

    name: str
    tuning: tuple[Scenario, ...]
    heldout: tuple[Scenario, ...] = ()
    starts: int = 3
    heldout_starts: int = 3
    objective: Objective = Objective()
    budget: Budget | None = None
    description: str = ""
    path: str = ""

    def specs(self, split: str, controller: str, params: tuple, seed: int) -> tuple[TrialSpec, ...]:
        """The trials of one split ('tuning' or 'heldout') with these parameters."""
        scenarios, starts = (self.tuning, self.starts) if split == "tuning" else (self.heldout, self.heldout_starts)
        return tuple(TrialSpec(world=s.world, source=s.source, controller=controller, params=params, seed=seed,
                               trial=t) for s in scenarios for t in range(starts))


def load_scenarios(path: str | Path, worlds_dir: str | Path | None = None) -> ScenarioSet:
    """Read and validate a scenario file; bad input raises a one-line InputError. A suite's
    generated worlds are written into ``worlds_dir``."""
    return parse_scenarios(load_yaml(path), str(path), Path(path).resolve().parent, worlds_dir)


def parse_scenarios(data, source: str, base: Path, worlds_dir: str | Path | None = None) -> ScenarioSet:
    """Validate a parsed scenario document; relative world paths are taken from ``base``."""
    doc = Reader(data, source)
    doc.reject_unknown(("name", "description", "suite", "starts", "heldout_starts", "tuning", "heldout", "objective",
                        "budget"))
    name = doc.string("name")
    description = doc.raw("description", "")
    if not isinstance(description, str):
        doc.fail("expected a string", "description")
    starts = doc.number("starts", low=1, high=MAX_STARTS, integer=True)
    heldout_starts = doc.number("heldout_starts", starts, low=1, high=MAX_STARTS, integer=True)
    suite = _suite(doc, base, worlds_dir)
    if doc.raw("tuning", None) == "rest" and doc.raw("heldout", None) == "rest":
        doc.fail("at most one split can be 'rest'", "heldout")
    seen: dict[tuple[str, str], str] = {}
    splits = {}  # a 'rest' split is read last: it is what the other one leaves
    for key in (("heldout", "tuning") if doc.raw("tuning", None) == "rest" else ("tuning", "heldout")):
        splits[key] = _split(doc, key, base, seen, key == "tuning", suite)
    tuning, heldout = splits["tuning"], splits["heldout"]
    return ScenarioSet(name=name, tuning=tuning, heldout=heldout, starts=starts, heldout_starts=heldout_starts,
                       objective=_objective(doc), budget=_budget(doc), description=description, path=source)


def _suite(doc: Reader, base: Path, worlds_dir) -> Suite | None:
    if not doc.has("suite"):
        return None
    text = doc.string("suite")
    path = resolve_suite(text if Path(text).is_absolute() or text in suite_names() else base / text)
    if not path.is_file():
        doc.fail(f"suite file not found: {path}", "suite")
    if worlds_dir is None:
        doc.fail("a scenario set with a suite needs a folder for its generated worlds (the study's)", "suite")
    return load_suite(path, worlds_dir)


def _split(doc: Reader, key: str, base: Path, seen: dict, required: bool, suite: Suite | None) -> tuple[Scenario, ...]:
    if not required and not doc.has(key):
        return ()
    if doc.raw(key) == "rest":
        if suite is None:
            doc.fail("'rest' means the suite's other worlds: name a suite", key)
        named = {world for world, _ in seen}
        rest = [w for w in suite.worlds if w.world not in named]
        if not rest:
            doc.fail("'rest' is empty: the other split names every world of the suite", key)
        for w in rest:
            seen.update({(w.world, s): key for s in w.sources})
        return tuple(Scenario(world=w.world, source=s, world_name=w.name) for w in rest for s in w.sources)
    out = []
    for i, entry in enumerate(doc.sequence(key, min_len=1)):
        r = Reader({"world": entry} if isinstance(entry, str) else entry, doc.source, f"{key}[{i}]")
        r.reject_unknown(("world", "sources"))
        mine = suite.find(r.raw("world")) if suite is not None else None
        world = mine.world if mine else named_world(r, base)[0]
        plan = load_world(world)
        default = list(mine.sources) if mine else list(plan.source_names)
        names = r.sequence("sources", min_len=1) if r.has("sources") else default
        for j, s in enumerate(names):
            where = f"{r.key}.sources[{j}]"
            if not isinstance(s, str) or s not in plan.source_names:
                r.fail(f"unknown source {s!r}{did_you_mean(str(s), plan.source_names)}; world '{plan.name}' has "
                       f"{', '.join(plan.source_names)}", where)
            if (world, s) in seen:
                r.fail(f"scenario {plan.name}/{s} is already in {seen[world, s]}", where)
            seen[world, s] = key
            out.append(Scenario(world=world, source=s, world_name=plan.name))
    return tuple(out)


def _objective(doc: Reader) -> Objective:
    if not doc.has("objective"):
        return Objective()
    r = doc.sub("objective")
    r.reject_unknown(("statistic", "failure_penalty"))
    return Objective(statistic=r.string("statistic", "mean", choices=STATISTICS),
                     failure_penalty=r.number("failure_penalty", 60.0, low=1))


def _budget(doc: Reader) -> Budget | None:
    if not doc.has("budget"):
        return None
    r = doc.sub("budget")
    names = [f.name for f in dataclasses.fields(Budget)]
    r.reject_unknown(names)
    return Budget(**{n: r.number(n, low=0, low_open=True) for n in names if r.has(n)})
