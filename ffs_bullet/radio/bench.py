"""Speed of the RSS model: points per second on one core, for ``ffs-bullet bench``."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import shapely

from ..world import load_world
from .config import RadioConfig
from .model import model_for

BENCH_POINTS = 20_000


@dataclass(frozen=True)
class BenchRun:
    """What the bench evaluated: ``xy`` (n, 2) points (m), the model's ``power_dbm`` (n,) there,
    and the best of the timed evaluations (``seconds`` of this thread's CPU time)."""

    xy: np.ndarray
    power_dbm: np.ndarray
    seconds: float

    @property
    def points_per_second(self) -> float:
        return len(self.xy) / max(self.seconds, 1e-9)


def bench_run(plan_name: str = "steinman6", points: int = BENCH_POINTS, repeats: int = 3) -> BenchRun:
    """Time the model at ``points`` random points of the free space of world ``plan_name``
    (first source, default settings, model already built; best of ``repeats``). The model runs
    no BLAS, so the thread's time is all of its work."""
    plan = load_world(plan_name)
    model = model_for(plan, plan.sources[0], RadioConfig())
    rng = np.random.default_rng(0)
    minx, miny, maxx, maxy = plan.bounds
    xy = np.empty((0, 2))
    for _ in range(1000):
        if len(xy) >= points:
            break
        batch = np.column_stack([rng.uniform(minx, maxx, points), rng.uniform(miny, maxy, points)])
        xy = np.vstack([xy, batch[shapely.contains_xy(plan.free_space, batch[:, 0], batch[:, 1])]])
    xy = xy[:points]
    model.power_dbm(xy[:64])
    best, power = float("inf"), None
    for _ in range(repeats):
        start = time.thread_time()
        power = model.power_dbm(xy)
        best = min(best, time.thread_time() - start)
    return BenchRun(xy=xy, power_dbm=power, seconds=best)


def rss_points_per_second(plan_name: str = "steinman6", points: int = BENCH_POINTS, repeats: int = 3) -> float:
    """Model evaluations per CPU second of this thread (one core): :func:`bench_run`'s rate."""
    return bench_run(plan_name, points, repeats).points_per_second
