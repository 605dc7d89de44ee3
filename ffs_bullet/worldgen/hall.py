"""``hall``: an open hall 10-25 m a side with concrete pillars and furniture-sized obstacles,
one to three corridors leaving it, and two to eight side rooms (on the hall or along the
corridors) behind doorways.

Pillars (0.4 or 0.6 m square) stand on a grid of at most 3 x 3 at least 2.5 m from the walls;
furniture (tables, shelves, counters of wood or metal) keeps at least 1 m from walls, pillars
and each other, and out of the way in front of every opening, so the free space stays
connected for the robot. The hall's outer walls have windows.
"""

from __future__ import annotations

import numpy as np

from .corridors import add_doors, add_windows, attached, fill_rooms, grown_sides, span
from .draws import chance, cm, draw_style, pick
from .emit import counted
from .layout import ROOM_ROLES, SIDES, Box, Draft, Layout, Space, WallSpec, envelope_of, shared_side
from .sources import Slot

HALL_M = (10.0, 25.0)
ROOMS = (2, 8)
DOOR_M = (0.8, 1.2)
#: Furniture: name -> (length range m, depth range m, materials).
FURNITURE = {"table": ((1.2, 2.0), (0.7, 1.0), ("wood",)), "shelf": ((1.5, 3.0), (0.4, 0.6), ("metal", "wood")),
             "counter": ((2.0, 4.0), (0.6, 0.8), ("wood",))}
#: Obstacles keep at least this far (cm) from walls, from each other and from the zones in
#: front of openings.
GAP_CM = 100


