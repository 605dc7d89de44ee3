"""One trial: a robot in a fresh scene searches for one source until success or a named failure.

:class:`TrialSession` sets a trial up and runs it one decision at a time (``observe`` then
``act``); :func:`run_trial` is that loop with the spec's controller deciding. The loop runs at
``control_hz``. When the motion layer has finished a step the robot senses
(laser scan, RSS readings at the antenna) and the controller decides the next step; between
decisions the laser scans at ``laser_hz`` for obstacle avoidance. Rays are cast only as far as
their readers look: the motion layer (``OBSTACLE_SCAN_RANGE_M``), the pose estimator (its
``scan_reach``: the laser range for scan matching) and, at decisions, the controller
(``Controller.scan_reach``: the full laser range for FFS, none for the RSS-only searchers and
the oracle); the returns within that distance are those of a full-range scan, and those the
motion layer reads are the same bit for bit however far a scan goes (longer rays are cast in
two legs, see :meth:`Lidar.scan`).

The believed pose comes from the loop's pose estimator (:mod:`ffs_bullet.localization`, the
``localization`` setting): the simulator's pose (``truth``, through the pose faults), the wheel
encoders' dead reckoning (``odometry``) or that corrected by scan matching against the robot's
own map (``scan-matching``; every scan is placed at the pose the estimator makes of it). The
controller and the motion layer see only the believed pose; the motion layer measures the
length it has driven by the estimator's odometry (for ``truth`` the simulator's motion), so
that a jittering estimate never ends a step. Success, the path, the cost indicator and the
budgets are judged on the true pose; ``pose_error_m`` and ``heading_error_rad`` sum up the
believed pose's error at every control tick. The trial ends with
``reason`` = ``success`` (robot-source distance < 0.6096 m), ``travel_budget``,
``time_budget``, ``decision_budget``, ``stuck`` (``stuck_time`` s within ``stuck_radius`` of one
spot) or a reason the controller gives (e.g. FFS's ``looping``). A failed trial whose controller
had discarded the true source (FFS) ends with ``source_discarded``; ``info["failure"]`` keeps the
reason it would have had.

The cost indicator (paper 4.2.2) is the travel to the source over the initial Euclidean
distance, where the travel is the path driven plus the final straight distance to the source
(inside the 0.6096 m success radius on success). A straight run therefore scores exactly 1, the
lower edge of the paper's [1, 5] bins, and no trial scores below 1. Every trial reports it, failed
ones too (where the batch figures leave it out, :mod:`.metrics`). ``geodesic_m`` is the shortest
path from the start to the success radius (the oracle's, computed once when the trial is set up)
and ``spl`` the trial's success weighted by path length, success x geodesic / max(path, geodesic).

Randomness: one ``SeedSequence([seed, trial])`` per trial, split into independent streams for
the start, the laser, the controller, the faults, the radio and the localization (the
encoders' errors), so the same seed and trial give the same trajectory bit for bit, and the same
start (and the same wheels) for every controller (a paired comparison). The start stream is
split once more by the source's name, so the sources of one world get starts of their own. Each sensor draws from
its own stream (the radio's readings and their faults from ``radio``), so whether a radio reads
at all (the oracle has none) shifts no other draw: a trial decided by someone else (an
environment's agent that reads RSS) drives as the controller's trial would.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..controllers import TaskInfo, controller_class, make_controller
from ..errors import InputError
from ..localization import LocalizationConfig, make_estimator
from ..motion.driver import OBSTACLE_SCAN_RANGE_M, MotionConfig, StepDriver
from ..motion.kinematics import limit_command, wheel_speeds, wrap_angle
from ..observation import Decision
from ..sim.lidar import Lidar, LidarConfig
from ..sim.scene import Scene, SimConfig
from ..world import SUCCESS_RADIUS_M, FloorPlan, load_world
from .metrics import success_weighted
from .recording import TrajectoryLog
from .starts import choose_start, start_geodesic, trial_streams

#: The radio engines (:mod:`ffs_bullet.radio.engines`, named here so that settings are checked without importing it).
RADIO_ENGINES = ("image", "sionna")


@dataclass(frozen=True)
class Budget:
    """When a trial gives up. Travel is ``travel_factor`` x the initial distance (at least
    ``min_travel`` m); sim time is travel / ``min_mean_speed`` (s); ``stuck_time`` (s) in which the
    robot never gets ``stuck_radius`` (m) away from where it was is stuck (coming back to the same
    spot is not)."""

    travel_factor: float = 60.0
    min_travel: float = 30.0
    min_mean_speed: float = 0.08
    stuck_time: float = 40.0
    stuck_radius: float = 0.15
    decisions_per_metre: float = 8.0

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"expected a positive number, got {value!r}", key=f"budget.{name}")

    def max_travel(self, initial_distance: float) -> float:
        return max(self.min_travel, self.travel_factor * initial_distance)


@dataclass(frozen=True)
class TrialSettings:
    """How trials run: physics, laser, motion, radio, budgets and where the believed pose comes
    from (``localization``, the simulator's pose by default; each validated on creation)."""

    sim: SimConfig = SimConfig()
    lidar: LidarConfig = LidarConfig()
    motion: MotionConfig = MotionConfig()
    budget: Budget = Budget()
    radio: object = None  # ffs_bullet.radio.RadioConfig; None means its defaults
    survey: str | None = None  # a survey CSV that replaces the radio model
    radio_engine: str = "image"  # image (the image-method model) | sionna (a Sionna RT map)
    sionna: object = None  # ffs_bullet.radio.sionna.SionnaConfig of the sionna engine; None means its defaults
    laser_hz: float = 2.0  # scans between decisions, for obstacle avoidance (Hz); one at every decision
    rss_hz: float = 2.0  # readings while driving, between decisions (0: only at decisions)
    step_length: float = 0.488
    faults: object = None  # ffs_bullet.experiments.faults.FaultSpec (pose noise among them) or None
    localization: LocalizationConfig = LocalizationConfig()

    def __post_init__(self):
        if not 0 < self.laser_hz <= self.sim.control_hz:
            raise InputError(f"expected 0 < laser_hz <= control_hz ({self.sim.control_hz}), got {self.laser_hz}",
                             key="laser_hz")
        if not 0 <= self.rss_hz <= self.sim.control_hz:
            raise InputError(f"expected 0 <= rss_hz <= control_hz ({self.sim.control_hz}), got {self.rss_hz}",
                             key="rss_hz")
        if self.radio_engine not in RADIO_ENGINES:
            raise InputError(f"expected one of {', '.join(RADIO_ENGINES)}, got {self.radio_engine!r}",
                             key="--radio-engine")
        if self.survey and self.radio_engine != "image":
            raise InputError("a survey replaces the radio engine: give --survey or --radio-engine, not both",
                             key="--radio-engine")
        if not 0.05 <= self.step_length <= 5.0:
            raise InputError(f"expected a step length in [0.05, 5] m, got {self.step_length}", key="step_length")


@dataclass(frozen=True)
class TrialSpec:
    """What to run: world, source, controller (with parameter overrides), seed and trial index;
    ``start`` (x, y in m) overrides the sampled start."""

    world: str = "steinman6"
    source: str = "A"
    controller: str = "oracle"
    params: tuple[tuple[str, object], ...] = ()
    seed: int = 0
    trial: int = 0
    start: tuple[float, float] | None = None

    @property
    def key(self) -> str:
        """A stable identity for a trial in a batch (world/source/controller/trial)."""
        return f"{self.world}/{self.source}/{self.controller}/{self.trial}"


@dataclass
class TrialResult:
    """A trial's outcome (distances m, times s)."""

    success: bool
    reason: str
    path_length_m: float
    initial_distance_m: float
    cost_indicator: float
    sim_time_s: float
    wall_time_s: float
    steps: int
    collisions: int
    final_pose: list[float]
    start: list[float]
    world: str
    source: str
    controller: str
    seed: int
    trial: int
    final_distance_m: float = math.nan
    geodesic_m: float = math.nan  # shortest path from the start to the success radius
    spl: float = 0.0  # success x geodesic_m / max(path_length_m, geodesic_m)
    localization: str = "truth"
    pose_error_m: dict = field(default_factory=dict)  # p50, p95, max of the believed position's error over the ticks
    heading_error_rad: dict = field(default_factory=dict)  # p95 of the believed heading's error over the ticks
    faults: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    trajectory_file: str | None = None

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def run_trial(spec: TrialSpec, settings: TrialSettings = TrialSettings(), plan: FloorPlan | None = None,
              log: TrajectoryLog | None = None) -> TrialResult:
    """Run one trial headless and return its result; ``log`` (if given) records the trajectory."""
    with TrialSession(spec, settings, plan=plan, log=log) as session:
        controller = session.controller
        obs = session.observe()
        while obs is not None:
            t0 = time.perf_counter()
            decision = controller.decide(obs)
            session.act(decision, decide_seconds=time.perf_counter() - t0)
            obs = session.observe()
        return session.result()


class TrialSession:
    """One trial set up and run a decision at a time: ``observe`` drives the current step to its
    end and returns the next observation (``None`` once the trial has ended), ``act`` starts
    the next step from a decision, ``result`` judges the trial. :func:`run_trial` is this loop
    with the spec's controller deciding; other deciders (an environment's agent) use the same
    session, so every trial runs the same physics, sensors, budgets and failure rules.

    ``controller`` (a :class:`~ffs_bullet.controllers.Controller`) replaces the spec's: the loop
    asks it whether to build a radio and how far to cast the decision scan, and for its diagnosis.
    The session owns its scene: close it (or use it as a context manager).
    """

    def __init__(self, spec: TrialSpec, settings: TrialSettings = TrialSettings(), plan: FloorPlan | None = None,
                 log: TrajectoryLog | None = None, controller=None):
        self.wall_start = time.perf_counter()
        self.spec, self.settings = spec, settings
        self.plan = plan or load_world(spec.world)
        self.source = self.plan.source(spec.source)
        self.streams = trial_streams(spec.seed, spec.trial, self.source.name)
        self.start = choose_start(self.plan, self.source, spec, self.streams["start"])
        self.geodesic = start_geodesic(self.plan, self.source, self.start)
        self.controller_from_spec = controller is None
        self.controller = controller or make_controller(spec.controller, dict(spec.params))
        radio = _make_radio(self.plan, self.source, settings) if self.controller.uses_radio else None
        self.task = TaskInfo(step_length=settings.step_length, success_radius=SUCCESS_RADIUS_M,
                             laser_range=settings.lidar.max_range, robot_radius=settings.motion.robot_radius,
                             calibration=radio.calibration if radio else None)
        self.controller.reset(self.task, self.streams["controller"])
        if self.controller.privileged:
            self.controller.bind_world(self.plan, self.source, radio=model_config(settings))
        self.scene = Scene(self.plan, self.start, settings.sim)
        try:
            self.loop = _Loop(self.scene, self.plan, self.source, self.start, self.controller, radio, settings,
                              self.streams, log)
        except BaseException:
            self.scene.close()
            raise
        self.reason: str | None = None

    def observe(self):
        """Drive until the robot is ready for a decision and return what it senses there, or
        ``None`` when the trial has ended (``reason`` says why)."""
        if self.reason is None:
            self.reason = self.loop.drive()
        return None if self.reason is not None else self.loop.observe()

    @property
    def observation(self):
        """The latest observation (the one the next decision answers)."""
        return self.loop.obs

    @property
    def path_length(self) -> float:
        """The path the robot has driven so far (m)."""
        return self.loop.path_length

    @property
    def initial_distance(self) -> float:
        """The robot-source distance at the start (m)."""
        return self.loop.initial_distance

    def act(self, decision, decide_seconds: float = 0.0) -> None:
        """Start the step ``decision`` asks for (the observation it answers is the latest)."""
        if self.reason is not None:
            raise RuntimeError("the trial has ended")
        if not isinstance(decision, Decision):
            name = self.spec.controller if self.controller_from_spec else self.controller.name
            got = "None" if decision is None else f"a {type(decision).__name__}"
            raise InputError(f"controller '{name}': decide() returned {got}: expected an "
                             "ffs_bullet.observation.Decision")
        self.reason = self.loop.act(decision, decide_seconds)

    def final_observation(self):
        """What the robot senses where the trial ended (an environment's last observation; the
        result is fixed by then, so these draws change nothing of it)."""
        if self.reason is None:
            raise RuntimeError("the trial has not ended")
        return self.loop.observe()

    def result(self) -> TrialResult:
        """The trial's result once it has ended (the controller's diagnosis included)."""
        if self.reason is None:
            raise RuntimeError("the trial has not ended")
        reason, info = self.reason, self.loop.info
        info.update(self.controller.diagnose(self.source.position))
        if reason != "success" and info.get("source_discarded"):
            info["failure"] = reason
            reason = "source_discarded"
        return self.loop.result(reason, self.spec, self.start, self.wall_start, self.geodesic)

    def close(self) -> None:
        self.scene.close()

    def __enter__(self) -> TrialSession:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _make_estimator(settings: TrialSettings, scene, start, rng, faults):
    """The trial's pose estimator, with the pose faults where they act: on the simulator's pose
    for ``truth``, at the wheel encoders otherwise (:meth:`FaultSpec.wheel_faults`)."""
    if faults is None:
        return make_estimator(settings.localization, scene, start, rng)
    if settings.localization.mode == "truth":
        return make_estimator(settings.localization, scene, start, rng,
                              perturb=lambda pose: faults.pose(pose, scene.time))
    return make_estimator(settings.localization, scene, start, rng,
                          wheel_faults=faults.spec.wheel_faults(settings.motion.max_speed))


def prepare_controllers(specs, settings: TrialSettings) -> None:
    """Have each privileged controller of ``specs`` build, once per world, source and parameters,
    what its trials share (:meth:`~ffs_bullet.controllers.Controller.prepare`), in this process."""
    done = set()
    for spec in specs:
        key = (spec.world, spec.source, spec.controller, spec.params)
        if key in done or not controller_class(spec.controller).privileged:
            continue
        done.add(key)
        plan = load_world(spec.world)
        make_controller(spec.controller, dict(spec.params)).prepare(plan, plan.source(spec.source),
                                                                   model_config(settings))


def model_config(settings: TrialSettings):
    """The configuration of the image model the trial's readings come from (its defaults when
    unset); None when they come from elsewhere (a survey, or another radio engine)."""
    from ..radio import RadioConfig

    return None if settings.survey or settings.radio_engine != "image" else settings.radio or RadioConfig()


def _make_radio(plan, source, settings: TrialSettings):
    from ..radio import RadioConfig, make_radio_sensor

    return make_radio_sensor(plan, source, settings.radio or RadioConfig(), survey=settings.survey,
                             engine=settings.radio_engine, engine_cfg=settings.sionna)


class _Loop:
    """The closed loop of one trial; owns nothing but bookkeeping (the scene owns the physics)."""

    def __init__(self, scene, plan, source, start, controller, radio, settings, streams, log):
        self.scene, self.plan, self.source = scene, plan, source
        self.controller, self.radio, self.settings = controller, radio, settings
        self.laser_rng, self.radio_rng, self.fault_rng = streams["laser"], streams["radio"], streams["faults"]
        self.log = log
        self.lidar = Lidar(scene, settings.lidar)
        self.driver = StepDriver(settings.motion)
        self.robot = scene.robot
        self.goal = np.array(source.position)
        x, y, _ = scene.pose()
        self.initial_distance = math.hypot(x - self.goal[0], y - self.goal[1])
        self.max_travel = settings.budget.max_travel(self.initial_distance)
        self.max_time = self.max_travel / settings.budget.min_mean_speed
        self.max_decisions = int(settings.budget.decisions_per_metre * self.max_travel) + 10
        self.path_length = 0.0
        self.decisions = 0
        self.decide_seconds: list[float] = []
        self.points = np.empty((0, 2))
        self.info: dict = {}
        self.faults = None
        if settings.faults is not None and settings.faults.active:
            self.faults = settings.faults.start(scene, plan, self.fault_rng, (x, y), self.goal)
        self.estimator = _make_estimator(settings, scene, start, streams["localization"], self.faults)
        cfg = settings.sim
        self.dt = 1.0 / cfg.control_hz
        self.scan_every = max(1, round(cfg.control_hz / settings.laser_hz))
        self.rss_every = round(cfg.control_hz / settings.rss_hz) if settings.rss_hz and radio else 0
        self.trail_xy: list = []
        self.trail_taken: list = []
        self.true = scene.pose()
        self.anchor, self.anchor_time, self.roam = self.true[:2], 0.0, 0.0
        self.tick = 0
        self.believed = self.estimator.pose
        self.pose_errors: list[tuple[float, float]] = []
        self.obs = None

    def take_rss(self):
        """Take the antenna's readings here (completed by :meth:`complete_rss`; the model's power
        is evaluated for all the readings of a decision at once)."""
        taken = self.radio.take(self.scene.antenna_position(), self.radio_rng)
        n = self.radio.cfg.readings_per_position
        return taken, self.faults.rss_draw(n, self.radio_rng) if self.faults else None

    def complete_rss(self, taken: list) -> np.ndarray:
        """The readings (dBm, (n, readings_per_position)) of :meth:`take_rss`, through the RSS faults."""
        readings = self.radio.complete([reading for reading, _ in taken])
        if self.faults:
            readings = np.array([self.faults.rss_apply(r, draw) for r, (_, draw) in zip(readings, taken)])
        return readings

    def scan(self, max_range: float):
        """A scan as far as ``max_range`` (m) or the estimator looks, placed at the believed pose
        (which the estimator may correct by it); its returns within the motion layer's reach do
        not depend on how far it goes (see :meth:`Lidar.scan`)."""
        reach = max(max_range, self.estimator.scan_reach)
        scan = self.lidar.scan(self.laser_rng, self.believed, reach, near=OBSTACLE_SCAN_RANGE_M)
        if self.faults:
            scan = self.faults.scan(scan)
        scan = self.estimator.correct(scan)
        self.believed = scan.origin
        self.points = scan.hit_points()
        return scan

    def drive(self) -> str | None:
        """Run control ticks until the motion layer has finished its step; the reason if the
        trial ends first (checked before every tick), else ``None``."""
        while True:
            reason = self._ended()
            if reason:
                return reason
            if not self.driver.active:
                return "decision_budget" if self.decisions >= self.max_decisions else None
            if self.tick % self.scan_every == 0:
                self.scan(OBSTACLE_SCAN_RANGE_M)
            if self.rss_every and self.tick % self.rss_every == 0:
                self.trail_xy.append(self.believed[:2])
                self.trail_taken.append(self.take_rss())
            self._tick(self.believed)

    def observe(self):
        """Sense at a decision: a scan as far as the controller looks, the readings here and the
        trail read while driving."""
        from ..observation import Observation

        scan = self.scan(max(self.controller.scan_reach(), OBSTACLE_SCAN_RANGE_M))
        believed = self.believed
        if self.radio is not None:
            readings = self.complete_rss(self.trail_taken + [self.take_rss()])
            rss, trail = readings[-1], readings[:-1]
        else:
            rss, trail = np.empty(0), np.empty((0, 0))
        self.obs = Observation(time=self.scene.time, step=self.decisions, pose=believed, scan=scan, rss=rss,
                               trail_positions=np.array(self.trail_xy).reshape(-1, 2), trail_rss=trail)
        self.trail_xy, self.trail_taken = [], []
        return self.obs

    def act(self, decision, decide_seconds: float) -> str | None:
        """Start the step of ``decision`` (the answer to the latest observation) and run its
        first tick; the reason if the decision ends the trial."""
        obs = self.obs
        self.decide_seconds.append(decide_seconds)
        self.decisions += 1
        if self.log is not None:
            self.log.decision(obs, decision, self.controller)
        if decision.done:
            self.info.update(decision.info)
            return decision.reason or "controller_done"
        self.driver.start(decision.heading, decision.step_length, obs.pose, odometry=self.estimator.odometry())
        self._tick(obs.pose)
        return None

    def _ended(self) -> str | None:
        """Success or an exhausted budget at the current true pose, else ``None``."""
        true = self.true
        if math.hypot(true[0] - self.goal[0], true[1] - self.goal[1]) < SUCCESS_RADIUS_M:
            return "success"
        if self.path_length > self.max_travel:
            return "travel_budget"
        if self.scene.time > self.max_time:
            return "time_budget"
        budget = self.settings.budget
        if self.scene.time - self.anchor_time > budget.stuck_time:
            if self.roam < budget.stuck_radius:
                return "stuck"
            self.anchor, self.anchor_time, self.roam = true[:2], self.scene.time, 0.0
        return None

    def _tick(self, believed) -> None:
        """One control period: the motion layer's command, the physics, the pose estimate, the
        bookkeeping."""
        motion, cfg = self.settings.motion, self.settings.sim
        r, b = self.robot.wheel_radius, self.robot.wheel_separation
        v, w = self.driver.update(believed, self.points, self.dt, odometry=self.estimator.odometry())
        v, w = limit_command(v, w, motion.max_speed, motion.max_turn_rate, cfg.wheel_max_speed, r, b)
        left, right = wheel_speeds(v, w, r, b)
        self.scene.set_wheel_speeds(left, right)
        if self.faults:
            self.faults.tick(self.scene.time)
        self.scene.step()
        self.tick += 1
        last, true = self.true, self.scene.pose()
        self.path_length += math.hypot(true[0] - last[0], true[1] - last[1])
        self.roam = max(self.roam, math.dist(true[:2], self.anchor))
        self.true = true
        est = self.believed = self.estimator.tick()
        self.pose_errors.append((math.hypot(est[0] - true[0], est[1] - true[1]),
                                 abs(wrap_angle(est[2] - true[2]))))
        if self.log is not None:
            self.log.tick(self.scene.time, true, v, w, left, right, est)

    def result(self, reason: str, spec: TrialSpec, start, wall_start: float, geodesic: float) -> TrialResult:
        x, y, yaw = self.scene.pose()
        d0 = self.initial_distance
        final = math.hypot(x - self.goal[0], y - self.goal[1])
        faults = self.faults.summary() if self.faults else {}
        errors = np.array(self.pose_errors).reshape(-1, 2)
        position, heading = (np.percentile(errors, [50, 95, 100], axis=0) if len(errors) else np.zeros((3, 2))).T
        summary = self.estimator.summary()
        if summary:
            self.info["estimator"] = summary
        if self.decide_seconds:
            self.info["decision_ms_median"] = 1000.0 * float(np.median(self.decide_seconds))
            self.info["decision_ms_max"] = 1000.0 * float(np.max(self.decide_seconds))
        return TrialResult(
            success=reason == "success", reason=reason, path_length_m=self.path_length, initial_distance_m=d0,
            cost_indicator=(self.path_length + final) / d0 if d0 > 0 else math.nan, sim_time_s=self.scene.time,
            wall_time_s=time.perf_counter() - wall_start, steps=self.decisions, collisions=self.scene.collisions,
            final_pose=[x, y, yaw], start=list(start), world=self.plan.name, source=self.source.name,
            controller=self.controller.name, seed=spec.seed, trial=spec.trial,
            final_distance_m=final, geodesic_m=geodesic,
            spl=success_weighted(reason == "success", self.path_length, geodesic), localization=self.estimator.mode,
            pose_error_m={"p50": float(position[0]), "p95": float(position[1]), "max": float(position[2])},
            heading_error_rad={"p95": float(heading[1])}, faults=faults, info=self.info)

