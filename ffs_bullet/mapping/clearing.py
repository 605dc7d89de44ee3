"""Free space overrides lines: where the laser saw through a line of L_k, the line is cut.

A line was fitted from hits; a later beam that crosses it and hits something well beyond it
shows that there is no wall where it crossed: a doorway that an extraction bridged, a passage
that was blocked for a while. A beam sees through a line when it meets it at
``break_incidence`` or steeper (at a shallower angle the place of the crossing along the line
is too uncertain) and its hit lies more than ``see_through_distance`` beyond it, measured
perpendicular to the line, so that neither range noise nor a pose error of a few centimetres
on a wall seen obliquely counts. Only hits count: a beam that returned nothing may have lost
its return on the wall (two dropped returns in a row are common with a faulty laser, and would
let S_k through every wall), and a lone beam that sees through, without a neighbour that does
too, is ignored, as the free polygon ignores a lone far return.

Each such beam clears the stretch of the line nearer to its crossing than to where its
neighbouring beams meet the line (or the line's extension): a run of them clears the line
between the midpoints to the last beams either side that did not see through. The cleared
stretches of a line, joined, are cut out when they are wider than ``merge_gap``; narrower ones
(a crack between wall boxes) fusion would close again.
"""

from __future__ import annotations

import math

import numpy as np

from .beams import Beams
from .config import MappingConfig
from .geometry import along, cross, segment_lengths


def seen_through(beams: Beams, lines: np.ndarray, met, config: MappingConfig):
    """Stretches of ``lines`` (k, 4) that the beams saw through, given where they meet them
    (``met``, from :func:`.beams.crossings`): line indices and the stretches' start and end (m
    along the line from its first end point), sorted by line and start, disjoint, each wider
    than ``merge_gap`` and within the line."""
    line, ray, t, sin = met
    deep = ((beams.ranges[ray] - t) * sin > config.see_through_distance).nonzero()[0]
    deep = deep[beams.hit[ray[deep]] & (sin[deep] >= math.sin(config.break_incidence))]
    if not len(deep):
        return deep, np.empty(0), np.empty(0)
    line, ray = line[deep], ray[deep]
    n = len(beams.angles)
    prev, nxt = beams.neighbours()
    has_prev = beams.full | (ray > 0)
    has_next = beams.full | (ray < n - 1)
    key = np.sort(line * n + ray)
    paired = (has_prev & _member(key, line * n + prev[ray])) | (has_next & _member(key, line * n + nxt[ray]))
    line, ray, has_prev, has_next = line[paired], ray[paired], has_prev[paired], has_next[paired]
    if not len(line):
        return line, np.empty(0), np.empty(0)
    a = lines[line, :2]
    length = segment_lengths(lines[line])
    u = (lines[line, 2:] - a) / np.maximum(length, 1e-12)[:, None]
    s = _meets(beams, ray, a, u)
    mids = []
    for ok, k in ((has_prev, prev[ray]), (has_next, nxt[ray])):
        mid = 0.5 * (s + _meets(beams, k, a, u))
        mids.append(np.where(ok & np.isfinite(mid), mid, s))
    lo = np.minimum(np.maximum(np.minimum(*mids), 0.0), length)
    hi = np.minimum(np.maximum(np.maximum(*mids), 0.0), length)
    return _joined(line, lo, hi, config.merge_gap)


def _member(sorted_keys: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """Whether each of ``keys`` is in ``sorted_keys``."""
    pos = np.minimum(sorted_keys.searchsorted(keys), len(sorted_keys) - 1)
    return sorted_keys[pos] == keys


def _meets(beams: Beams, ray: np.ndarray, a: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Where each beam ``ray`` meets the line through ``a`` along unit ``u``: the position (m)
    along it from ``a``; nan where the beam runs parallel to it or away from it."""
    d = beams.directions[ray]
    rel = a - beams.origin
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = cross(rel, u) / cross(d, u)
    return np.where(rho > 0, along(beams.origin + rho[:, None] * d, a, u), np.nan)


def _joined(line: np.ndarray, lo: np.ndarray, hi: np.ndarray, min_width: float):
    """The union of the stretches [lo, hi] of each line, in parts wider than ``min_width`` (m)."""
    order = np.lexsort((lo, line))
    out_line, out_lo, out_hi = [], [], []
    for k, a, b in zip(line[order].tolist(), lo[order].tolist(), hi[order].tolist()):
        if out_line and out_line[-1] == k and a <= out_hi[-1]:
            out_hi[-1] = max(out_hi[-1], b)
        else:
            out_line.append(k)
            out_lo.append(a)
            out_hi.append(b)
    out_line, out_lo, out_hi = np.array(out_line, dtype=np.int64), np.array(out_lo), np.array(out_hi)
    wide = out_hi - out_lo > min_width
    return out_line[wide], out_lo[wide], out_hi[wide]
