"""Walls from a hand-made layout: roles, materials, doorway gaps and frames, windows, the envelope."""

from shapely.geometry import LineString
from shapely.ops import unary_union

from ffs_bullet.worldgen.layout import Box, Door, Layout, Space, Style, envelope_of, shared_side, walls

STYLE = Style(shell="concrete", shell_t=30, inner="drywall", inner_t=12, partition_t=10, frame="wood", leaf="metal")


def two_rooms(glass=False, envelope=None) -> Layout:
    """A 10 m x 2 m corridor with two rooms north of it (x 0-4 and 4-10, y 2-6), a 0.9 m door
    from the corridor into the first room at x = 2 and a 0.8 m door between the rooms at y = 4."""
    lay = Layout(STYLE)
    c = lay.add(Space("corridor", Box(0, 0, 1000, 200)))
    r1 = lay.add(Space("room", Box(0, 200, 400, 600)))
    r2 = lay.add(Space("room", Box(400, 200, 1000, 600), glass_front=glass))
    lay.doors += [Door(c, r1, 200, 90), Door(r1, r2, 400, 80)]
    lay.envelope = envelope if envelope is not None else envelope_of([Box(0, 0, 1000, 600)])
    return lay


def pieces(specs, axis, coord):
    """(lo, hi, material, thickness, role) of the walls on one line, sorted."""
    out = []
    for w in specs:
        (x0, y0), (x1, y1) = w.start, w.end
        if axis == "h" and y0 == y1 == coord:
            out.append((x0, x1, w.material, w.thickness, w.role))
        if axis == "v" and x0 == x1 == coord:
            out.append((y0, y1, w.material, w.thickness, w.role))
    return sorted(out)


def test_walls_of_two_rooms_by_hand():
    specs = walls(two_rooms())
    assert len(specs) == 12
    assert pieces(specs, "h", 0) == [(0, 1000, "concrete", 30, "exterior")]
    # door: clear 155-245, on the centre line 150-250 (half the 10 cm wall each side), frames 10 cm
    assert pieces(specs, "h", 200) == [(0, 140, "drywall", 10, "partition"), (140, 150, "wood", 10, "frame"),
                                       (250, 260, "wood", 10, "frame"), (260, 1000, "drywall", 10, "partition")]
    assert pieces(specs, "h", 600) == [(0, 1000, "concrete", 30, "exterior")]
    assert pieces(specs, "v", 0) == [(0, 600, "concrete", 30, "exterior")]
    assert pieces(specs, "v", 400) == [(200, 345, "drywall", 10, "partition"), (345, 355, "wood", 10, "frame"),
                                       (445, 455, "wood", 10, "frame"), (455, 600, "drywall", 10, "partition")]
    assert pieces(specs, "v", 1000) == [(0, 600, "concrete", 30, "exterior")]


def test_doorway_clear_width_is_the_gap_between_wall_faces():
    specs = walls(two_rooms())
    solid = unary_union([LineString([w.start, w.end]).buffer(w.thickness / 2, cap_style="square") for w in specs])
    gap = LineString([(100, 200), (300, 200)]).difference(solid)
    assert abs(gap.length - 90) < 1e-6
    gap = LineString([(400, 300), (400, 500)]).difference(solid)
    assert abs(gap.length - 80) < 1e-6


def test_glass_front_windows_and_open_corridors():
    lay = two_rooms(glass=True)
    lay.windows.append((1, "N", 100, 300))  # room 1's outer wall: glass there
    lay.windows.append((1, "E", 250, 550))  # a partition: windows only go into exterior walls
    specs = walls(lay)
    assert pieces(specs, "h", 600) == [(0, 100, "concrete", 30, "exterior"), (100, 300, "glass", 30, "exterior"),
                                       (300, 1000, "concrete", 30, "exterior")]
    assert (400, 1000, "glass", 10, "partition") in pieces(specs, "h", 200)  # the glass-fronted room
    assert all(p[2] != "glass" for p in pieces(specs, "v", 400))  # between two rooms: drywall
    # two corridors that touch are open: no wall between them
    lay = Layout(STYLE, envelope=envelope_of([Box(0, 0, 1200, 200)]))
    lay.add(Space("corridor", Box(0, 0, 1000, 200)))
    lay.add(Space("junction", Box(1000, 0, 1200, 200)))
    assert pieces(walls(lay), "v", 1000) == []


def test_envelope_decides_exterior_or_inner_and_leaves_close_a_side():
    big = envelope_of([Box(-500, -500, 1500, 1100)])
    specs = walls(two_rooms(envelope=big))
    assert pieces(specs, "h", 0) == [(0, 1000, "drywall", 12, "inner")]
    lay = two_rooms()
    lay.leaves[0, "W"] = "metal"
    assert pieces(walls(lay), "v", 0) == [(0, 200, "metal", 5, "leaf"), (200, 600, "concrete", 30, "exterior")]


def test_shared_side():
    assert shared_side(Box(0, 0, 10, 5), Box(2, 5, 8, 9)) == ("h", 5, 2, 8)
    assert shared_side(Box(0, 0, 10, 5), Box(10, -3, 12, 2)) == ("v", 10, 0, 2)
    assert shared_side(Box(0, 0, 10, 5), Box(10, 5, 12, 9)) is None  # a corner only
    assert shared_side(Box(0, 0, 10, 5), Box(11, 0, 12, 5)) is None
