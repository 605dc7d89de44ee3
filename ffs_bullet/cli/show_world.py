"""``ffs-bullet show-world``: validate a world, say what it holds and where starts are drawn, and
draw it, without running a trial."""

from __future__ import annotations

from .common import add_json, add_out, emit_json

HELP = "validate a world (a name or a YAML file), list its sources and start region, and draw it"


def add_arguments(p) -> None:
    p.add_argument("world", metavar="NAME|YAML", help="a shipped world (see `ffs-bullet worlds`) or a world YAML file")
    add_out(p, "out/show-world", "output folder for the drawing <world>.png")
    add_json(p)


def run(args) -> int:
    from ..experiments.files import output_dir
    from ..world import load_world, resolve_world, start_summary

    plan = load_world(args.world)
    sources = start_summary(plan)
    out = output_dir(args.out)
    from ..figures.world import plot_world

    figure = plot_world(out / f"{plan.name}.png", plan).resolve()
    result = {"world": plan.name, "file": str(resolve_world(args.world).resolve()),
              "area_m2": round(plan.free_space.area, 2), "min_distance_m": plan.start.min_distance,
              "fixed_starts": [list(xy) for xy in plan.start.positions], "sources": sources, "figure": str(figure)}
    if args.json:
        emit_json(result)
        return 0
    print(f"{plan.name} ({result['file']}): {plan.free_space.area:.1f} m2 of floor, {len(plan.walls)} walls")
    for s in sources:
        x, y = s["position"]
        where = "not reachable from the start region" if not s["reachable"] else "reachable from the start region"
        if s["start_distance_m"]:
            near, far = s["start_distance_m"]
            where += f", starts drawn from {s['start_area_m2']:.1f} m2, {near:.1f}-{far:.1f} m from it"
        elif plan.start.positions:
            n = len(plan.start.positions)
            where += " (from the fixed start)" if n == 1 else f" (from each of the {n} fixed starts)"
        print(f"  source {s['name']} at ({x:g}, {y:g}): {where}")
    print(f"figure: {figure}")
    return 0
