"""``office``: a straight or L-shaped corridor, double- or single-loaded with 4-16 rooms of
3-8 m behind doorways of 0.8-1.2 m at varied offsets; some neighbouring rooms share a door, and
one or two are meeting rooms (6-8 m wide, often with a glass front).

A single-loaded corridor has the façade (shell with windows) on its other side; rooms have
windows in their outer walls; partitions are drywall with wooden or metal door frames.
"""

from __future__ import annotations

import numpy as np

from .corridors import add_doors, add_windows, fill_rooms, grown_sides, network, span, transform
from .draws import chance, cm, draw_style, pick
from .emit import counted
from .layout import ROOM_ROLES, Box, Draft, Layout, Space, envelope_of, shared_side
from .sources import Slot

ROOMS = (4, 16)
CLEAR_WIDTH_M = (1.8, 2.6)
DOOR_M = (0.8, 1.2)


def build(rng: np.random.Generator) -> Draft | None:
    style = draw_style(rng)
    shape = pick(rng, ("straight", "L"), (0.65, 0.35))
    double = chance(rng, 0.6)
    clear = cm(rng, *CLEAR_WIDTH_M)
    width = 2 * ((clear + style.partition_t + 1) // 2)
    target = int(rng.integers(ROOMS[0], ROOMS[1] + 1))
    if shape == "straight":
        vertices, edges = [(0, 0), (cm(rng, 12, 40), 0)], [(0, 1)]
    else:
        vertices, edges = [(0, 0), (cm(rng, 12, 30), 0), (cm(rng, 12, 30), cm(rng, 10, 25))], [(0, 1), (1, 2)]
        vertices[2] = (vertices[1][0], vertices[2][1])
    layout = Layout(style)
    legs, junctions = network(layout, transform(rng, vertices), edges, width)
    loaded, facade = [], []  # (corridor, side, room depth), (corridor, side)
    for leg in legs:
        outer = leg.outer or pick(rng, leg.sides())  # a straight corridor: either side may be the façade
        for side in leg.sides():
            if double or side != outer:
                loaded.append((leg.space, side, cm(rng, 3.5, 7.0)))
            else:
                facade.append((leg.space, side))
    meetings = set(rng.choice(target, size=int(pick(rng, (1, 2), (0.6, 0.4))), replace=False).tolist())
    rooms = fill_rooms(rng, layout, loaded, target, meetings)
    if len(rooms) < ROOMS[0]:
        return None
    _trim(rng, layout, legs, rooms)
    if not any(layout.spaces[r].role == "meeting" for r, _ in rooms):  # no meeting room fitted: the largest
        r = max((r for r, _ in rooms), key=lambda r: layout.spaces[r].box.area_m2)
        layout.spaces[r] = Space("meeting", layout.spaces[r].box, glass_front=chance(rng, 0.6))

    doors = joined = 0
    for r, leg in rooms:
        s = layout.spaces[r]
        count = 2 if s.role == "meeting" and chance(rng, 0.5) else 1
        doors += add_doors(rng, layout, r, leg, count, DOOR_M)
    for a, _ in rooms:
        for b, _ in rooms:
            line = shared_side(layout.spaces[a].box, layout.spaces[b].box) if a < b else None
            if line and line[3] - line[2] >= 250 and chance(rng, 0.3):
                joined += add_doors(rng, layout, a, b, 1, (0.8, 0.9))
    doors += joined

    bands = [grown_sides(layout.spaces[leg].box, [side], depth) for leg, side, depth in loaded]
    if double:
        bands += [layout.spaces[j].box.grown(max(d for _, _, d in loaded)) for j in junctions]
    layout.envelope = envelope_of(bands + [s.box for s in layout.spaces])
    for leg, side in facade:
        add_windows(rng, layout, leg, side)
    for r, leg in rooms:
        back = _back_side(layout, r, leg)
        if chance(rng, 0.8):
            lo, hi = span(layout.spaces[r].box, back)
            w = (hi - lo) * rng.uniform(0.4, 0.7)
            mid = (lo + hi) / 2 + rng.uniform(-0.1, 0.1) * (hi - lo)
            layout.windows.append((r, back, 5 * round((mid - w / 2) / 5), 5 * round((mid + w / 2) / 5)))
    for leg in legs:
        for end in leg.ends:
            if chance(rng, 0.25):
                layout.leaves[leg.space, end] = style.leaf
            elif chance(rng, 0.5):
                lo, hi = span(layout.spaces[leg.space].box, end)
                layout.windows.append((leg.space, end, lo + 40, hi - 40))

    n_meeting = layout.count("meeting")
    loading = "double" if double else "single"
    length = sum(max(layout.spaces[g.space].box.width, layout.spaces[g.space].box.height) for g in legs) / 100
    rooms_text = f"{counted(len(rooms), 'room')} ({counted(n_meeting, 'meeting room')})"
    summary = (f"{shape} {loading}-loaded office: {rooms_text}, {counted(doors, 'doorway')} "
               f"({joined} between rooms), {length:.1f} m of corridor {clear / 100:.2f} m clear")
    description = (f"A generated {shape} office, {loading}-loaded: {rooms_text} behind "
                   f"{counted(doors - joined, 'doorway')} of {DOOR_M[0]:g}-{DOOR_M[1]:g} m, "
                   f"{counted(joined, 'door')} between neighbouring rooms, along {length:.1f} m of corridor "
                   f"{clear / 100:.2f} m wide. Shell {style.shell}, partitions drywall, door frames {style.frame}. "
                   "Source A is in a room, hidden from most of the plan.")
    slots = (Slot(ROOM_ROLES, hidden=True), Slot(("corridor", "junction")), Slot(ROOM_ROLES))
    return Draft(layout, summary, description, slots, {"rooms": len(rooms), "doorways": doors,
                                                       "corridor_m": length, "shape": shape, "meeting_rooms": n_meeting,
                                                       "joined": joined, "loading": loading})


def _trim(rng: np.random.Generator, layout: Layout, legs: list, rooms: list[tuple[int, int]]) -> None:
    """Shorten each dead end of a corridor to 0.5-3 m past its last room (3-6 m of corridor from
    the junction when no room is on it): a corridor as long as its rooms need."""
    for leg in legs:
        i = leg.space
        b = layout.spaces[i].box
        mine = [layout.spaces[r].box for r, parent in rooms if parent == i]
        lo, hi = (b.x0, b.x1) if leg.axis == "h" else (b.y0, b.y1)
        if mine:
            first = min(r.x0 if leg.axis == "h" else r.y0 for r in mine)
            last = max(r.x1 if leg.axis == "h" else r.y1 for r in mine)
        for end in leg.ends:
            if end in ("W", "S"):
                lo = first - cm(rng, 0.5, 3.0) if mine else hi - cm(rng, 3.0, 6.0)
            else:
                hi = last + cm(rng, 0.5, 3.0) if mine else lo + cm(rng, 3.0, 6.0)
        box = Box(lo, b.y0, hi, b.y1) if leg.axis == "h" else Box(b.x0, lo, b.x1, hi)
        layout.spaces[i] = Space("corridor", box)


def _back_side(layout: Layout, room: int, corridor: int) -> str:
    """The side of a room opposite its corridor."""
    r, c = layout.spaces[room].box, layout.spaces[corridor].box
    if r.y0 == c.y1:
        return "N"
    if r.y1 == c.y0:
        return "S"
    return "E" if r.x0 == c.x1 else "W"
