"""World files: YAML floor plans into a frozen, validated :class:`FloorPlan` (shapely geometry).

Geometry conventions (all lengths in metres, angles in radians):

* A wall is a segment with a thickness; its footprint is the segment buffered by half the
  thickness with square caps, so walls that meet at a corner close it.
* The navigable *free space* is the part of the plane that the walls enclose (not connected to
  the outside of the plan) and that contains a source: rooms that no source is in, and the
  outside, are not free space.
* :meth:`FloorPlan.reachable` erodes the free space by a clearance (the robot's radius plus a
  margin) and keeps what the robot centre can reach from a source (from a named source only, when
  it is given); :meth:`FloorPlan.start_region` is where a source's starts are drawn: its reachable
  part at least the start rule's ``min_distance`` from it.
* World and source names become file names: letters, digits, ``-``, ``_`` and ``.`` only
  (:data:`NAME_PATTERN`), and neither ``.`` nor ``..``.

World names resolve to ``worlds/<name>.yaml`` (the registry of worlds); a path is read as is.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPolygon, Point, Polygon, box
from shapely.ops import unary_union

from . import WORLDS_DIR
from .config import Reader, check_point, did_you_mean, load_yaml
from .errors import InputError

MATERIALS = ("concrete", "brick", "drywall", "glass", "wood", "metal")
DEFAULT_THICKNESS_M = 0.12
DEFAULT_MATERIAL = "drywall"
DEFAULT_SOURCE_HEIGHT_M = 1.0
DEFAULT_MIN_START_DISTANCE_M = 2.0
#: Clearance used to check fixed starts: the shipped robot's radius (0.177 m) plus a margin.
DEFAULT_CLEARANCE_M = 0.22
MIN_WALL_LENGTH_M = 0.01
#: A search succeeds when the robot is closer than this to the source (m): 2 ft, paper 4.2.
SUCCESS_RADIUS_M = 0.6096
MAX_EXTENT_M = 5000.0
MIN_START_AREA_M2 = 1e-6  # a start region smaller than this (m2) has no room for starts
WORLDS_KEPT = 16  # world files a process keeps loaded (the most recently used)
#: What a world or source name may be made of (names become parts of file names).
NAME_PATTERN = re.compile(r"[A-Za-z0-9_.-]+")


@dataclass(frozen=True)
class Wall:
    """A straight wall from ``start`` to ``end`` (m) with a thickness (m) and a material name."""

    start: tuple[float, float]
    end: tuple[float, float]
    thickness: float = DEFAULT_THICKNESS_M
    material: str = DEFAULT_MATERIAL

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    @property
    def midpoint(self) -> tuple[float, float]:
        return ((self.start[0] + self.end[0]) / 2, (self.start[1] + self.end[1]) / 2)

    @property
    def angle(self) -> float:
        """Direction of the wall from start to end (rad)."""
        return math.atan2(self.end[1] - self.start[1], self.end[0] - self.start[0])

    def footprint(self) -> Polygon:
        return LineString([self.start, self.end]).buffer(self.thickness / 2, cap_style="square",
                                                         join_style="mitre")


@dataclass(frozen=True)
class Source:
    """A radio transmitter at ``position`` (m), ``height`` above the floor (m), ``power_dbm`` (dBm)."""

    name: str
    position: tuple[float, float]
    height: float = DEFAULT_SOURCE_HEIGHT_M
    power_dbm: float = 0.0


@dataclass(frozen=True)
class StartRule:
    """How trial starts are chosen: sampled at least ``min_distance`` (m) from the source, or fixed."""

    min_distance: float = DEFAULT_MIN_START_DISTANCE_M
    positions: tuple[tuple[float, float], ...] = ()
    clearance: float = DEFAULT_CLEARANCE_M


@dataclass(frozen=True)
class FloorPlan:
    """A validated world: walls, sources, start rule and the derived free space (shapely)."""

    name: str
    walls: tuple[Wall, ...]
    sources: tuple[Source, ...]
    start: StartRule = StartRule()
    description: str = ""
    path: str = ""
    wall_area: Polygon | MultiPolygon = field(default=None, compare=False, repr=False)
    free_space: Polygon | MultiPolygon = field(default=None, compare=False, repr=False)
    _parts: dict = field(default_factory=dict, init=False, compare=False, repr=False)  # eroded parts, by clearance
    _regions: dict = field(default_factory=dict, init=False, compare=False, repr=False)  # by (clearance, source)

    @property
    def source_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sources)

    def source(self, name: str) -> Source:
        """The source called ``name``; an :class:`InputError` with a hint if there is none."""
        for s in self.sources:
            if s.name == name:
                return s
        raise InputError(f"unknown source '{name}'{did_you_mean(name, self.source_names)}; this world has "
                         f"{', '.join(self.source_names)}", source=self.path or self.name, key="source")

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min_x, min_y, max_x, max_y) of the walls' footprints (m)."""
        return tuple(self.wall_area.bounds)

    @cached_property
    def fingerprint(self) -> str:
        """A hash of what determines trials in this world (walls, sources, start rule), not of its
        file's path, name, description or layout: the same plan read from anywhere hashes alike."""
        walls = [dataclasses.astuple(w) for w in self.walls]
        sources = [dataclasses.astuple(s) for s in self.sources]
        content = json.dumps([walls, sources, dataclasses.astuple(self.start)])
        return hashlib.sha256(content.encode()).hexdigest()[:16]

    @cached_property
    def wall_segments(self) -> np.ndarray:
        """Wall centre lines as an ``(n, 4)`` array of ``x0, y0, x1, y1`` (m)."""
        return np.array([[*w.start, *w.end] for w in self.walls], dtype=float)

    def reachable(self, clearance: float | None = None, source: str | None = None) -> Polygon | MultiPolygon:
        """Where the robot centre can be: free space eroded by ``clearance`` (m), the parts that
        hold a source or come within the success radius of one (of ``source`` only, when named)."""
        clearance = round(float(self.start.clearance if clearance is None else clearance), 6)
        key = (clearance, source)
        if key not in self._regions:
            if clearance not in self._parts:
                eroded = self.free_space.buffer(-clearance, join_style="round", quad_segs=4)
                self._parts[clearance] = [g for g in getattr(eroded, "geoms", [eroded]) if not g.is_empty]
            targets = self.sources if source is None else (self.source(source),)
            near = [Point(s.position).buffer(SUCCESS_RADIUS_M) for s in targets]
            keep = [g for g in self._parts[clearance] if any(g.intersects(n) for n in near)]
            self._regions[key] = unary_union(keep) if keep else Polygon()
        return self._regions[key]

    def is_reachable(self, xy: tuple[float, float], clearance: float | None = None, source: str | None = None) -> bool:
        return bool(self.reachable(clearance, source).covers(Point(xy)))

    def start_region(self, source: str, min_distance: float | None = None,
                     clearance: float | None = None) -> Polygon | MultiPolygon:
        """Where starts for ``source`` are drawn: its reachable part (:meth:`reachable`) at least
        ``min_distance`` (m, default the start rule's) from it."""
        min_distance = self.start.min_distance if min_distance is None else min_distance
        disk = Point(self.source(source).position).buffer(min_distance, quad_segs=32)
        return self.reachable(clearance, source).difference(disk)


