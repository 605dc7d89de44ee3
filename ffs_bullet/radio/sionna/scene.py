"""A floor plan as the sheets of a Sionna scene, in plain numpy (no Sionna needed to build it).

Each wall is one vertical sheet on its centre line, floor to ceiling, carrying an ITU radio material
of the wall's own thickness: Sionna treats every surface a ray meets as a whole slab, so a wall
drawn as a box would be crossed twice and spend two of a ray's interactions. Walls of one material
and thickness share a mesh. The floor (z = 0) and the ceiling (z = ``ceiling_m``) are horizontal
concrete slabs ``slab_m`` thick covering the plan's bounds and a margin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: World material -> ITU-R P.2040 material of Sionna's ``ITURadioMaterial`` (docs/radio.md).
ITU_MATERIALS = {
    "concrete": "concrete",
    "brick": "brick",
    "drywall": "plasterboard",
    "glass": "glass",
    "wood": "wood",
    "metal": "metal",
}
SLAB_MATERIAL = "concrete"
MARGIN_M = 1.0  # the floor and ceiling reach this far beyond the walls' bounds


@dataclass(frozen=True)
class Sheet:
    """One mesh of the scene: ``quads`` (n, 4, 3) corner points (m), counter-clockwise seen from
    their normal's side, of ITU material ``itu_type`` ``thickness`` m thick."""

    name: str
    itu_type: str
    thickness: float
    quads: np.ndarray

    @property
    def material_name(self) -> str:
        return f"{self.itu_type}-{self.thickness:g}m"

    def triangles(self) -> tuple[np.ndarray, np.ndarray]:
        """Vertices (4n, 3) and triangles (2n, 3) (vertex indices) of the quads."""
        n = len(self.quads)
        first = 4 * np.arange(n)[:, None]
        faces = np.concatenate([first + [0, 1, 2], first + [0, 2, 3]])
        return self.quads.reshape(-1, 3), faces


def scene_sheets(plan, ceiling_m: float, slab_m: float) -> list[Sheet]:
    """The sheets of ``plan``: its walls grouped by (material, thickness) in order of first
    appearance, then the floor and the ceiling (module docstring)."""
    groups: dict[tuple[str, float], list] = {}
    for wall in plan.walls:
        groups.setdefault((wall.material, float(wall.thickness)), []).append(wall)
    sheets = []
    for k, ((material, thickness), walls) in enumerate(groups.items()):
        quads = np.array([[[*w.start, 0.0], [*w.end, 0.0], [*w.end, ceiling_m], [*w.start, ceiling_m]]
                          for w in walls], dtype=float)
        sheets.append(Sheet(f"walls-{k}-{material}", ITU_MATERIALS[material], thickness, quads))
    minx, miny, maxx, maxy = plan.bounds
    x0, y0, x1, y1 = minx - MARGIN_M, miny - MARGIN_M, maxx + MARGIN_M, maxy + MARGIN_M
    for name, z in (("floor", 0.0), ("ceiling", float(ceiling_m))):
        quad = np.array([[[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]]], dtype=float)
        sheets.append(Sheet(name, SLAB_MATERIAL, float(slab_m), quad))
    return sheets
