"""``RadioSearchEnv``: the closed loop of ``ffs-bullet run`` as a Gymnasium environment.

One environment step is one decision of a :class:`~ffs_bullet.experiments.trial.TrialSession`:
the agent's action becomes the decision, the session drives the step through the same motion
layer, physics, sensors, budgets and failure rules as every trial, and the observation is what
the robot senses when the step is done (spaces in :mod:`.spaces`).

Reward: each step earns ``-driven / d0``, the path driven in it over the trial's initial
distance; the last step also earns ``-final_distance / d0`` and, on success,
``success_bonus``. So the undiscounted return of an episode is exactly (up to rounding)
``success_bonus * success - cost_indicator``, the cost indicator of ``run --json``.
``terminated`` on success (and when the agent ends the trial itself, :meth:`end_episode`);
``truncated`` when a budget runs out (travel, time, decisions, stuck). The last step's
``info["result"]`` is the trial's result, the keys of ``run --json``.

Episodes: ``reset(seed=S)`` starts trial 0 of seed S, each ``reset()`` after it the next trial
of that seed, exactly as ``ffs-bullet run --seed S --trial k`` (same start, same sensor streams);
the world and source are drawn from the environment's pool for (seed, trial) unless
``options`` fix them (``{"world": ..., "source": ..., "start": [x, y]}``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import ClassVar

import gymnasium as gym
import numpy as np

from ..config import check_number, check_point, did_you_mean
from ..controllers.base import Controller
from ..errors import InputError
from ..experiments.recording import TICK_FIELDS, TrajectoryLog
from ..experiments.trial import TrialSession, TrialSettings, TrialSpec
from ..observation import Decision
from ..world import SUCCESS_RADIUS_M
from . import spaces as sp
from . import layers
from .tasks import TaskPool

#: Reasons a trial ends on a budget (truncated); any other end but success is the agent's own.
BUDGET_REASONS = frozenset({"travel_budget", "time_budget", "decision_budget", "stuck"})
OPTION_KEYS = ("world", "source", "start")


@dataclass(frozen=True)
class _NoParams:
    pass


class Agent(Controller):
    """The environment's agent as the trial loop sees it: it reads RSS and the whole laser
    range; its decisions come through :meth:`RadioSearchEnv.step`, never through ``decide``."""

    name: ClassVar[str] = "agent"
    Params = _NoParams

    def decide(self, obs):
        raise RuntimeError("the environment's agent decides through RadioSearchEnv.step")


class RadioSearchEnv(gym.Env):
    """A radio-source search as a Gymnasium environment (module docstring).

    ``world``: a world name or YAML path, or a list of them; ``source``: a source name or a
    list (default: every source of each world); ``suite``: a shipped suite's name (``generated``)
    or a suite file instead of ``world``.
    ``settings``: the trials' :class:`TrialSettings` (default: a trial's defaults; with
    a localization other than ``truth`` the agent sees the pose the robot believes). ``max_step_length``
    (m, default twice the trials' step length) bounds the action's step. ``ffs_layers`` / ``occupancy`` add map
    images of ``map_pixels`` pixels a side at ``map_resolution`` m per pixel.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, world=None, source=None, suite=None, settings: TrialSettings | None = None, *,
                 success_bonus: float = 10.0, max_step_length: float | None = None, ffs_layers: bool = False,
                 occupancy: bool = False, map_pixels: int = 64, map_resolution: float = 0.1,
                 render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError(f"expected None or 'rgb_array', got {render_mode!r}", key="render_mode")
        self.settings = settings if settings is not None else TrialSettings()
        if not isinstance(self.settings, TrialSettings):
            raise InputError(f"expected a TrialSettings, got {type(settings).__name__}", key="settings")
        self.tasks = TaskPool(world, source, suite)
        self.success_bonus = check_number(success_bonus, None, "success_bonus", low=0.0)
        step = 2 * self.settings.step_length if max_step_length is None else max_step_length
        self.max_step_length = check_number(step, None, "max_step_length", low=0.0, low_open=True, high=5.0)
        self.map_pixels = check_number(map_pixels, None, "map_pixels", low=8, high=512, integer=True)
        self.map_resolution = check_number(map_resolution, None, "map_resolution", low=0.0, low_open=True, high=1.0)
        maps = {name: self.map_pixels for name, on in (("ffs_layers", ffs_layers), ("occupancy", occupancy)) if on}
        self.render_mode = render_mode
        self.action_space = sp.action_space(self.max_step_length)
        self.observation_space = sp.observation_space(self.settings, maps)
        self.maps = tuple(maps)
        self.trail_rows = sp.trail_rows(self.settings)
        self.session: TrialSession | None = None
        self.log: TrajectoryLog | None = None
        self._seed: int | None = None
        self._trial = 0
        self._keeper = None
        self._view = None
        self._ended = False
        self._agent_ended = False
        self._observed_at = 0.0

    # -- episodes ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        opts = _check_options(options)
        seed = None if seed is None else _check_seed(seed)
        super().reset(seed=seed)
        trial = 0
        if seed is None:
            seed = int(self.np_random.integers(2**63 - 1)) if self._seed is None else self._seed
            trial = 0 if self._seed is None else self._trial + 1
        world, source = self.tasks.draw(seed, trial, opts.get("world"), opts.get("source"))
        spec = TrialSpec(world=world, source=source, controller=Agent.name, seed=seed, trial=trial,
                         start=opts.get("start"))
        self._close_session()
        self.log = TrajectoryLog()
        try:
            self.session = TrialSession(spec, self.settings, plan=self.tasks.plan(world), log=self.log,
                                        controller=Agent())
        except InputError as exc:
            if exc.key == "--start":
                raise InputError(exc.message, key="options['start']") from None
            raise
        obs = self.session.observe()
        if obs is None:
            reason = self.session.reason
            self._close_session()
            raise InputError(f"the trial ends before its first decision ({reason}): expected a start farther than "
                             f"{SUCCESS_RADIUS_M} m from the source", key="options['start']")
        self._seed, self._trial = seed, trial
        self._ended = self._agent_ended = False
        self._keeper = self._make_keeper() if "ffs_layers" in self.maps else None
        self._view = None
        info = {"world": self.session.plan.name, "source": source, "seed": self._seed, "trial": self._trial,
                "start": list(self.session.start), "task": _task_dict(self.session.task)}
        return self._observation(obs, 0.0), info

    def step(self, action):
        if self.session is None:
            raise RuntimeError("call reset() before step()")
        if self._ended:
            raise RuntimeError("the episode has ended: call reset()")
        heading, length = self.check_action(action)
        before = self.session.path_length
        if not self._agent_ended:
            decided = time.perf_counter() - self._observed_at
            self.session.act(Decision(heading=heading, step_length=length, mode=Agent.name), decide_seconds=decided)
        obs = self.session.observe()
        driven = self.session.path_length - before
        reward = -driven / self.session.initial_distance
        info = {"path_length_m": self.session.path_length}
        if obs is not None:
            info["decisions"] = obs.step
            return self._observation(obs, driven), reward, False, False, info
        self._ended = True
        result = self.session.result()
        reward -= result.final_distance_m / result.initial_distance_m
        reward += self.success_bonus if result.success else 0.0
        info.update(decisions=result.steps, result=result.to_dict())
        budget = result.reason in BUDGET_REASONS
        return self._observation(self.session.final_observation(), driven), reward, not budget, budget, info

    def end_episode(self, reason: str, info: dict | None = None) -> None:
        """End the trial at the agent's word (a controller that gives up, e.g. FFS's
        ``looping``): the next :meth:`step` drives nothing and returns the last transition,
        ``terminated``, with ``reason`` as the result's reason."""
        if self.session is None or self._ended or self._agent_ended:
            raise RuntimeError("no episode is running")
        if not isinstance(reason, str) or not reason:
            raise InputError(f"expected a non-empty string, got {reason!r}", key="reason")
        yaw = self.session.observation.pose[2]  # the robot stays as it is
        self.session.act(Decision(heading=yaw, step_length=0.0, mode=reason, info=dict(info or {}), done=True,
                                  reason=reason), decide_seconds=time.perf_counter() - self._observed_at)
        self._agent_ended = True

    def check_action(self, action) -> tuple[float, float]:
        """(heading rad, step length m) of a valid action (a value off a bound by no more than
        rounding is taken as the bound); InputError naming the bad part."""
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(f"expected two numbers [heading, step_length], got {action!r}", key="action") from None
        if a.shape != (2,):
            raise InputError(f"expected two numbers [heading, step_length], got shape {a.shape}", key="action")
        heading, length = _within(a[0], -math.pi, math.pi), _within(a[1], 0.0, self.max_step_length)
        if heading is None:
            raise InputError(f"expected a world-frame heading in [-pi, pi] rad, got {a[0]}", key="action[0] (heading)")
        if length is None:
            raise InputError(f"expected a step length in [0, {self.max_step_length:g}] m, got {a[1]}",
                             key="action[1] (step_length)")
        return heading, length

    # -- observations ------------------------------------------------------------------------
    def _observation(self, obs, driven: float) -> dict:
        out = sp.observation_dict(obs, driven, self.trail_rows)
        if self._keeper is not None:
            self._keeper.decide(obs)
            out["ffs_layers"] = layers.ffs_layers(self._keeper.snapshot(), obs.pose[:2], self.map_pixels,
                                           self.map_resolution, self._keeper.params.cell_size)
        if "occupancy" in self.maps:
            out["occupancy"] = layers.occupancy(obs.scan, self.map_pixels, self.map_resolution)
        self._observed_at = time.perf_counter()
        return out

    def _make_keeper(self):
        """An FFS controller that keeps FFS's map from the observations (never decides for the agent)."""
        from ..controllers import make_controller

        keeper = make_controller("ffs")
        keeper.reset(self.session.task, np.random.default_rng([self._seed, self._trial]))
        return keeper

    # -- rendering and closing ------------------------------------------------------------
    def render(self):
        if self.render_mode != "rgb_array" or self.session is None:
            return None
        from .render import TopView

        if self._view is None:
            self._view = TopView(self.session.plan, self.session.source)
        ticks = np.array(self.log.ticks, dtype=float).reshape(-1, len(TICK_FIELDS))
        start = np.array(self.session.start[:2])[None]
        xy = np.vstack([start, ticks[:, 1:3]])
        pose = tuple(ticks[-1, 1:4]) if len(ticks) else self.session.start
        obs = self.session.observation
        hits = obs.scan.hit_points() if obs is not None else np.empty((0, 2))
        r = self.session
        caption = (f"{r.plan.name}, source {r.source.name}, seed {self._seed} trial {self._trial}: "
                   f"decision {obs.step if obs else 0}, path {r.path_length:.1f} m")
        return self._view.frame(xy, pose, hits, caption)

    def trajectory(self) -> dict[str, np.ndarray]:
        """The current episode's trajectory arrays (those of a ``run`` trajectory file)."""
        if self.log is None:
            raise RuntimeError("call reset() first")
        return self.log.arrays()

    def _close_session(self) -> None:
        if self.session is not None:
            self.session.close()
            self.session = None

    def close(self):
        self._close_session()
        self._view = None
        super().close()


def _within(value, low: float, high: float) -> float | None:
    """``value`` if it lies in [low, high], the bound if it lies outside by no more than float32
    rounding or a rescaling wrapper's (1e-6 of the range), else None (NaN included)."""
    value = float(value)
    slack = 1e-6 * (high - low)
    if not low - slack <= value <= high + slack:
        return None
    return min(max(value, low), high)


def _check_seed(seed) -> int:
    value = check_number(int(seed) if isinstance(seed, np.integer) else seed, None, "seed", low=0, high=2**63 - 1,
                         integer=True)
    return int(value)


def _check_options(options) -> dict:
    """The reset options, checked: ``world`` and ``source`` names, ``start`` [x, y] (m)."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise InputError(f"expected a dict, got {type(options).__name__}", key="options")
    for key in options:
        if key not in OPTION_KEYS:
            raise InputError(f"unknown option{did_you_mean(str(key), OPTION_KEYS)}; expected one of "
                             f"{', '.join(OPTION_KEYS)}", key=f"options[{key!r}]")
    out = {}
    for key in ("world", "source"):
        value = options.get(key)
        if value is not None:
            if not isinstance(value, str) or not value.strip():
                raise InputError(f"expected a name, got {value!r}", key=f"options[{key!r}]")
            out[key] = value
    if options.get("start") is not None:
        start = options["start"]
        start = start.tolist() if isinstance(start, np.ndarray) else start
        if isinstance(start, (list, tuple)):
            start = [float(v) if isinstance(v, np.number) else v for v in start]
        out["start"] = check_point(start, None, "options['start']")
    return out


def _task_dict(task) -> dict:
    """What every searcher may know before it starts (TaskInfo as plain data)."""
    cal = task.calibration
    return {"step_length_m": task.step_length, "success_radius_m": task.success_radius,
            "laser_range_m": task.laser_range, "robot_radius_m": task.robot_radius,
            "p0_dbm": cal.p0_dbm if cal else None, "d0_m": cal.d0 if cal else None}
