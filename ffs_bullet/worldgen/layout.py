"""A floor plan as axis-aligned rectangles ("spaces") and the walls that bound them.

A generator lays out spaces (corridors, rooms, a hall, door recesses) and says how they join:
circulation spaces (corridors, junctions, halls, recesses) that touch are open to each other,
rooms join their neighbours only through doors. :func:`walls` turns the layout into wall
segments on the spaces' boundaries and gives each one its role and material:

* ``exterior``: a boundary with no space beyond it, outside the building ``envelope`` (shell
  material; windows in it are glass);
* ``inner``: no space beyond it, but inside the envelope (offices that the plan does not model);
* ``partition``: between two spaces that are not open to each other (drywall, some glass);
* ``frame``: the ``FRAME_CM`` of wall either side of a doorway (wood or metal);
* ``leaf``: a closed door spanning a whole side of a space (the end of a dead-end corridor, the
  back of a door recess);
* ``block``: pillars and furniture, given as walls by the generator.

Coordinates are integers in centimetres, so intervals compare exactly and the same layout always
gives the same walls. A wall lies on the boundary line (its centre line), so a space's clear size
is its box less half the thickness of each bounding wall; a doorway's gap on the centre line is
its clear width plus the wall's thickness (square caps extend each wall end by half of it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from shapely.geometry import Point, box as shapely_box
from shapely.ops import unary_union

#: Length (cm) of the frame each side of a doorway.
FRAME_CM = 10
#: Roles of spaces that are open to each other where they touch.
CIRCULATION = ("corridor", "junction", "hall", "recess")
ROOM_ROLES = ("room", "meeting")
SIDES = ("S", "N", "W", "E")


@dataclass(frozen=True)
class Box:
    """An axis-aligned rectangle ``[x0, x1] x [y0, y1]`` in integer centimetres."""

    x0: int
    y0: int
    x1: int
    y1: int

    def __post_init__(self):
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise ValueError(f"empty box {self}")

    @property
    def width(self) -> int:
        return self.x1 - self.x0

    @property
    def height(self) -> int:
        return self.y1 - self.y0

    @property
    def area_m2(self) -> float:
        return self.width * self.height / 1e4

    def grown(self, d: int) -> Box:
        return Box(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)

    def overlaps(self, other: Box, margin: int = 0) -> bool:
        """Whether the interiors come closer than ``margin`` cm (touching is not overlapping)."""
        return (self.x0 < other.x1 + margin and other.x0 < self.x1 + margin
                and self.y0 < other.y1 + margin and other.y0 < self.y1 + margin)

    def shapely(self):
        return shapely_box(self.x0, self.y0, self.x1, self.y1)


@dataclass(frozen=True)
class Space:
    """A rectangle of the plan with a role (corridor, junction, hall, recess, room, meeting)."""

    role: str
    box: Box
    glass_front: bool = False  # its partitions to circulation spaces are glass


@dataclass(frozen=True)
class Door:
    """A doorway of clear width ``width`` cm centred at ``centre`` cm (along the shared side) in
    the wall between spaces ``a`` and ``b``."""

    a: int
    b: int
    centre: int
    width: int


@dataclass(frozen=True)
class WallSpec:
    """A wall in centimetres: ``start``/``end`` points, ``thickness``, material and role."""

    start: tuple[int, int]
    end: tuple[int, int]
    thickness: int
    material: str
    role: str


@dataclass(frozen=True)
class Style:
    """A building's materials and wall thicknesses (cm)."""

    shell: str  # exterior walls: concrete or brick
    shell_t: int
    inner: str  # walls toward unmodelled offices
    inner_t: int
    partition_t: int  # drywall between spaces
    frame: str  # wood or metal door frames
    leaf: str  # closed doors
    leaf_t: int = 5


