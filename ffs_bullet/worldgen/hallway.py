"""``hallway``: corridors 1.8-3 m wide in an L, T, U or loop, 20-60 m of corridor in all, with
door recesses and dead-end branches.

The corridor either runs along the façade (its outer side is the shell, with windows) or
between offices (the plan does not model them: drywall or brick on both sides). Dead-end
branches (3-8 m) leave the corridor into the offices and often end at a closed door, as may the
corridor's own ends; door recesses (0.9-1.2 m, 0.25-0.4 m deep, closed doors at the back) line
the sides toward the offices.
"""

from __future__ import annotations

import numpy as np

from .corridors import OPPOSITE, add_recesses, add_windows, attached, grown_sides, network, span, transform
from .draws import chance, cm, draw_style, pick
from .emit import counted
from .layout import Draft, Layout, Space, envelope_of
from .sources import Slot

SHAPES = ("L", "T", "U", "loop")
#: Total corridor centre-line length (m), dead-end branches included.
LENGTH_M = (20.0, 60.0)
CLEAR_WIDTH_M = (1.8, 3.0)
CORRIDOR_ROLES = ("corridor", "junction")


def _shape(rng: np.random.Generator, shape: str) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """Centre-line vertices (cm) and edges of one shape, before it is turned."""
    if shape == "L":
        a, b = cm(rng, 10, 35), cm(rng, 6, 25)
        return [(0, 0), (a, 0), (a, b)], [(0, 1), (1, 2)]
    if shape == "T":
        a, b = cm(rng, 14, 40), cm(rng, 6, 20)
        c = 5 * round((a * rng.uniform(0.25, 0.75)) / 5)
        return [(0, 0), (c, 0), (a, 0), (c, b)], [(0, 1), (1, 2), (1, 3)]
    if shape == "U":
        a, b1, b2 = cm(rng, 12, 30), cm(rng, 6, 20), cm(rng, 6, 20)
        return [(0, b1), (0, 0), (a, 0), (a, b2)], [(0, 1), (1, 2), (2, 3)]
    a, b = cm(rng, 12, 25), cm(rng, 10, 20)
    return [(0, 0), (a, 0), (a, b), (0, b)], [(0, 1), (1, 2), (2, 3), (3, 0)]


def _length(vertices, edges) -> int:
    return sum(abs(vertices[a][0] - vertices[b][0]) + abs(vertices[a][1] - vertices[b][1]) for a, b in edges)


def build(rng: np.random.Generator) -> Draft | None:
    style = draw_style(rng)
    facade = chance(rng, 0.5)
    # a leg with the shell on one side is clear - (shell - inner) / 2 narrower than one between
    # offices: draw so that both fall in CLEAR_WIDTH_M
    excess = (style.shell_t - style.inner_t) / 200 if facade else 0.0
    clear = cm(rng, CLEAR_WIDTH_M[0], CLEAR_WIDTH_M[1] - excess)
    width = 2 * ((clear + ((style.shell_t + style.inner_t) // 2 if facade else style.inner_t) + 1) // 2)
    shape = pick(rng, SHAPES)
    for _ in range(50):
        vertices, edges = _shape(rng, shape)
        total = _length(vertices, edges)
        if LENGTH_M[0] * 100 <= total <= LENGTH_M[1] * 100 and (shape != "U" or vertices[2][0] >= 900 + width):
            break
    else:
        return None
    layout = Layout(style)
    legs, junctions = network(layout, transform(rng, vertices), edges, width)
    depth = cm(rng, 4, 7)  # offices beside the corridor (not modelled)
    inner_sides = {leg.space: [s for s in leg.sides() if not (facade and s == leg.outer)] for leg in legs}

    spurs = []
    for _ in range(int(pick(rng, (0, 1, 2), (0.15, 0.45, 0.40)))):
        leg = pick(rng, legs, [layout.spaces[g.space].box.area_m2 for g in legs])
        side = pick(rng, inner_sides[leg.space])
        b = layout.spaces[leg.space].box
        spur_clear = cm(rng, CLEAR_WIDTH_M[0], min(clear / 100, 2.4))
        spur_w = spur_clear + style.inner_t
        length = cm(rng, 3, 8)
        lo, hi = span(b, side)
        if hi - lo < spur_w + 300 or total + length > LENGTH_M[1] * 100:
            continue
        pos = 5 * int(rng.integers((lo + 120) // 5, (hi - 120 - spur_w) // 5 + 1))
        box = attached(b, side, pos, pos + spur_w, length)
        if layout.fits(box, 120, allowed=(leg.space,)):
            spurs.append((layout.add(Space("corridor", box)), side))
            total += length
    ends = [(leg.space, e) for leg in legs for e in leg.ends] + [(i, side) for i, side in spurs]
    closed = 0
    spur_ids = {i for i, _ in spurs}
    for i, side in ends:
        if chance(rng, 0.5 if i in spur_ids else 0.3):
            layout.leaves[i, side] = style.leaf
            closed += 1

    door = cm(rng, 0.9, 1.2) + style.inner_t
    recesses = 0
    for leg in legs:
        for side in inner_sides[leg.space]:
            recesses += add_recesses(rng, layout, leg.space, side, door, style.leaf)
    for i, side in spurs:
        for s in (("W", "E") if side in ("N", "S") else ("S", "N")):
            recesses += add_recesses(rng, layout, i, s, door, style.leaf)

    bands = [grown_sides(layout.spaces[g.space].box, inner_sides[g.space] if facade else g.sides(), depth)
             for g in legs]
    bands += [grown_sides(layout.spaces[i].box, [s for s in "NSEW" if s not in (side, OPPOSITE[side])], depth)
              for i, side in spurs]
    if not facade:
        bands += [layout.spaces[j].box.grown(depth) for j in junctions]
    layout.envelope = envelope_of(bands + [s.box for s in layout.spaces])
    for leg in legs:
        if facade and leg.outer:
            add_windows(rng, layout, leg.space, leg.outer)
    for i, side in ends:
        if (i, side) not in layout.leaves and chance(rng, 0.3):
            lo, hi = span(layout.spaces[i].box, side)
            layout.windows.append((i, side, lo + 40, hi - 40))

    where = "along the façade" if facade else "between offices"
    features = (f"{counted(len(spurs), 'dead-end branch', 'dead-end branches')}, "
                f"{counted(recesses, 'door recess', 'door recesses')}")
    summary = (f"{shape}-shaped hallway {where}: {total / 100:.1f} m of corridor, {clear / 100:.2f} m clear, "
               f"{features}, {counted(closed, 'closed end')}")
    description = (f"A generated {shape}-shaped hallway {where}, {clear / 100:.2f} m between wall faces and "
                   f"{total / 100:.1f} m of corridor in all, with {features}. Shell {style.shell}, walls toward "
                   f"the offices {style.inner}, closed doors {style.leaf}. Source A is hidden from most of the "
                   "corridor.")
    slots = (Slot(CORRIDOR_ROLES, hidden=True), Slot(CORRIDOR_ROLES), Slot(CORRIDOR_ROLES))
    return Draft(layout, summary, description, slots, {"rooms": 0, "doorways": 0, "corridor_m": total / 100,
                                                       "shape": shape, "branches": len(spurs), "recesses": recesses})

