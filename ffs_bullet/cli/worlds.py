"""``ffs-bullet worlds``: the shipped worlds, each with its floor area, sources and description."""

from __future__ import annotations

import re

from .. import WORLDS_DIR
from ..world import load_world, world_names
from .common import emit_json

HELP = "list the shipped worlds: name, floor area, sources and a line of description"
#: Characters of description a table line shows.
DESCRIPTION_CHARS = 64


def add_arguments(p) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")


def first_sentence(text: str) -> str:
    """The first sentence of ``text`` on one line."""
    line = " ".join(text.split())
    return re.split(r"(?<=[.!?])\s+(?=[A-Z])", line, maxsplit=1)[0]


def describe_worlds() -> list[dict]:
    """Name, file, navigable floor area (m2), source names and first sentence of each shipped world."""
    rows = []
    for name in world_names():
        plan = load_world(name)
        rows.append({"name": name, "file": str(WORLDS_DIR / f"{name}.yaml"), "area_m2": round(plan.free_space.area, 1),
                     "sources": list(plan.source_names), "description": first_sentence(plan.description)})
    return rows


def run(args) -> int:
    rows = describe_worlds()
    if args.json:
        emit_json({"worlds": rows})
        return 0
    width = max(len(r["name"]) for r in rows)
    print(f"{'world':<{width}}  {'floor m2':>8}  {'sources':<12}  description")
    for r in rows:
        text = r["description"]
        if len(text) > DESCRIPTION_CHARS:
            text = text[:DESCRIPTION_CHARS - 1].rstrip() + "…"
        print(f"{r['name']:<{width}}  {r['area_m2']:>8.1f}  {','.join(r['sources']):<12}  {text}")
    print(f"files in {WORLDS_DIR}; pass a name or a YAML path to --world")
    return 0