@dataclass
class Layout:
    """Spaces, doorways, closed doors (``leaves``: (space, side) -> material), windows ((space,
    side, lo, hi) cm along the side, painted over its exterior parts), blocks (pillars and
    furniture as walls) and the building envelope (shapely, cm)."""

    style: Style
    spaces: list[Space] = field(default_factory=list)
    doors: list[Door] = field(default_factory=list)
    leaves: dict = field(default_factory=dict)
    windows: list = field(default_factory=list)
    blocks: list[WallSpec] = field(default_factory=list)
    envelope: object = None

    def add(self, space: Space) -> int:
        self.spaces.append(space)
        return len(self.spaces) - 1

    def fits(self, candidate: Box, margin: int, allowed: tuple[int, ...] = ()) -> bool:
        """Whether ``candidate`` keeps ``margin`` cm from every space but those in ``allowed``,
        which it may touch but not overlap."""
        for i, s in enumerate(self.spaces):
            if i in allowed:
                if candidate.overlaps(s.box):
                    return False
            elif candidate.overlaps(s.box, margin):
                return False
        return True

    def is_open(self, i: int, j: int) -> bool:
        return self.spaces[i].role in CIRCULATION and self.spaces[j].role in CIRCULATION

    def count(self, *roles: str) -> int:
        return sum(1 for s in self.spaces if s.role in roles)


def shared_side(a: Box, b: Box) -> tuple[str, int, int, int] | None:
    """The side that boxes ``a`` and ``b`` share: (axis, coordinate, lo, hi) in cm, where axis
    ``"h"`` is a horizontal line ``y = coordinate`` over ``x in [lo, hi]`` and ``"v"`` a vertical
    one; None if they share no side of positive length."""
    for axis, (a0, a1, alo, ahi), (b0, b1, blo, bhi) in (
            ("h", (a.y0, a.y1, a.x0, a.x1), (b.y0, b.y1, b.x0, b.x1)),
            ("v", (a.x0, a.x1, a.y0, a.y1), (b.x0, b.x1, b.y0, b.y1))):
        lo, hi = max(alo, blo), min(ahi, bhi)
        if hi <= lo:
            continue
        if a1 == b0:
            return axis, a1, lo, hi
        if b1 == a0:
            return axis, a0, lo, hi
    return None


def side_line(b: Box, side: str) -> tuple[str, int, int, int]:
    """(axis, coordinate, lo, hi) of one side of a box."""
    return {"S": ("h", b.y0, b.x0, b.x1), "N": ("h", b.y1, b.x0, b.x1),
            "W": ("v", b.x0, b.y0, b.y1), "E": ("v", b.x1, b.y0, b.y1)}[side]


def walls(layout: Layout) -> list[WallSpec]:
    """The walls of a layout (see the module docstring), merged into maximal straight runs."""
    lines: dict[tuple[str, int], list] = {}
    for i, s in enumerate(layout.spaces):
        for side in SIDES:
            axis, coord, lo, hi = side_line(s.box, side)
            lines.setdefault((axis, coord), []).append((lo, hi, i, side))
    out: list[WallSpec] = []
    for (axis, coord) in sorted(lines):
        pieces = _base_pieces(layout, axis, coord, lines[axis, coord])
        pieces = _paint_windows(layout, axis, coord, pieces)
        pieces = _cut_doors(layout, axis, coord, pieces)
        out.extend(_emit(axis, coord, _merge(pieces)))
    out.extend(layout.blocks)
    return out


def _base_pieces(layout: Layout, axis: str, coord: int, sides: list) -> list[list]:
    """Elementary intervals of one line as [lo, hi, material, thickness, role, space, side]."""
    cuts = sorted({v for lo, hi, _, _ in sides for v in (lo, hi)})
    style = layout.style
    pieces = []
    for lo, hi in zip(cuts, cuts[1:]):
        here = [(i, side) for a, b, i, side in sides if a <= lo and hi <= b]
        if not here:
            continue
        if len(here) == 2:
            (i, _), (j, _) = here
            if layout.is_open(i, j):
                continue
            glass = any(layout.spaces[k].glass_front and layout.spaces[m].role in CIRCULATION
                        for k, m in ((i, j), (j, i)))
            pieces.append([lo, hi, "glass" if glass else "drywall", style.partition_t, "partition", None, None])
            continue
        (i, side), = here
        if (i, side) in layout.leaves:
            pieces.append([lo, hi, layout.leaves[i, side], style.leaf_t, "leaf", i, side])
        elif _outside(layout, axis, coord, (lo + hi) / 2, side):
            pieces.append([lo, hi, style.shell, style.shell_t, "exterior", i, side])
        else:
            pieces.append([lo, hi, style.inner, style.inner_t, "inner", i, side])
    return pieces