def resolve_world(name_or_path: str | Path) -> Path:
    """A world name (``steinman6``) or a path to a YAML file -> the file's path."""
    text = str(name_or_path)
    path = Path(text)
    if path.suffix in (".yaml", ".yml") or path.exists() or "/" in text:
        return path
    candidate = WORLDS_DIR / f"{text}.yaml"
    if candidate.exists():
        return candidate
    names = world_names()
    raise InputError(f"unknown world '{text}'{did_you_mean(text, names)}; shipped worlds: {', '.join(names)}",
                     key="--world")


def world_names() -> list[str]:
    """Names of the shipped worlds (files in ``worlds/``)."""
    return sorted(p.stem for p in WORLDS_DIR.glob("*.yaml"))


def load_world(name_or_path: str | Path) -> FloorPlan:
    """Load and validate a world by name or path; bad input raises a one-line :class:`InputError`.
    A file is read once per process for each (path, size, modification time): plans are
    immutable, so every trial of a batch worker shares the one it loaded first."""
    path = resolve_world(name_or_path)
    try:
        st = path.stat()
    except OSError:  # let the reader name the problem
        return parse_world(load_yaml(path), str(path))
    return _load(str(path), st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=WORLDS_KEPT)
def _load(path: str, size: int, mtime_ns: int) -> FloorPlan:
    return parse_world(load_yaml(path), path)


def parse_world(data, source: str = "<world>") -> FloorPlan:
    """Validate a parsed YAML document (a mapping) into a :class:`FloorPlan`."""
    doc = Reader(data, source)
    doc.reject_unknown(("name", "description", "walls", "sources", "start"))
    name = check_name(doc.string("name"), source, "name")
    description = doc.raw("description", "")
    if not isinstance(description, str):
        doc.fail("expected a string", "description")
    walls = _parse_walls(doc)
    sources = _parse_sources(doc)
    start = _parse_start(doc)
    wall_area = unary_union([w.footprint() for w in walls])
    free_space = _free_space(wall_area, walls, sources, source)
    plan = FloorPlan(name=name, walls=walls, sources=sources, start=start, description=description,
                     path=source, wall_area=wall_area, free_space=free_space)
    _check_starts(plan, source)
    return plan


