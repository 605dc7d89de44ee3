"""Where a trial starts, and the random streams it draws from.

One ``SeedSequence([seed, trial])`` per trial, split into the named :data:`STREAMS`; the start
stream is split once more by the source's name, so the sources of a world have starts of their
own while every controller gets the same start for the same (world, source, seed, trial). A
given start must reach its source and keep the world's ``min_distance``; the geodesic from the
start to the success radius is what SPL measures paths against.
"""

from __future__ import annotations

import hashlib
import math
from typing import TYPE_CHECKING

import numpy as np
from shapely.geometry import Point

from ..controllers.oracle import OracleParams
from ..errors import InputError
from ..paths import geodesic_distance
from ..world import SUCCESS_RADIUS_M, FloorPlan, sample_starts

if TYPE_CHECKING:
    from .trial import TrialSpec

#: The trial's random streams in the order they are spawned (append only: a new one leaves the
#: others as they were).
STREAMS = ("start", "laser", "controller", "faults", "radio", "localization")


def trial_streams(seed: int, trial: int, source: str) -> dict[str, np.random.Generator]:
    """Independent generators for one trial, derived from ``SeedSequence([seed, trial])``; the
    start stream is that sequence's start child spawned once more by ``source`` (a word of its
    name's hash, the same in every process), so each source of a world has starts of its own."""
    children = np.random.SeedSequence([int(seed), int(trial)]).spawn(len(STREAMS))
    start = children[STREAMS.index("start")]
    word = int.from_bytes(hashlib.sha256(source.encode()).digest()[:4], "little")
    children[STREAMS.index("start")] = np.random.SeedSequence(start.entropy, spawn_key=(*start.spawn_key, word))
    return {name: np.random.Generator(np.random.PCG64(ss)) for name, ss in zip(STREAMS, children)}


def choose_start(plan: FloorPlan, source, spec: TrialSpec, rng: np.random.Generator) -> tuple[float, float, float]:
    """The start pose: ``spec.start`` (checked: it must reach ``source`` and be at least the
    world's ``min_distance`` from it) or the world's fixed starts in turn, else a uniform draw from
    the source's start region (:meth:`FloorPlan.start_region`); the heading is uniform. Both
    come from the start stream only."""
    yaw = float(rng.uniform(-math.pi, math.pi))
    if spec.start is not None:
        xy = spec.start
        _check_given_start(plan, source, xy)
    elif plan.start.positions:
        xy = plan.start.positions[spec.trial % len(plan.start.positions)]
    else:
        xy = tuple(sample_starts(plan, source, 1, rng)[0])
    return float(xy[0]), float(xy[1]), yaw


def _check_given_start(plan: FloorPlan, source, xy) -> None:
    if not plan.is_reachable(xy):
        where = "inside a wall" if plan.wall_area.covers(Point(xy)) else "not in the reachable free space"
        raise InputError(f"start {list(xy)} is {where} of world '{plan.name}': expected a point with at least "
                         f"{plan.start.clearance:g} m clearance from walls", key="--start")
    if not plan.is_reachable(xy, source=source.name):
        raise InputError(f"start {list(xy)} cannot reach source '{source.name}' of world '{plan.name}': expected a "
                         f"point with a path to it at least {plan.start.clearance:g} m clear of walls", key="--start")
    distance = math.dist(xy, source.position)
    if distance < plan.start.min_distance:
        raise InputError(f"start {list(xy)} is {distance:.2f} m from source '{source.name}' of world '{plan.name}': "
                         f"expected at least its start.min_distance, {plan.start.min_distance:g} m", key="--start")


def start_geodesic(plan: FloorPlan, source, start) -> float:
    """The shortest path (m) from ``start`` to the success radius around ``source``: the geodesic
    the oracle follows (its clearance) less ``SUCCESS_RADIUS_M``, not below 0; ``inf`` if none."""
    d = geodesic_distance(plan, (start[0], start[1]), source.position, clearance=OracleParams().clearance)
    return max(0.0, d - SUCCESS_RADIUS_M)
