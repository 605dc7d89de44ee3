"""Suites: named lists of worlds, each with the sources to search for, for batches and tuning.

The file format::

    name: generated                  # required
    description: free text           # optional
    sources: all                     # optional default of every entry: all (the default) or a list
    worlds:                          # at least one entry
      - steinman6                    # a shipped world's name, or a YAML path (relative to this file)
      - {world: office, sources: [B, C]}
      - {generate: {kind: hallway, seed: 0}}               # a generated world
      - {generate: {kind: hall, seed: 4}, sources: [A, B]}

A generated world is written into the folder the caller names (a batch's or a study's), as
``<kind>_<seed>.yaml``, so that trials in other processes load it by path; the same kind and seed
give the same file, and a file there that differs (another generator version) is refused. Every
world's ``digest`` (of its file's text) is part of what a batch or a study records, so a rerun
over changed worlds is refused instead of mixing them.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from .. import WORLDS_DIR
from ..config import Reader, did_you_mean, load_yaml
from ..errors import InputError
from ..world import load_world, resolve_world, world_names
from . import KINDS, generate, write_world

#: Kinds of suite entries that are not generated.
SHIPPED, FILE = "shipped", "file"
#: The shipped suites (``worlds/suites/<name>.yaml``).
SUITES_DIR = WORLDS_DIR / "suites"


@dataclass(frozen=True)
class SuiteWorld:
    """One world of a suite: its ``name`` (the world file's ``name:``, the key of per-world
    figures), ``world`` as a TrialSpec takes it (a shipped name or a file path), the sources to
    search for, its ``kind`` (a generator kind, "shipped" or "file"), the generator seed (or
    None) and the digest of its file."""

    name: str
    world: str
    sources: tuple[str, ...]
    kind: str
    seed: int | None
    digest: str


@dataclass(frozen=True)
class Suite:
    name: str
    worlds: tuple[SuiteWorld, ...]
    description: str = ""
    path: str = ""

    def find(self, name) -> SuiteWorld | None:
        """The world called ``name``, or None."""
        return next((w for w in self.worlds if w.name == name), None)

    @property
    def kinds(self) -> tuple[str, ...]:
        """The kinds of its worlds, in order of first appearance."""
        return tuple(dict.fromkeys(w.kind for w in self.worlds))


def suite_names() -> list[str]:
    """Names of the shipped suites."""
    return sorted(p.stem for p in SUITES_DIR.glob("*.yaml"))


def resolve_suite(name_or_path: str | Path) -> Path:
    """A shipped suite's name (``generated``) or a path to a suite YAML -> the file's path."""
    text = str(name_or_path)
    if Path(text).suffix in (".yaml", ".yml") or "/" in text or Path(text).exists():
        return Path(text)
    if (SUITES_DIR / f"{text}.yaml").exists():
        return SUITES_DIR / f"{text}.yaml"
    names = suite_names()
    raise InputError(f"unknown suite '{text}'{did_you_mean(text, names)}; shipped suites: {', '.join(names)} (or "
                     "give a path to a suite YAML)", key="--suite")


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def load_suite(path: str | Path, worlds_dir: str | Path) -> Suite:
    """Read and validate a suite file; generated worlds are written into ``worlds_dir``."""
    return parse_suite(load_yaml(path), str(path), Path(path).resolve().parent, Path(worlds_dir))


def parse_suite(data, source: str, base: Path, worlds_dir: Path) -> Suite:
    """Validate a parsed suite document (paths relative to ``base``)."""
    doc = Reader(data, source)
    doc.reject_unknown(("name", "description", "sources", "worlds"))
    name = doc.string("name")
    description = doc.raw("description", "")
    if not isinstance(description, str):
        doc.fail("expected a string", "description")
    default = _sources_spec(doc, "sources")
    worlds: list[SuiteWorld] = []
    for i, entry in enumerate(doc.sequence("worlds", min_len=1)):
        key = f"worlds[{i}]"
        if isinstance(entry, str):
            entry = {"world": entry}
        r = Reader(entry, source, key)
        r.reject_unknown(("world", "generate", "sources"))
        if r.has("world") == r.has("generate"):
            r.fail("expected exactly one of 'world' (a name or a path) and 'generate' ({kind, seed})")
        text, world, kind, seed = _generated(r, worlds_dir) if r.has("generate") else _named(r, base)
        plan = load_world(world)
        wanted = _sources_spec(r, "sources") if r.has("sources") else default
        sources = plan.source_names if wanted is None else tuple(wanted)
        for s in sources:
            if s not in plan.source_names:
                r.fail(f"unknown source '{s}'{did_you_mean(s, plan.source_names)}; world '{plan.name}' has "
                       f"{', '.join(plan.source_names)}", f"{key}.sources" if r.has("sources") else "sources")
        if any(w.name == plan.name for w in worlds):
            r.fail(f"world '{plan.name}' is already in the suite: expected each world once")
        worlds.append(SuiteWorld(plan.name, world, sources, kind, seed, _digest(text)))
    return Suite(name=name, worlds=tuple(worlds), description=description, path=source)


def _sources_spec(r: Reader, key: str) -> list[str] | None:
    """``all`` (None) or a non-empty list of distinct names."""
    value = r.raw(key, "all")
    if value == "all":
        return None
    names = r.sequence(key, min_len=1)
    if not all(isinstance(n, str) and n for n in names) or len(set(names)) != len(names):
        r.fail(f"expected 'all' or a list of distinct source names, got {names!r}", r.child_key(key))
    return names


def named_world(r: Reader, base: Path) -> tuple[str, str]:
    """The ``world`` of an entry as a TrialSpec takes it and its kind: a shipped world's name as
    given ("shipped"), or a path resolved against ``base`` that must exist ("file")."""
    text = r.string("world")
    if Path(text).suffix in (".yaml", ".yml") or "/" in text:
        path = Path(text) if Path(text).is_absolute() else base / text
        if not path.is_file():
            r.fail(f"world file not found: {path}", r.child_key("world"))
        return str(path.resolve()), FILE
    names = world_names()
    if text not in names:
        r.fail(f"unknown world '{text}'{did_you_mean(text, names)}; shipped worlds: {', '.join(names)} (or give a "
               "path to a world YAML)", r.child_key("world"))
    return text, SHIPPED


def _named(r: Reader, base: Path) -> tuple[str, str, str, None]:
    world, kind = named_world(r, base)
    return resolve_world(world).read_text(encoding="utf-8"), world, kind, None


def _generated(r: Reader, worlds_dir: Path) -> tuple[str, str, str, int]:
    g = r.sub("generate")
    g.reject_unknown(("kind", "seed"))
    kind = g.string("kind", choices=KINDS)
    seed = g.number("seed", low=0, high=2**63 - 1, integer=True)
    world = generate(kind, seed)
    path = worlds_dir / f"{world.name}.yaml"
    if path.exists() and path.read_text(encoding="utf-8") != world.text:
        raise InputError(f"holds another version of generated world {world.name} (an older generator?); remove it "
                         "or choose another output folder", source=str(path))
    try:
        worlds_dir.mkdir(parents=True, exist_ok=True)
        if not path.exists():
            write_world(world, worlds_dir)
    except OSError as exc:
        raise InputError(f"cannot write generated world {world.name} ({exc.strerror})", source=str(worlds_dir)) \
            from None
    return world.text, str(path.resolve()), kind, seed