def check_name(name: str, source: str, key: str) -> str:
    """``name`` if it can be part of a file name (:data:`NAME_PATTERN`, not ``.`` or ``..``), else
    an :class:`InputError` naming ``source`` and ``key``."""
    if not NAME_PATTERN.fullmatch(name) or name in (".", ".."):
        raise InputError(f"expected a name of letters, digits, '-', '_' and '.' (not '.' or '..'), got {name!r}",
                         source=source, key=key)
    return name


def _parse_walls(doc: Reader) -> tuple[Wall, ...]:
    entries = doc.sequence("walls", min_len=1)
    walls: list[Wall] = []
    for i, entry in enumerate(entries):
        r = Reader(entry, doc.source, f"walls[{i}]")
        if "polyline" in r.data:
            r.reject_unknown(("polyline", "closed", "thickness", "material"))
            points = r.sequence("polyline", min_len=2)
            pts = [check_point(p, doc.source, f"{r.key}.polyline[{j}]") for j, p in enumerate(points)]
            if r.boolean("closed", False):
                if len(pts) < 3:
                    r.fail("a closed polyline needs at least 3 points", f"{r.key}.polyline")
                pts.append(pts[0])
            pairs = [(pts[j], pts[j + 1], f"{r.key}.polyline[{j}]") for j in range(len(pts) - 1)]
        else:
            r.reject_unknown(("from", "to", "thickness", "material"))
            pairs = [(r.point("from"), r.point("to"), r.key)]
        thickness = r.number("thickness", DEFAULT_THICKNESS_M, low=0.0, low_open=True, high=2.0)
        material = r.string("material", DEFAULT_MATERIAL, choices=MATERIALS)
        for a, b, key in pairs:
            for p in (a, b):
                if max(abs(p[0]), abs(p[1])) > MAX_EXTENT_M:
                    r.fail(f"expected coordinates within ±{MAX_EXTENT_M:g} m, got {list(p)}", key)
            if math.dist(a, b) < MIN_WALL_LENGTH_M:
                r.fail(f"zero-length wall: expected distinct end points at least {MIN_WALL_LENGTH_M} m apart, "
                       f"got {list(a)} to {list(b)}", key)
            walls.append(Wall(start=a, end=b, thickness=thickness, material=material))
    return tuple(walls)


def _parse_sources(doc: Reader) -> tuple[Source, ...]:
    entries = doc.sequence("sources", min_len=1)
    sources: list[Source] = []
    for i, entry in enumerate(entries):
        r = Reader(entry, doc.source, f"sources[{i}]")
        r.reject_unknown(("name", "position", "height", "power_dbm"))
        raw_name = r.raw("name")
        name = str(raw_name) if isinstance(raw_name, (int, float)) and not isinstance(raw_name, bool) \
            else r.string("name")
        check_name(name, doc.source, f"{r.key}.name")
        if any(s.name == name for s in sources):
            r.fail(f"duplicate source name '{name}': expected names to be unique", f"{r.key}.name")
        sources.append(Source(name=name, position=r.point("position"),
                              height=r.number("height", DEFAULT_SOURCE_HEIGHT_M, low=0.0, high=20.0),
                              power_dbm=r.number("power_dbm", 0.0, low=-60.0, high=40.0)))
    return tuple(sources)


def _parse_start(doc: Reader) -> StartRule:
    if not doc.has("start"):
        return StartRule()
    r = doc.sub("start")
    r.reject_unknown(("min_distance", "positions", "clearance"))
    positions = r.sequence("positions", [])
    pts = tuple(check_point(p, doc.source, f"start.positions[{j}]") for j, p in enumerate(positions))
    return StartRule(min_distance=r.number("min_distance", DEFAULT_MIN_START_DISTANCE_M, low=0.0, high=1000.0),
                     positions=pts,
                     clearance=r.number("clearance", DEFAULT_CLEARANCE_M, low=0.0, high=2.0))


