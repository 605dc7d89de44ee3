"""Survey files: measured (or model-written) RSS readings on a grid of cells, as CSV.

Format: a header ``x_m,y_m,source,rss_dbm`` (any column order), then one row per reading: the
cell position (m, world frame), the source's name in the world, and the reading (dBm). Rows
with the same position are readings of one cell (the paper: 343 cells, 10 readings each).
Validation names the file, the row (its line number) and the column of the first bad value.

Calibration of measured data: P0 at d0 = 1 m is fitted from the survey itself, the way one
calibrates a transmitter by measuring near it: the median over line-of-sight cells 0.5-3 m
from the source of (cell mean + 20 log10(d / d0)), i.e. the free-space law (paper eq. 1)
through the nearest cells. With fewer than three such cells, all line-of-sight cells are used,
then all cells.
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from ..config import did_you_mean
from ..observation import Calibration
from ..errors import InputError
from .images import Walls
from .model import measure
from .stats import SURVEY_CELL_M, grid_cells

COLUMNS = ("x_m", "y_m", "source", "rss_dbm")
RSS_RANGE_DBM = (-150.0, 30.0)
NEAR_M = (0.5, 3.0)  # distances (m) of the cells the calibration is fitted on
SURVEYS_KEPT = 8  # surveys a process keeps read (the most recently used)


@dataclass(frozen=True)
class SurveyCells:
    """One source's survey: cell positions ``xy`` (m, (n, 2)); readings (dBm) of cell i are
    ``readings[start[i]:start[i] + count[i]]``; ``mean_dbm`` their mean, taken as powers (mW)
    like every average of readings (:func:`ffs_bullet.observation.mean_dbm`)."""

    source: str
    xy: np.ndarray
    readings: np.ndarray
    start: np.ndarray
    count: np.ndarray
    mean_dbm: np.ndarray

    def cell_readings(self, i: int) -> np.ndarray:
        return self.readings[self.start[i]: self.start[i] + self.count[i]]


def write_survey(path: str | Path, rows) -> Path:
    """Write ``rows`` of (x m, y m, source, rss dBm) as a survey CSV."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(COLUMNS)
        for x, y, name, rss in rows:
            out.writerow([f"{x:.4f}", f"{y:.4f}", name, f"{rss:g}"])
    return path


def model_survey(plan, sources, cfg, seed: int = 0, spacing: float = SURVEY_CELL_M, engine: str = "image",
                 engine_cfg=None):
    """Rows (x m, y m, source, rss dBm) of a survey taken from a radio engine's field (the model
    by default; a traced map read at the cell each survey cell's centre is in): every cell of the
    ``spacing`` grid over the free space, ``cfg.readings_per_position`` readings per cell at
    ``cfg.rx_height_m``, measurement noise from a generator seeded by ``seed``."""
    from .engines import radio_field

    rng = np.random.default_rng(seed)
    cells = grid_cells(plan, spacing)
    for source in sources:
        power = radio_field(plan, source, cfg, engine, engine_cfg).power_dbm(cells)
        readings = measure(power, rng, cfg, cfg.readings_per_position)
        for (x, y), values in zip(cells, readings):
            for value in values:
                yield float(x), float(y), source.name, float(value)


def load_survey(path: str | Path, plan) -> dict[str, SurveyCells]:
    """Read and validate a survey for ``plan``: source name -> :class:`SurveyCells`. Read once
    per process for each (file, its size and modification time, plan), then shared."""
    path = Path(path)
    try:
        st = path.stat()
    except OSError:
        raise InputError("survey file not found", source=str(path)) from None
    return _read(str(path.resolve()), st.st_size, st.st_mtime_ns, plan)


def check_survey(path: str | Path, plan, sources) -> dict[str, SurveyCells]:
    """:func:`load_survey` that also requires readings of each source named in ``sources``."""
    cells = load_survey(path, plan)
    for name in sources:
        if name not in cells:
            raise InputError(f"no readings for source '{name}'; the survey has {', '.join(cells) or 'none'}",
                             source=str(path), key="source")
    return cells


@functools.lru_cache(maxsize=SURVEYS_KEPT)
def _read(path: str, size: int, mtime_ns: int, plan) -> dict[str, SurveyCells]:
    return _group(*_parse(Path(path), plan))


def _fail(path, line: int, column: str | None, message: str):
    where = f"row {line}" + (f", column {column}" if column else "")
    raise InputError(message, source=str(path), key=where)


