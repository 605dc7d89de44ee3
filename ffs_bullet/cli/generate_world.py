"""``ffs-bullet generate-world``: seeded floor plans of a kind written as world files."""

from __future__ import annotations

import time

from ..errors import InputError
from ..experiments.files import output_dir
from ..worldgen import KINDS, check_kind, check_seed, generate, write_world
from .common import add_json, emit_json

HELP = "write seeded floor plans (hallway, office, hall) as world files"


def add_arguments(p) -> None:
    p.add_argument("--kind", required=True, metavar="KIND", help=f"kind of building: {', '.join(KINDS)}")
    p.add_argument("--seed", type=int, required=True, help="seed of the first world")
    p.add_argument("--count", type=int, default=1, help="how many worlds: seeds SEED .. SEED+COUNT-1")
    p.add_argument("--out", metavar="DIR", required=True, help="output folder for the world files (created if need be)")
    add_json(p)


def run(args) -> int:
    check_kind(args.kind)
    check_seed(args.seed)
    if args.count < 1:
        raise InputError(f"expected a count >= 1, got {args.count}", key="--count")
    check_seed(args.seed + args.count - 1, key="--count")
    out = output_dir(args.out)
    entries = []
    for seed in range(args.seed, args.seed + args.count):
        t0 = time.perf_counter()
        world = generate(args.kind, seed)
        try:
            path = write_world(world, out)
        except OSError as exc:
            raise InputError(f"cannot write a world file ({exc.strerror})", source=str(out), key="--out") from None
        entry = {**world.info(path.resolve()), "generate_s": round(time.perf_counter() - t0, 4)}
        entries.append(entry)
        if not args.json:
            print(f"{path}: {entry['area_m2']:.0f} m2, {entry['rooms']} rooms, {entry['doorways']} doorways, "
                  f"sources {', '.join(s['name'] for s in entry['sources'])} ({entry['generate_s']:.2f} s)")
    if args.json:
        emit_json({"worlds": entries})
    return 0