def _free_space(wall_area, walls, sources, source: str):
    minx, miny, maxx, maxy = wall_area.bounds
    frame = box(minx - 1.0, miny - 1.0, maxx + 1.0, maxy + 1.0)
    open_area = frame.difference(wall_area)
    parts = [g for g in getattr(open_area, "geoms", [open_area]) if g.area > 0]
    outside = frame.exterior
    enclosed = [g for g in parts if not g.intersects(outside)]
    if not enclosed:
        raise InputError("no enclosed free space: expected walls that close at least one area", source=source,
                         key="walls")
    keep = []
    for i, s in enumerate(sources):
        p = Point(s.position)
        if wall_area.covers(p):
            raise InputError(f"source '{s.name}' at {list(s.position)} is inside a wall: expected a point in the "
                             "free space", source=source, key=f"sources[{i}].position")
        holder = next((g for g in enclosed if g.covers(p)), None)
        if holder is None:
            raise InputError(f"source '{s.name}' at {list(s.position)} is outside the free space: expected a point "
                             "the walls enclose", source=source, key=f"sources[{i}].position")
        if not any(holder.equals(k) for k in keep):
            keep.append(holder)
    return unary_union(keep)


def _check_starts(plan: FloorPlan, source: str) -> None:
    """Every start can reach its source: each fixed start (used for every source in turn) every
    source; without fixed starts, every source has a start region (sampled starts)."""
    for j, xy in enumerate(plan.start.positions):
        key = f"start.positions[{j}]"
        p = Point(xy)
        if plan.wall_area.covers(p):
            raise InputError(f"start {list(xy)} is inside a wall: expected a point in the free space",
                             source=source, key=key)
        if not plan.free_space.covers(p):
            raise InputError(f"start {list(xy)} is outside the free space: expected a point the walls enclose "
                             "and a source is in", source=source, key=key)
        if not plan.is_reachable(xy):
            raise InputError(f"start {list(xy)} is unreachable: expected at least {plan.start.clearance:g} m "
                             "clearance from walls and a path to a source", source=source, key=key)
        for s in plan.sources:
            if not plan.is_reachable(xy, source=s.name):
                raise InputError(f"start {list(xy)} cannot reach source '{s.name}': fixed starts are used for every "
                                 f"source, expected a path to each with at least {plan.start.clearance:g} m "
                                 "clearance from walls", source=source, key=key)
    if plan.start.positions:
        return
    for i, s in enumerate(start_summary(plan)):
        if not s["reachable"]:
            raise InputError(f"source '{s['name']}' has no reachable free space at least {plan.start.min_distance:g} m "
                             f"from it: expected room for sampled starts (with {plan.start.clearance:g} m clearance "
                             "from walls) that can reach it", source=source, key=f"sources[{i}].position")


def start_summary(plan: FloorPlan) -> list[dict]:
    """Per source: ``name``, ``position``, whether the start rule's starts can reach it
    (``reachable``) and, for sampled starts, the area they are drawn from (``start_area_m2``) and
    their nearest and farthest distances from it (``start_distance_m``: [min, max], m)."""
    rows = []
    for s in plan.sources:
        row = {"name": s.name, "position": list(s.position)}
        if plan.start.positions:
            row.update(reachable=all(plan.is_reachable(xy, source=s.name) for xy in plan.start.positions),
                       start_area_m2=None, start_distance_m=None)
        else:
            region = plan.start_region(s.name)
            far = region.area >= MIN_START_AREA_M2
            corners = shapely.get_coordinates(region)
            row.update(reachable=bool(far), start_area_m2=float(region.area), start_distance_m=[
                float(region.distance(Point(s.position))), float(np.hypot(*(corners - s.position).T).max())]
                if far else None)
        rows.append(row)
    return rows


def sample_starts(plan: FloorPlan, source: Source, count: int, rng: np.random.Generator,
                  min_distance: float | None = None, clearance: float | None = None) -> np.ndarray:
    """``count`` start points (m) drawn uniformly from ``source``'s start region
    (:meth:`FloorPlan.start_region`: the free space from which it can be reached, at least
    ``min_distance`` m, default the world's start rule, from it); an ``(count, 2)`` array."""
    min_distance = plan.start.min_distance if min_distance is None else min_distance
    far = plan.start_region(source.name, min_distance, clearance)
    if far.is_empty or far.area < MIN_START_AREA_M2:
        raise InputError(f"no reachable free space at least {min_distance:g} m from source '{source.name}'",
                         source=plan.path or plan.name, key="start.min_distance")
    minx, miny, maxx, maxy = far.bounds
    shapely.prepare(far)
    out = np.empty((0, 2))
    for _ in range(10_000):
        need = count - len(out)
        if need <= 0:
            break
        batch = max(64, int(need * 4 * (maxx - minx) * (maxy - miny) / far.area))
        xy = np.column_stack([rng.uniform(minx, maxx, batch), rng.uniform(miny, maxy, batch)])
        out = np.vstack([out, xy[shapely.contains_xy(far, xy[:, 0], xy[:, 1])]])
    return out[:count]