def build(rng: np.random.Generator) -> Draft | None:
    style = draw_style(rng)
    layout = Layout(style)
    hall_box = Box(0, 0, cm(rng, *HALL_M) + style.shell_t, cm(rng, *HALL_M) + style.shell_t)
    hall = layout.add(Space("hall", hall_box))
    corridors = []
    want = int(pick(rng, (1, 2, 3), (0.3, 0.45, 0.25)))
    for _ in range(4 * want):
        if len(corridors) == want:
            break
        side = pick(rng, SIDES)
        cw = 2 * ((cm(rng, 1.8, 3.0) + style.inner_t + 1) // 2)
        lo, hi = span(hall_box, side)
        pos = 5 * int(rng.integers((lo + 150) // 5, (hi - 150 - cw) // 5 + 1))
        box = attached(hall_box, side, pos, pos + cw, cm(rng, 5, 15))
        if layout.fits(box, 150, allowed=(hall,)):
            corridors.append((layout.add(Space("corridor", box)), side))

    sides = [(hall, s, cm(rng, 3, 8)) for s in SIDES]
    for c, side in corridors:
        along = ("W", "E") if side in ("N", "S") else ("S", "N")
        sides += [(c, s, cm(rng, 3, 6)) for s in along]
    order = rng.permutation(len(sides))
    target = int(rng.integers(ROOMS[0], ROOMS[1] + 1))
    meetings = {int(rng.integers(target))} if chance(rng, 0.3) else set()
    rooms = fill_rooms(rng, layout, [sides[i] for i in order], target, meetings)
    if len(rooms) < ROOMS[0]:
        return None
    doors = sum(add_doors(rng, layout, r, parent, 1, DOOR_M) for r, parent in rooms)
    for a, _ in rooms:
        for b, _ in rooms:
            line = shared_side(layout.spaces[a].box, layout.spaces[b].box) if a < b else None
            if line and line[3] - line[2] >= 250 and chance(rng, 0.25):
                doors += add_doors(rng, layout, a, b, 1, (0.8, 0.9))

    band = cm(rng, 3, 6)
    bands = [grown_sides(layout.spaces[c].box, ("W", "E") if s in ("N", "S") else ("S", "N"), band)
             for c, s in corridors]
    layout.envelope = envelope_of(bands + [s.box for s in layout.spaces])
    for side in SIDES:
        if chance(rng, 0.7):
            add_windows(rng, layout, hall, side)
    for c, side in corridors:
        if chance(rng, 0.4):
            layout.leaves[c, side] = style.leaf
        elif chance(rng, 0.3):
            lo, hi = span(layout.spaces[c].box, side)
            layout.windows.append((c, side, lo + 40, hi - 40))

    keep_clear = _openings(layout, hall)
    pillars = _pillars(rng, layout, hall_box, keep_clear)
    if not pillars:
        return None
    furniture = _furniture(rng, layout, hall_box, keep_clear + pillars)
    n_meeting = layout.count("meeting")
    w, h = (hall_box.width - style.shell_t) / 100, (hall_box.height - style.shell_t) / 100
    things = (f"{counted(len(pillars), 'pillar')} and {counted(len(furniture), 'obstacle')}, "
              f"{counted(len(corridors), 'corridor')} leaving it")
    summary = f"hall {w:.1f} m x {h:.1f} m with {things}, {counted(len(rooms), 'side room')}, " \
              f"{counted(doors, 'doorway')}"
    description = (f"A generated open hall of about {w:.1f} m x {h:.1f} m with {things}, and "
                   f"{counted(len(rooms), 'side room')} ({counted(n_meeting, 'meeting room')}) behind "
                   f"{counted(doors, 'doorway')}. Pillars concrete, shell {style.shell}, partitions drywall, "
                   f"door frames {style.frame}. Source A is in a side room, hidden from most of the plan.")
    slots = (Slot(ROOM_ROLES, hidden=True), Slot(("hall",)), Slot(("corridor", *ROOM_ROLES)))
    return Draft(layout, summary, description, slots, {"rooms": len(rooms), "doorways": doors,
                                                       "pillars": len(pillars), "obstacles": len(furniture),
                                                       "corridors": len(corridors)})


def _openings(layout: Layout, hall: int) -> list[Box]:
    """Zones inside the hall in front of its openings (corridor mouths 2.5 m deep, doors 2 m)."""
    hb = layout.spaces[hall].box
    zones = []
    for i, s in enumerate(layout.spaces):
        line = shared_side(hb, s.box) if i != hall else None
        if line is None:
            continue
        doors = [d for d in layout.doors if {d.a, d.b} == {hall, i}]
        spans = [(line[2], line[3], 250)] if layout.is_open(hall, i) else \
            [(d.centre - d.width // 2 - 60, d.centre + d.width // 2 + 60, 200) for d in doors]
        for lo, hi, depth in spans:
            axis, coord = line[:2]
            inward = 1 if coord in (hb.y0, hb.x0) else -1
            a, b = sorted((coord, coord + inward * depth))
            zones.append(Box(lo, a, hi, b) if axis == "h" else Box(a, lo, b, hi))
    return zones


def _free(box: Box, hall_box: Box, obstacles: list[Box]) -> bool:
    inside = Box(hall_box.x0 + 15 + GAP_CM, hall_box.y0 + 15 + GAP_CM, hall_box.x1 - 15 - GAP_CM,
                 hall_box.y1 - 15 - GAP_CM)
    within = inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1
    return within and not any(box.overlaps(o, GAP_CM) for o in obstacles)


def _pillars(rng: np.random.Generator, layout: Layout, hb: Box, keep_clear: list[Box]) -> list[Box]:
    """Square concrete pillars on a grid of at most 3 x 3; their footprints."""
    size = int(pick(rng, (40, 60)))
    inset, spacing = cm(rng, 2.5, 4.0), cm(rng, 4.0, 7.5)
    axes = []
    for lo, hi in ((hb.x0, hb.x1), (hb.y0, hb.y1)):
        room = hi - lo - 2 * inset
        n = max(1, min(3, room // spacing + 1)) if room >= 0 else 1
        step = room / (n - 1) if n > 1 else 0
        axes.append([5 * round((lo + inset + k * step if n > 1 else (lo + hi) / 2) / 5) for k in range(n)])
    footprints = []
    q, t = size // 4, size // 2  # a closed square of centre-line side 2q and thickness t is solid
    for x in axes[0]:
        for y in axes[1]:
            fp = Box(x - size // 2, y - size // 2, x + size // 2, y + size // 2)
            if any(fp.overlaps(z, GAP_CM) for z in keep_clear):
                continue
            corners = [(x - q, y - q), (x + q, y - q), (x + q, y + q), (x - q, y + q)]
            layout.blocks += [WallSpec(corners[k], corners[(k + 1) % 4], t, "concrete", "block") for k in range(4)]
            footprints.append(fp)
    return footprints


def _furniture(rng: np.random.Generator, layout: Layout, hb: Box, obstacles: list[Box]) -> list[Box]:
    """Two to six obstacles, each one thick wall whose footprint is the piece of furniture."""
    placed = []
    for _ in range(int(rng.integers(2, 7))):
        kind = pick(rng, list(FURNITURE))
        (l0, l1), (d0, d1), materials = FURNITURE[kind]
        length, depth, material = cm(rng, l0, l1), cm(rng, d0, d1), pick(rng, materials)
        horizontal = chance(rng, 0.5)
        w, h = (length, depth) if horizontal else (depth, length)
        for _ in range(20):
            x = 5 * int(rng.integers(hb.x0 // 5, (hb.x1 - w) // 5 + 1))
            y = 5 * int(rng.integers(hb.y0 // 5, (hb.y1 - h) // 5 + 1))
            fp = Box(x, y, x + w, y + h)
            if _free(fp, hb, obstacles + placed):
                half = depth // 2
                a, b = ((x + half, y + h // 2), (x + w - half, y + h // 2)) if horizontal else \
                    ((x + w // 2, y + half), (x + w // 2, y + h - half))
                layout.blocks.append(WallSpec(a, b, depth, material, "block"))
                placed.append(fp)
                break
    return placed