def _outside(layout: Layout, axis: str, coord: int, along: float, side: str) -> bool:
    """Whether the point just beyond ``side`` of a space at this place is outside the envelope."""
    step = {"S": -1, "W": -1, "N": 1, "E": 1}[side]
    p = Point(along, coord + step) if axis == "h" else Point(coord + step, along)
    return not layout.envelope.covers(p)


def _paint(pieces: list[list], lo: int, hi: int, change) -> list[list]:
    """Split pieces at ``lo``/``hi`` and apply ``change(piece) -> piece | None`` inside."""
    out = []
    for p in pieces:
        for a, b in ((p[0], min(p[1], lo)), (max(p[0], lo), min(p[1], hi)), (max(p[0], hi), p[1])):
            if b <= a:
                continue
            q = [a, b, *p[2:]]
            if lo <= a and b <= hi:
                q = change(q)
            if q is not None:
                out.append(q)
    return out


def _paint_windows(layout: Layout, axis: str, coord: int, pieces: list[list]) -> list[list]:
    for i, side, lo, hi in layout.windows:
        if side_line(layout.spaces[i].box, side)[:2] != (axis, coord):
            continue
        pieces = _paint(pieces, lo, hi, lambda q, i=i, side=side: [*q[:2], "glass", *q[3:5], i, side]
                        if q[4] == "exterior" and q[5] == i and q[6] == side else q)
    return pieces


def _cut_doors(layout: Layout, axis: str, coord: int, pieces: list[list]) -> list[list]:
    style = layout.style
    for d in layout.doors:
        line = shared_side(layout.spaces[d.a].box, layout.spaces[d.b].box)
        if line is None or line[:2] != (axis, coord):
            continue
        lo, hi = d.centre - d.width // 2, d.centre + (d.width - d.width // 2)
        half = -(-style.partition_t // 2)  # rounded up: the clear width is never short
        for a, b in ((lo - half - FRAME_CM, lo - half), (hi + half, hi + half + FRAME_CM)):
            pieces = _paint(pieces, a, b, lambda q: [*q[:2], style.frame, *q[3:4], "frame", *q[5:]])
        pieces = _paint(pieces, lo - half, hi + half, lambda q: None)
    return pieces


def _merge(pieces: list[list]) -> list[list]:
    """Join touching pieces of the same material and thickness into one run (the role of the
    first is kept)."""
    out: list[list] = []
    for p in sorted(pieces, key=lambda q: q[0]):
        if out and out[-1][1] == p[0] and out[-1][2:4] == p[2:4]:
            out[-1][1] = p[1]
        else:
            out.append(list(p))
    return out


def _emit(axis: str, coord: int, pieces: list[list]) -> list[WallSpec]:
    out = []
    for lo, hi, material, thickness, role, *_ in pieces:
        a, b = ((lo, coord), (hi, coord)) if axis == "h" else ((coord, lo), (coord, hi))
        out.append(WallSpec(a, b, thickness, material, role))
    return out


def envelope_of(boxes: list[Box]):
    """The union of boxes as a shapely geometry (cm)."""
    return unary_union([b.shapely() for b in boxes])


@dataclass
class Draft:
    """What a kind's generator returns: the layout, a one-line summary for the file's comment,
    a description, where the sources go (a tuple of :class:`~ffs_bullet.worldgen.sources.Slot`)
    and the counts the JSON reports."""

    layout: Layout
    summary: str
    description: str
    slots: tuple
    facts: dict = field(default_factory=dict)
