"""Wall geometry for the image method: walls as arrays, segment crossings, and the image tree.

Walls are vertical, floor to ceiling, so reflections are found in 2D and lifted to 3D with the
antenna heights (an unfolded image path is a straight line in 3D). A wave reflects off the face
of a wall that looks toward it (the centre line offset by half the thickness). Each image keeps
its *aperture*, the part of the reflecting face that its beam lights: a receiver sees an image
iff the segment image -> receiver crosses the aperture (beam tracing), so validity is one test
per (receiver, image). Walls never block a path; every wall a path crosses costs its
transmission loss instead. The losses of the legs before the last bounce depend only on where
the last bounce is, so they are tabulated along the aperture once per source.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

#: Spacing (m) of the tabulated losses of the legs before the last bounce.
TABLE_STEP_M = 0.02


@dataclass(frozen=True)
class Walls:
    """Wall centre lines ``seg`` (n, 4: x0, y0, x1, y1, m), ``thickness`` (n,, m), ``material``
    (n,, index into the material list), ``loss_db`` (n,, transmission loss per crossing)."""

    seg: np.ndarray
    thickness: np.ndarray
    material: np.ndarray
    loss_db: np.ndarray

    def __post_init__(self):
        # Crossing tests run in float32 about a local origin: half the memory traffic, and
        # coordinates near the origin keep ~1e-5 m resolution over a few kilometres.
        origin = self.seg.reshape(-1, 2).mean(axis=0) if len(self.seg) else np.zeros(2)
        c = (self.seg[:, :2] - origin).astype(np.float32)
        d = (self.seg[:, 2:] - origin).astype(np.float32)
        e = d - c
        object.__setattr__(self, "_kernel", (origin, c, d, -e[:, 1], e[:, 0], e[:, 0] * c[:, 1] - e[:, 1] * c[:, 0],
                                             self.loss_db.astype(np.float32)))

    def __len__(self) -> int:
        return len(self.seg)

    def crossing_loss(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Summed transmission loss (dB) of the walls that segments ``a[i] -> b[i]`` (m, (k, 2))
        cross. Proper crossings only: a segment that ends on a wall line does not cross it."""
        if len(self) == 0 or len(a) == 0:
            return np.zeros(len(a))
        origin, c, d, nx, ny, k, loss = self._kernel
        a = (a - origin).astype(np.float32)
        b = (b - origin).astype(np.float32)
        # side of a and b of each wall line: cross(e, x - c) = x . (-e_y, e_x) - (e_x c_y - e_y c_x)
        sa = a[:, :1] * nx + a[:, 1:] * ny - k
        sb = b[:, :1] * nx + b[:, 1:] * ny - k
        # side of each wall's end points of the segment line: cross(v, x - a), likewise
        v = b - a
        vx, vy = v[:, :1], v[:, 1:]
        g = vx * a[:, 1:] - vy * a[:, :1]
        sc = c[:, 1] * vx - c[:, 0] * vy - g
        sd = d[:, 1] * vx - d[:, 0] * vy - g
        crossed = (sa * sb < 0) & (sc * sd < 0)
        return np.einsum("kw,w->k", crossed, loss).astype(float)


