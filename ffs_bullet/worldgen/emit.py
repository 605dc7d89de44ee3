"""World YAML text in the shipped format, written by hand so that it is the same byte for byte.

Walls are grouped by role under a comment each; numbers are metres with at most two decimals.
"""

from __future__ import annotations

import textwrap

from .layout import WallSpec
from .sources import PlacedSource

#: Order and headings of the wall groups in the file.
ROLE_HEADINGS = (
    ("exterior", "Exterior walls (building shell; windows are glass)"),
    ("inner", "Walls toward offices the plan does not model"),
    ("partition", "Partitions between spaces"),
    ("frame", "Door frames, either side of each doorway"),
    ("leaf", "Closed doors"),
    ("block", "Pillars and furniture"),
)


def counted(n: int, singular: str, plural: str | None = None) -> str:
    """``"1 room"``, ``"3 rooms"``."""
    return f"{n} {singular if n == 1 else plural or singular + 's'}"


def metres(cm: float) -> str:
    """A length in cm as metres with at most two decimals (``1250 -> "12.5"``)."""
    text = f"{cm / 100:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _point(p) -> str:
    return f"[{metres(p[0])}, {metres(p[1])}]"


def _wall(w: WallSpec) -> str:
    return (f"  - {{from: {_point(w.start)}, to: {_point(w.end)}, thickness: {metres(w.thickness)}, "
            f"material: {w.material}}}")


def world_yaml(name: str, header: list[str], description: str, walls: list[WallSpec],
               sources: list[PlacedSource], min_start_distance_m: float = 2.0) -> str:
    """The world file: comment header, name, description, walls by role, sources, start rule."""
    lines = [f"# {h}" for h in header]
    lines += [f"name: {name}", "description: >"]
    lines += ["  " + line for line in textwrap.wrap(description, 96)]
    lines.append("walls:")
    for role, heading in ROLE_HEADINGS:
        mine = [w for w in walls if w.role == role]
        if mine:
            lines.append(f"  # {heading}.")
            lines.extend(_wall(w) for w in mine)
    lines.append("sources:")
    for s in sources:
        x, y = (round(v * 100) for v in s.position)
        lines.append(f"  - {{name: {s.name}, position: {_point((x, y))}}}  # {s.space}, seen from "
                     f"{100 * s.visible_share:.0f} % of the free space")
    lines += ["start:", f"  min_distance: {min_start_distance_m:g}"]
    return "\n".join(lines) + "\n"
