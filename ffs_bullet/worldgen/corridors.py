"""Corridor networks from centre-line graphs, and things attached along a corridor's sides.

A network is a set of axis-aligned centre-line edges between integer vertices (cm). A vertex
where two or more edges meet gets a square junction space as wide as the corridor; each edge
becomes a leg space between the junctions (or up to the vertex at a dead end). Legs on the
boundary of the network's bounding box have an *outer* side, facing out of the building.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .draws import chance, cm
from .layout import FRAME_CM, Box, Door, Layout, Space, shared_side

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E"}


@dataclass(frozen=True)
class Leg:
    """A corridor leg: its space index, ``axis`` of travel ("h" or "v"), the outer side (or
    None) and the sides of its dead ends (a side of the leg's box at a vertex of degree 1)."""

    space: int
    axis: str
    outer: str | None
    ends: tuple[str, ...]

    def sides(self) -> tuple[str, str]:
        """The two long sides."""
        return ("S", "N") if self.axis == "h" else ("W", "E")


def transform(rng: np.random.Generator, vertices: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """The vertices turned by a random multiple of 90 degrees, maybe mirrored, moved to x, y >= 0."""
    k, mirror = int(rng.integers(4)), bool(rng.integers(2))
    out = []
    for x, y in vertices:
        if mirror:
            x = -x
        for _ in range(k):
            x, y = -y, x
        out.append((x, y))
    mx, my = min(x for x, _ in out), min(y for _, y in out)
    return [(x - mx, y - my) for x, y in out]


def network(layout: Layout, vertices: list[tuple[int, int]], edges: list[tuple[int, int]],
            width: int) -> tuple[list[Leg], list[int]]:
    """Add the junctions and legs of a centre-line graph (corridor ``width`` cm, even) to
    ``layout``; returns the legs and the junction space indices."""
    half = width // 2
    degree = [0] * len(vertices)
    for a, b in edges:
        degree[a] += 1
        degree[b] += 1
    junctions = []
    for v, (x, y) in enumerate(vertices):
        if degree[v] >= 2:
            junctions.append(layout.add(Space("junction", Box(x - half, y - half, x + half, y + half))))
    xs, ys = [x for x, _ in vertices], [y for _, y in vertices]
    legs = []
    for a, b in edges:
        (xa, ya), (xb, yb) = vertices[a], vertices[b]
        if ya == yb:
            (lo, dlo), (hi, dhi) = sorted(((xa, degree[a]), (xb, degree[b])))
            box = Box(lo + (half if dlo >= 2 else 0), ya - half, hi - (half if dhi >= 2 else 0), ya + half)
            ends = tuple(s for s, d in (("W", dlo), ("E", dhi)) if d == 1)
            outer = "S" if ya == min(ys) and min(ys) != max(ys) else "N" if ya == max(ys) and min(ys) != max(ys) \
                else None
            legs.append(Leg(layout.add(Space("corridor", box)), "h", outer, ends))
        else:
            (lo, dlo), (hi, dhi) = sorted(((ya, degree[a]), (yb, degree[b])))
            box = Box(xa - half, lo + (half if dlo >= 2 else 0), xa + half, hi - (half if dhi >= 2 else 0))
            ends = tuple(s for s, d in (("S", dlo), ("N", dhi)) if d == 1)
            outer = "W" if xa == min(xs) and min(xs) != max(xs) else "E" if xa == max(xs) and min(xs) != max(xs) \
                else None
            legs.append(Leg(layout.add(Space("corridor", box)), "v", outer, ends))
    return legs, junctions


def span(b: Box, side: str) -> tuple[int, int]:
    """The extent of a box along one of its sides (cm)."""
    return (b.x0, b.x1) if side in ("S", "N") else (b.y0, b.y1)


def attached(b: Box, side: str, lo: int, hi: int, depth: int) -> Box:
    """A box outside ``side`` of ``b`` over ``[lo, hi]`` along it, ``depth`` cm deep."""
    return {"N": lambda: Box(lo, b.y1, hi, b.y1 + depth), "S": lambda: Box(lo, b.y0 - depth, hi, b.y0),
            "E": lambda: Box(b.x1, lo, b.x1 + depth, hi), "W": lambda: Box(b.x0 - depth, lo, b.x0, hi)}[side]()


def grown_sides(b: Box, sides, d: int) -> Box:
    """``b`` grown by ``d`` cm on the given sides."""
    return Box(b.x0 - d * ("W" in sides), b.y0 - d * ("S" in sides), b.x1 + d * ("E" in sides),
               b.y1 + d * ("N" in sides))


def add_recesses(rng: np.random.Generator, layout: Layout, leg: int, side: str, width: int, leaf: str) -> int:
    """Door recesses (``width`` cm clear doors set 25-40 cm back) along one side of a corridor,
    2.5-6 m apart; each recess's back is a closed door of ``leaf``. Returns how many."""
    b = layout.spaces[leg].box
    lo, hi = span(b, side)
    count = 0
    pos = lo + cm(rng, 1.0, 4.0)
    while pos + width + 100 <= hi:
        if rng.random() < 0.7:
            recess = attached(b, side, pos, pos + width, cm(rng, 0.25, 0.4))
            if layout.fits(recess, 60, allowed=(leg,)):
                i = layout.add(Space("recess", recess))
                layout.leaves[i, side] = leaf
                count += 1
        pos += width + cm(rng, 2.5, 6.0)
    return count


def add_windows(rng: np.random.Generator, layout: Layout, space: int, side: str) -> None:
    """Windows 1.2-2.4 m wide, 1.5-4 m apart, along the exterior parts of one side of a space."""
    lo, hi = span(layout.spaces[space].box, side)
    pos = lo + cm(rng, 0.5, 3.0)
    while True:
        w = cm(rng, 1.2, 2.4)
        if pos + w > hi - 50:
            return
        layout.windows.append((space, side, pos, pos + w))
        pos += w + cm(rng, 1.5, 4.0)


def fill_rooms(rng: np.random.Generator, layout: Layout, loaded: list, target: int,
               meetings: set) -> list[tuple[int, int]]:
    """Rooms 3-8 m wide along the ``loaded`` sides ((space, side, depth cm), ...), a room per
    side in turn, until ``target`` rooms or no side has room; the rooms placed ``meetings``-th
    (0-based) are meeting rooms (6-8 m wide, at least 5 m deep) when they fit. Returns (room,
    space it opens to) index pairs."""
    cursors = []
    for leg, side, depth in loaded:
        lo, hi = span(layout.spaces[leg].box, side)
        cursors.append([lo + cm(rng, 0.0, 2.5), hi, leg, side, depth])
    rooms: list[tuple[int, int]] = []
    while len(rooms) < target and cursors:
        for c in list(cursors):
            pos, hi, leg, side, depth = c
            meeting = len(rooms) in meetings
            w = cm(rng, 6, 8) if meeting else cm(rng, 3, 5.5) if chance(rng, 0.8) else cm(rng, 5.5, 8)
            rest = hi - pos
            w = rest if rest - w < 300 and rest <= 800 else min(w, rest)  # no sliver left over
            if w < 300 or len(rooms) >= target:
                cursors.remove(c)
                continue
            box = attached(layout.spaces[leg].box, side, pos, pos + w, depth if not meeting else max(depth, 500))
            if layout.fits(box, 0):
                role = "meeting" if meeting and w >= 600 else "room"
                rooms.append((layout.add(Space(role, box, glass_front=role == "meeting" and chance(rng, 0.6))), leg))
                c[0] = pos + w
            else:
                c[0] = pos + 50
    return rooms


def add_doors(rng: np.random.Generator, layout: Layout, a: int, b: int, count: int, width_m) -> int:
    """``count`` doorways in the wall between spaces ``a`` and ``b``, at random offsets (in equal
    shares of the wall when more than one); returns how many were placed."""
    _, _, lo, hi = shared_side(layout.spaces[a].box, layout.spaces[b].box)
    placed = 0
    for k in range(count):
        w = cm(rng, *width_m)
        margin = w // 2 + layout.style.partition_t + FRAME_CM + 15
        a_lo, a_hi = lo + (hi - lo) * k // count + margin, lo + (hi - lo) * (k + 1) // count - margin
        if a_hi < a_lo:
            continue
        layout.doors.append(Door(a, b, 5 * int(rng.integers(-(-a_lo // 5), a_hi // 5 + 1)), w))
        placed += 1
    return placed
