"""A laser scan cleaned for mapping: finite beams in increasing world angle."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from ..observation import LaserScan
from .geometry import columns
from .visibility import Sight


@dataclass(frozen=True)
class Beams:
    """Beams of one scan sorted by world angle.

    ``angles`` (rad) increase from just after the widest angular gap and span less than 2 pi;
    ``ranges`` (m) lie in [0, ``max_range``]; ``hit`` marks returns; ``points`` (n, 2) are the
    beam end points (m); ``full`` says the beams cover the whole circle (no gap wider than a
    few beam steps), so the last beam neighbours the first; ``step`` is the mean angular step
    between neighbouring beams (rad); ``directions`` (n, 2) are the beams' unit vectors.
    """

    origin: np.ndarray
    angles: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray
    max_range: float
    full: bool
    step: float
    directions: np.ndarray
    points: np.ndarray

    def neighbours(self) -> tuple[np.ndarray, np.ndarray]:
        """Index of each beam's predecessor and successor in angle (wrapping around)."""
        n = len(self.angles)
        prev, nxt = np.arange(-1, n - 1), np.arange(1, n + 1)
        prev[0], nxt[-1] = n - 1, 0
        return prev, nxt


def crossings(beams: Beams, lines: np.ndarray, sight: Sight | None = None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every meeting of a beam with one of ``lines`` (k, 4) in m: the line and beam indices, the
    range (m) along the beam and the sine of the incidence (the angle between beam and line).
    ``sight``, the :class:`~.visibility.Sight` of the lines from the beams' origin, saves working
    it out again."""
    if not len(lines):
        empty = np.empty(0)
        return empty.astype(np.int64), empty.astype(np.int64), empty, empty
    sight = sight if sight is not None else Sight(beams.origin, lines)
    line, ray, offset, ex, ey = sight.pairs(beams.angles)
    across = np.abs(ex * beams.directions[:, 1].take(ray) - ey * beams.directions[:, 0].take(ray))
    with np.errstate(divide="ignore", invalid="ignore"):
        return line, ray, np.abs(offset) / across, across / np.hypot(ex, ey)


def clean_beams(scan: LaserScan) -> Beams | None:
    """The scan's usable beams, or None when it has no finite pose or fewer than 3 beams.

    A beam with a non-finite angle is dropped; one with a non-finite range counts as having seen
    nothing (range 0, no hit); of beams sharing one direction the first is kept.
    """
    angles = np.asarray(scan.angles, dtype=float).ravel()
    ranges = np.asarray(scan.ranges, dtype=float).ravel()
    hit = np.asarray(scan.hit, dtype=bool).ravel()
    if not len(angles) == len(ranges) == len(hit):
        raise InputError(f"expected one angle, range and hit flag per beam, got {len(angles)}, {len(ranges)} and "
                         f"{len(hit)}", key="scan")
    x, y, yaw = (float(v) for v in scan.origin)
    max_range = float(scan.max_range)
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw) and math.isfinite(max_range)):
        return None
    keep = np.isfinite(angles)
    if not keep.all():
        angles, ranges, hit = angles[keep], ranges[keep], hit[keep]
    bad = ~np.isfinite(ranges)
    ranges = np.minimum(np.maximum(np.where(bad, 0.0, ranges), 0.0), max(max_range, 0.0))
    hit = hit & ~bad
    world = np.mod(angles + yaw, 2 * math.pi)
    order = world.argsort(kind="stable")
    world, ranges, hit = world[order], ranges[order], hit[order]
    if len(world) < 3:
        return None
    distinct = world[1:] - world[:-1] > 1e-9
    if not distinct.all():
        distinct = np.concatenate(([True], distinct))
        world, ranges, hit = world[distinct], ranges[distinct], hit[distinct]
        if len(world) < 3:
            return None
    n = len(world)
    gaps = np.concatenate([world[1:], [world[0] + 2 * math.pi]]) - world
    widest = int(gaps.argmax())
    first = (widest + 1) % n
    if first:  # rotate to start after the widest gap, the beams before it a turn further on
        world = np.concatenate([world[first:], world[:first] + 2 * math.pi])
        ranges, hit = np.concatenate([ranges[first:], ranges[:first]]), np.concatenate([hit[first:], hit[:first]])
    full = bool(gaps[widest] < math.pi and gaps[widest] <= 2.5 * (2 * math.pi / n))
    step = 2 * math.pi / n if full else (world[-1] - world[0]) / (n - 1)
    origin = np.array([x, y])
    cos, sin = np.cos(world), np.sin(world)
    return Beams(origin=origin, angles=world, ranges=ranges, hit=hit, max_range=max_range, full=full, step=step,
                 directions=columns(cos, sin), points=columns(x + ranges * cos, y + ranges * sin))


#: Longest run of consecutive beams without a return that :func:`fill_dropouts` reads as lost returns.
DROPOUT_RUN = 3


def fill_dropouts(beams: Beams, gap: float) -> Beams:
    """Beams whose returns were lost, read as hits on the surface around them.

    A run of at most ``DROPOUT_RUN`` beams without a return between two hits whose end points
    are less than ``gap`` (m) apart cannot be an opening the robot could use (it would span more
    beams or leave a wider gap), so it is a lost return (a dropout): each beam of the run gets
    the point where it meets the chord between the two hits, as a hit. Without this, a dropout
    reads as free space to the laser's range through the wall it missed. Straight and convex
    surfaces are continuous at one beam's spacing, so a scan without dropouts has no such runs
    unless it looks through a slit narrower than ``gap``, which the robot cannot pass either.
    """
    hit = beams.hit
    n = len(hit)
    if hit.all() or not hit.any():
        return beams
    ranges, new_hit = beams.ranges.copy(), hit.copy()
    hits = hit.nonzero()[0]
    # each hit with the next one (across the wrap only when the beams close the circle)
    after = np.concatenate([hits[1:], [hits[0] + n]]) if beams.full else hits[1:]
    before = hits[:len(after)]
    gaps = beams.points[after % n] - beams.points[before]
    short = (after - before - 1 <= DROPOUT_RUN) & (after - before > 1) & (np.hypot(gaps[:, 0], gaps[:, 1]) < gap)
    a, b = before[short], after[short]
    if len(a):
        # every lost beam of every such run, with the chord between the run's two hits
        count = b - a - 1
        run = np.arange(len(a)).repeat(count)
        lost = (a.repeat(count) + 1 + np.arange(count.sum()) - (count.cumsum() - count).repeat(count)) % n
        px, py = beams.points[:, 0].take(a), beams.points[:, 1].take(a)
        cx, cy = beams.points[:, 0].take(b % n) - px, beams.points[:, 1].take(b % n) - py
        offset = (px - beams.origin[0]) * cy - (py - beams.origin[1]) * cx
        cx, cy = cx.take(run), cy.take(run)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = offset.take(run) / (beams.directions[:, 0].take(lost) * cy - beams.directions[:, 1].take(lost) * cx)
        ok = np.isfinite(t) & (t > 0) & (t <= beams.max_range)
        ranges[lost[ok]], new_hit[lost[ok]] = t[ok], True
    if (new_hit == hit).all():
        return beams
    (ox, oy), d = beams.origin, beams.directions
    points = columns(ox + ranges * d[:, 0], oy + ranges * d[:, 1])
    return replace(beams, ranges=ranges, hit=new_hit, points=points)