def _parse(path: Path, plan):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read survey ({exc.__class__.__name__})", source=str(path)) from None
    reader = csv.reader(text.splitlines())
    header = next(reader, None)
    if header is None or not any(h.strip() for h in header):
        raise InputError(f"empty survey: expected a header {','.join(COLUMNS)}", source=str(path), key="row 1")
    names = [h.strip() for h in header]
    for name in names:
        if name not in COLUMNS:
            _fail(path, 1, name or "''", f"unknown column{did_you_mean(name, COLUMNS)}; expected {','.join(COLUMNS)}")
        if names.count(name) > 1:
            _fail(path, 1, name, "duplicate column")
    for name in COLUMNS:
        if name not in names:
            _fail(path, 1, None, f"missing column {name}{did_you_mean(name, names)}; expected {','.join(COLUMNS)}")
    col = {name: names.index(name) for name in COLUMNS}
    known = set(plan.source_names)
    rows, lines = [], []
    for fields in reader:
        line = reader.line_num
        if not any(f.strip() for f in fields):
            continue
        if len(fields) != len(names):
            _fail(path, line, None, f"expected {len(names)} fields ({','.join(names)}), got {len(fields)}")
        x = _number(path, line, "x_m", fields[col["x_m"]], "a position in metres")
        y = _number(path, line, "y_m", fields[col["y_m"]], "a position in metres")
        name = fields[col["source"]].strip()
        if not name:
            _fail(path, line, "source", "expected a source name, got nothing")
        if name not in known:
            _fail(path, line, "source", f"unknown source '{name}'{did_you_mean(name, known)}; world "
                                        f"'{plan.name}' has {', '.join(plan.source_names)}")
        value = _number(path, line, "rss_dbm", fields[col["rss_dbm"]], "a reading in dBm",
                        nan_hint="; drop readings that were not received")
        lo, hi = RSS_RANGE_DBM
        if not lo <= value <= hi:
            _fail(path, line, "rss_dbm", f"expected a reading in dBm within [{lo:g}, {hi:g}], got {value:g} "
                                         "(mW, or an RSSI index, are not dBm)")
        rows.append((x, y, name, value))
        lines.append(line)
    if not rows:
        raise InputError("no readings: expected at least one row after the header", source=str(path), key="row 2")
    x_col, y_col, source_col, rss_col = zip(*rows)
    xs, ys = np.array(x_col), np.array(y_col)
    outside = np.flatnonzero(~shapely.intersects_xy(plan.free_space, xs, ys))
    if len(outside):
        i = outside[0]
        minx, miny, maxx, maxy = plan.bounds
        _fail(path, lines[i], "x_m", f"cell ({xs[i]:g}, {ys[i]:g}) is outside the free space of world '{plan.name}' "
                                     f"(within x {minx:.1f}..{maxx:.1f}, y {miny:.1f}..{maxy:.1f} m): expected "
                                     "positions in metres inside the walls")
    return xs, ys, np.array(source_col), np.array(rss_col)


def _number(path, line: int, column: str, text: str, what: str, nan_hint: str = "") -> float:
    try:
        value = float(text)
    except ValueError:
        _fail(path, line, column, f"expected {what}, got '{text.strip()}'")
    if not math.isfinite(value):
        _fail(path, line, column, f"expected {what}, got {text.strip()}{nan_hint if math.isnan(value) else ''}")
    return value


def _group(xs, ys, sources, rss) -> dict[str, SurveyCells]:
    out = {}
    for name in dict.fromkeys(sources):
        sel = sources == name
        keys = np.round(np.column_stack([xs[sel], ys[sel]]), 6)
        cells, inverse = np.unique(keys, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        order = np.argsort(inverse, kind="stable")
        count = np.bincount(inverse, minlength=len(cells))
        readings = rss[sel][order]
        start = np.concatenate([[0], np.cumsum(count)[:-1]])
        mean_mw = np.bincount(inverse, 10.0 ** (rss[sel] / 10.0), len(cells)) / count
        out[name] = SurveyCells(source=name, xy=cells, readings=readings, start=start, count=count,
                                mean_dbm=10.0 * np.log10(mean_mw))
    return out


def wall_counter(plan) -> Walls:
    """The plan's walls with unit 'loss', so :meth:`Walls.crossing_loss` counts crossings."""
    seg = plan.wall_segments.reshape(-1, 4)
    return Walls(seg=seg, thickness=np.array([w.thickness for w in plan.walls]),
                 material=np.zeros(len(seg), dtype=np.int64), loss_db=np.ones(len(seg)))


def fit_calibration(cells: SurveyCells, source_xy, walls: Walls) -> Calibration:
    """P0 at d0 = 1 m from the survey (module docstring)."""
    src = np.asarray(source_xy, dtype=float)
    d = np.hypot(*(cells.xy - src).T)
    los = walls.crossing_loss(np.broadcast_to(src, cells.xy.shape), cells.xy) == 0
    far = d >= NEAR_M[0]
    choices = (los & far & (d <= NEAR_M[1]), los & far, far)
    use = next((c for c in choices if c.sum() >= 3), np.ones(len(d), bool))
    p0 = np.median(cells.mean_dbm[use] + 20 * np.log10(np.maximum(d[use], NEAR_M[0])))
    return Calibration(p0_dbm=float(p0), d0=1.0)