@dataclass(frozen=True)
class ImageTree:
    """First- and second-order images of one source, as arrays over images (m; unit vectors).

    ``apex`` the image point; ``normal``/``offset`` the reflecting face line ``normal . x = offset``
    with the lit side positive; ``p``/``u``/``length`` the aperture start, direction and length;
    ``wall`` the last wall, ``order`` 1 or 2; for order 2, ``parent`` is the first-order image
    whose face is hit first (-1 otherwise). ``table`` holds the earlier legs' losses (dB) sampled
    along each aperture from ``table_start`` with ``table_len`` samples."""

    apex: np.ndarray
    normal: np.ndarray
    offset: np.ndarray
    p: np.ndarray
    u: np.ndarray
    length: np.ndarray
    wall: np.ndarray
    order: np.ndarray
    parent: np.ndarray
    table: np.ndarray
    table_start: np.ndarray
    table_len: np.ndarray

    def __len__(self) -> int:
        return len(self.apex)

    @cached_property
    def apex_side(self) -> np.ndarray:
        """``normal . apex - offset`` of every image (m): negative, the apex lies behind its face."""
        return self.apex[:, 0] * self.normal[:, 0] + self.apex[:, 1] * self.normal[:, 1] - self.offset

    def prefix_loss(self, image: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Loss (dB) of the legs before the last bounce of ``image`` at aperture fraction ``t``."""
        i = np.rint(t * (self.table_len[image] - 1)).astype(np.int64)
        return self.table[self.table_start[image] + i]


def _face(walls: Walls, w: int, point: np.ndarray):
    """The face of wall ``w`` toward ``point``: (unit normal pointing at it, offset, start, end), or
    None when the point lies within the wall's thickness of its line."""
    x0, y0, x1, y1 = walls.seg[w]
    u = np.array([x1 - x0, y1 - y0])
    u /= np.hypot(*u)
    n = np.array([-u[1], u[0]])
    side = n @ point - n @ np.array([x0, y0])
    half = walls.thickness[w] / 2
    if abs(side) <= half + 1e-9:
        return None
    n = n if side > 0 else -n
    shift = n * half
    start, end = np.array([x0, y0]) + shift, np.array([x1, y1]) + shift
    return n, float(n @ start), start, end


def _clip(start: np.ndarray, end: np.ndarray, planes) -> tuple[float, float] | None:
    """Fractions [lo, hi] of segment start -> end where every ``(a, b)`` has a . x - b >= 0."""
    lo, hi = 0.0, 1.0
    for a, b in planes:
        f0, f1 = a @ start - b, a @ end - b
        if f0 < 0 and f1 < 0:
            return None
        if f0 < 0:
            lo = max(lo, f0 / (f0 - f1))
        elif f1 < 0:
            hi = min(hi, f0 / (f0 - f1))
    return (lo, hi) if hi - lo > 1e-9 else None


def _wedge(apex: np.ndarray, p: np.ndarray, q: np.ndarray):
    """Half-planes (a, b) bounding the beam from ``apex`` through segment p-q."""
    dp, dq = p - apex, q - apex
    sgn = np.sign(dp[0] * dq[1] - dp[1] * dq[0]) or 1.0
    a1 = sgn * np.array([-dp[1], dp[0]])   # sgn cross(dp, x - apex) >= 0
    a2 = -sgn * np.array([-dq[1], dq[0]])  # sgn cross(x - apex, dq) >= 0
    return [(a1, a1 @ apex), (a2, a2 @ apex)]


def build_images(walls: Walls, source: np.ndarray, max_order: int, cutoff_db: float) -> ImageTree:
    """The image tree of ``source`` (m) up to ``max_order`` (0-2) reflections, dropping images
    whose earlier legs lose more than ``cutoff_db`` in walls everywhere along the aperture."""
    rows = []  # (apex, normal, offset, p, q, wall, order, parent_row)
    if max_order >= 1:
        for w in range(len(walls)):
            face = _face(walls, w, source)
            if face is not None:
                n, off, s, e = face
                rows.append((source - 2 * (n @ source - off) * n, n, off, s, e, w, 1, -1))
    if max_order >= 2:
        for i in range(len(rows)):
            apex1, n1, off1, s1, e1, w1 = rows[i][:6]
            beam = [(n1, off1)] + _wedge(apex1, s1, e1)
            for w in range(len(walls)):
                if w == w1:
                    continue
                face = _face(walls, w, apex1)
                if face is None:
                    continue
                n, off, s, e = face
                span = _clip(s, e, beam)
                if span is None:
                    continue
                p, q = s + span[0] * (e - s), s + span[1] * (e - s)
                rows.append((apex1 - 2 * (n @ apex1 - off) * n, n, off, p, q, w, 2, i))
    return _tabulate(rows, walls, source, cutoff_db)


def _tabulate(rows, walls: Walls, source: np.ndarray, cutoff_db: float) -> ImageTree:
    keep, tables, parents = [], [], {}
    for r, (apex, n, off, p, q, w, order, parent) in enumerate(rows):
        count = max(2, int(np.ceil(np.hypot(*(q - p)) / TABLE_STEP_M)) + 1)
        bounce = p + np.linspace(0.0, 1.0, count)[:, None] * (q - p)
        if order == 1:
            loss = walls.crossing_loss(np.broadcast_to(source, bounce.shape), bounce)
        else:
            apex1, n1, off1 = rows[parent][:3]
            first = _hit(apex1, bounce, n1, off1)
            loss = walls.crossing_loss(np.broadcast_to(source, first.shape), first) + \
                walls.crossing_loss(first, bounce)
        if loss.min() > cutoff_db or (order == 2 and parent not in parents):
            continue
        parents[r] = len(keep)
        keep.append((apex, n, off, p, q, w, order, parents.get(parent, -1)))
        tables.append(loss)
    if not keep:
        empty2 = np.empty((0, 2))
        empty = np.empty(0)
        ints = np.empty(0, dtype=np.int64)
        return ImageTree(empty2, empty2, empty, empty2, empty2, empty, ints, ints, ints, empty, ints, ints)
    apex, n, off, p, q, w, order, parent = (np.array(col) for col in zip(*keep))
    d = q - p
    length = np.hypot(d[:, 0], d[:, 1])
    lens = np.array([len(t) for t in tables])
    return ImageTree(apex=apex, normal=n, offset=off.astype(float), p=p, u=d / length[:, None], length=length,
                     wall=w.astype(np.int64), order=order.astype(np.int64), parent=parent.astype(np.int64),
                     table=np.concatenate(tables), table_start=np.concatenate([[0], np.cumsum(lens)[:-1]]),
                     table_len=lens)


def _hit(apex: np.ndarray, points: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """Where the segments ``apex -> points`` cross the line ``normal . x = offset``."""
    sa = normal @ apex - offset
    sp = points @ normal - offset
    lam = sa / (sa - sp)
    return apex + lam[:, None] * (points - apex)
