"""Write a copy of a world file turned about the origin and moved: the same floor plan at an angle
to the cell grid and far from the origin, to check that nothing depends on walls being
axis-aligned or near (0, 0).

    python scripts/turn_world.py worlds/steinman6.yaml out/steinman6_turned.yaml --degrees 37 --shift=-500,1000
"""

from __future__ import annotations

import argparse
import math
import sys

import yaml

from ffs_bullet.config import load_yaml
from ffs_bullet.errors import InputError
from ffs_bullet.world import parse_world, resolve_world


def turned(doc: dict, degrees: float, shift: tuple[float, float]) -> dict:
    """The world document ``doc`` with every point turned by ``degrees`` about the origin, then
    moved by ``shift`` (m)."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))

    def move(p):
        return [c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1]]

    out = dict(doc, name=f"{doc['name']}_turned")
    out["walls"] = [dict(w, **({"polyline": [move(p) for p in w["polyline"]]} if "polyline" in w else
                               {"from": move(w["from"]), "to": move(w["to"])})) for w in doc["walls"]]
    out["sources"] = [dict(src, position=move(src["position"])) for src in doc["sources"]]
    start = doc.get("start")
    if start and "positions" in start:
        out["start"] = dict(start, positions=[move(p) for p in start["positions"]])
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("world", help="world name or YAML file")
    parser.add_argument("out", help="where to write the turned copy")
    parser.add_argument("--degrees", type=float, default=37.0, help="turn (degrees, counter-clockwise; default 37)")
    parser.add_argument("--shift", default="0,0", help="then move by X,Y (m; default 0,0)")
    args = parser.parse_args(argv)
    try:
        shift = tuple(float(v) for v in args.shift.split(","))
        if len(shift) != 2:
            raise ValueError
    except ValueError:
        print(f"turn_world: error: --shift: expected X,Y in metres, got '{args.shift}'", file=sys.stderr)
        return 2
    try:
        path = resolve_world(args.world)
        doc = load_yaml(path)
        parse_world(doc, str(path))  # refuse what the loader refuses, with its message
        copy = turned(doc, args.degrees, shift)
        parse_world(copy, args.out)  # and a copy it would refuse (moved beyond its coordinate limit)
    except InputError as exc:
        print(f"turn_world: error: {exc}", file=sys.stderr)
        return 2
    with open(args.out, "w") as fh:
        yaml.safe_dump(copy, fh, sort_keys=False)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
