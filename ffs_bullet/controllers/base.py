"""The controller interface: reset with the trial's generator, then one decision per step."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..observation import Calibration, Decision, Observation
from .params import build


@dataclass(frozen=True)
class TaskInfo:
    """What every searcher may know before it starts (never the floor plan or the source)."""

    step_length: float = 0.488
    success_radius: float = 0.6096
    laser_range: float = 10.0
    robot_radius: float = 0.177
    calibration: Calibration | None = None


class Controller(ABC):
    """A search controller. Subclasses set ``name`` and ``Params`` (a frozen dataclass of
    :func:`~ffs_bullet.controllers.params.param` fields) and implement :meth:`decide`."""

    name: ClassVar[str] = ""
    Params: ClassVar[type]
    #: Privileged controllers (the oracle, the reference searchers) are handed the floor plan, the
    #: source and the radio configuration (:meth:`bind_world`).
    privileged: ClassVar[bool] = False
    #: Controllers that need RSS readings (all searchers but the oracle).
    uses_radio: ClassVar[bool] = True
    #: Controllers that look at the laser scans of their observations (FFS maps them).
    reads_scan: ClassVar[bool] = True

    def __init__(self, params=None, **overrides):
        self.params = params if params is not None else build(self.Params, overrides)
        self.task = TaskInfo()
        self.rng = np.random.default_rng(0)

    def reset(self, task: TaskInfo, rng: np.random.Generator) -> None:
        """Start a new trial: forget everything, keep ``rng`` for every random choice."""
        self.task = task
        self.rng = rng

    @abstractmethod
    def decide(self, obs: Observation) -> Decision:
        """The next step from the latest observation."""

    def scan_reach(self) -> float:
        """How far (m) this controller looks into each observation's scan; the loop casts the
        decision scan's rays no farther than this and the motion layer look (a ray's cost grows
        with its length). The whole laser range if it reads scans at all, unless it says less."""
        return self.task.laser_range if self.reads_scan else 0.0

    def bind_world(self, plan, source, radio=None) -> None:
        """Privileged controllers only: the floor plan, the true source and ``radio``, the trial's
        :class:`~ffs_bullet.radio.RadioConfig` when its readings come from the radio model (None
        when they come from a survey or another radio engine)."""
        raise TypeError(f"controller '{self.name}' is not privileged")

    def prepare(self, plan, source, radio=None) -> None:  # noqa: B027 - a hook, empty by default
        """Privileged controllers only, once per world and source before a batch's trials, in the
        batch's own process: build what every trial would otherwise build for itself (cached
        where :meth:`bind_world` finds it, e.g. ``bayes-model``'s radio field). Nothing by default."""

    def diagnose(self, source_position) -> dict:
        """After a trial: what the controller can say about the true source (plain data), e.g.
        whether FFS had discarded it. The runner calls it; controllers never see the source."""
        return {}

    def snapshot(self) -> dict:
        """Controller-specific state for plots and recordings (plain data); empty by default."""
        return {}
