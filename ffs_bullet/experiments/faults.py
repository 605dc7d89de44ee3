"""Fault injection: sensors that misbehave, wheels that slip and passages that close for a while.

A :class:`FaultSpec` (YAML or ``--fault NAME=VALUE``) is frozen and validated; the trial runner
calls :meth:`FaultSpec.start` once per trial with the trial's fault stream, and the returned
:class:`ActiveFaults` filters every pose, scan and RSS reading and counts what it did. All
randomness comes from that stream (the RSS faults from the radio's, which the runner passes),
so faults are reproducible under the trial's seed.

Rates are probabilities per beam or per reading; distances in m, angles in rad, times in s.

The pose faults act where the pose comes from (the trial's ``localization``): with ``truth`` they
corrupt the simulator's pose, a noisy pose sensor (``pose_noise`` / ``pose_yaw_noise`` sigmas in
m and rad at every tick, ``pose_drift`` a drift of the position in m/s); with ``odometry`` and
``scan-matching`` they act at the wheel encoders (:meth:`FaultSpec.wheel_faults`): random
errors of the wheels' travel of ``pose_noise`` m and ``pose_yaw_noise`` rad of heading per
square-root metre rolled, and a left encoder that reads long by ``pose_drift`` over the cruise
speed (so the position drifts about ``pose_drift`` m/s while the robot cruises). ``wheel_slip``
lowers the left wheel's friction in the physics whatever the localization; the odometry then
drifts by itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from ..config import Reader, check_number, load_yaml
from ..errors import InputError
from ..localization import WheelFaults
from ..observation import LaserScan


@dataclass(frozen=True)
class FaultSpec:
    """What goes wrong in a trial (all off by default)."""

    laser_dropout: float = 0.0  # share of beams that return nothing
    laser_spurious: float = 0.0  # share of beams with a spurious range, uniform below the true one
    rss_dropout: float = 0.0  # share of RSS readings lost (NaN)
    rss_spike: float = 0.0  # share of RSS readings with a spike
    rss_spike_db: float = 20.0  # spike size (dB, either sign)
    pose_noise: float = 0.0  # sigma of believed-position noise (m; per square-root m rolled at the encoders)
    pose_yaw_noise: float = 0.0  # sigma of believed-heading noise (rad; per square-root m rolled at the encoders)
    pose_drift: float = 0.0  # believed position drifts this fast (m/s; at the encoders: at cruise speed)
    wheel_slip: float = 1.0  # lateral friction of the left wheel (1 = none lost)
    block_at: str = ""  # "" (none), "midpath" (halfway along the shortest path) or "x,y" (m)
    block_size: float = 1.0  # side of the blocking box (m)
    block_from: float = 5.0  # the block appears at this time (s)
    block_for: float = 30.0  # and stays this long (s)

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "block_at":
                if not isinstance(value, str):
                    raise InputError("expected '', 'midpath' or 'x,y'", key="faults.block_at")
                continue
            high = {"rss_spike_db": 100.0, "pose_noise": 5.0, "pose_yaw_noise": math.pi, "pose_drift": 1.0,
                    "block_size": 10.0, "block_from": 1e6, "block_for": 1e6}.get(f.name, 1.0)
            check_number(value, None, f"faults.{f.name}", low=0.0, high=high)
        if self.block_at not in ("", "midpath"):
            try:
                x, y = (float(v) for v in self.block_at.split(","))
            except ValueError:
                raise InputError(f"expected '', 'midpath' or 'x,y' in metres, got '{self.block_at}'",
                                 key="faults.block_at") from None
            if not (math.isfinite(x) and math.isfinite(y)):
                raise InputError("expected finite x,y", key="faults.block_at")

    @property
    def active(self) -> dict:
        """The faults that differ from 'nothing goes wrong'."""
        base = FaultSpec()
        return {f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) != getattr(base, f.name)}

    def wheel_faults(self, cruise_speed: float) -> WheelFaults:
        """The pose faults as errors of the wheel encoders, for a robot that cruises at
        ``cruise_speed`` (m/s): see the module docstring."""
        return WheelFaults(travel_noise=self.pose_noise, heading_noise=self.pose_yaw_noise,
                           left_scale=self.pose_drift / cruise_speed)

    def start(self, scene, plan, rng: np.random.Generator, start, goal) -> ActiveFaults:
        return ActiveFaults(self, scene, plan, rng, start, goal)


def parse_faults(data, source: str = "<faults>") -> FaultSpec:
    """A FaultSpec from a mapping (a YAML document or ``--fault`` pairs)."""
    if data is None:
        return FaultSpec()
    r = Reader(data, source)
    names = [f.name for f in fields(FaultSpec)]
    r.reject_unknown(names)
    values = {}
    for name in names:
        if name in r.data:
            raw = r.data[name]
            values[name] = str(raw) if name == "block_at" and raw is not None else raw
    try:
        return FaultSpec(**values)
    except InputError as exc:
        raise InputError(str(exc).split(": ", 1)[-1], source=source, key=exc.key) from None


def load_faults(path: str, overrides: list[str] | None = None) -> FaultSpec:
    """Faults from a YAML file (or none) plus ``NAME=VALUE`` overrides from the command line."""
    data = dict(load_yaml(path) or {}) if path else {}
    if path and not isinstance(data, dict):
        raise InputError("expected a mapping of fault names to values", source=path)
    for item in overrides or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise InputError(f"expected NAME=VALUE, got '{item}'", key="--fault")
        name = name.strip()
        if name == "block_at":
            data[name] = value.strip()
        else:
            try:
                data[name] = float(value)
            except ValueError:
                raise InputError(f"expected a number, got '{value}'", key=f"--fault {name}") from None
    return parse_faults(data, path or "--fault")


class ActiveFaults:
    """One trial's faults in action; counts every fault it injected for the trial's result."""

    def __init__(self, spec: FaultSpec, scene, plan, rng: np.random.Generator, start, goal):
        self.spec, self.scene, self.rng = spec, scene, rng
        self.counts = {"beams_dropped": 0, "beams_spurious": 0, "rss_dropped": 0, "rss_spiked": 0}
        angle = rng.uniform(-math.pi, math.pi)
        self.drift = spec.pose_drift * np.array([math.cos(angle), math.sin(angle)])
        if spec.wheel_slip != 1.0:
            scene.set_wheel_friction(spec.wheel_slip, 1.0)
        self.block_center = self._block_center(plan, start, goal) if spec.block_at else None
        self.block_body = None
        self.block_shown = False

    def _block_center(self, plan, start, goal):
        if self.spec.block_at != "midpath":
            return tuple(float(v) for v in self.spec.block_at.split(","))
        from ..paths import path_length, visibility_graph

        path = visibility_graph(plan).shortest_path(tuple(start[:2]), tuple(goal))
        if len(path) < 2:
            return None
        half = path_length(path) / 2
        seg = np.hypot(*np.diff(path, axis=0).T)
        i = int(np.searchsorted(np.cumsum(seg), half))
        before = np.cumsum(seg)[i] - seg[i]
        f = (half - before) / seg[i] if seg[i] > 0 else 0.0
        p = path[i] + f * (path[i + 1] - path[i])
        return float(p[0]), float(p[1])

    def pose(self, pose, t: float):
        s = self.spec
        x, y, yaw = pose
        if s.pose_noise or s.pose_yaw_noise:
            n = self.rng.normal(0.0, 1.0, 3)
            x, y, yaw = x + s.pose_noise * n[0], y + s.pose_noise * n[1], yaw + s.pose_yaw_noise * n[2]
        if s.pose_drift:
            x, y = x + self.drift[0] * t, y + self.drift[1] * t
        return x, y, yaw

    def scan(self, scan: LaserScan) -> LaserScan:
        s = self.spec
        if not (s.laser_dropout or s.laser_spurious):
            return scan
        n = len(scan.ranges)
        ranges, hit = scan.ranges.copy(), scan.hit.copy()
        drop = self.rng.random(n) < s.laser_dropout
        spurious = ~drop & (self.rng.random(n) < s.laser_spurious)
        short = 0.05 + self.rng.random(n) * np.maximum(ranges - 0.05, 0.0)  # uniform below the true range
        ranges[drop], hit[drop] = scan.max_range, False
        ranges[spurious], hit[spurious] = short[spurious], True
        self.counts["beams_dropped"] += int(drop.sum())
        self.counts["beams_spurious"] += int(spurious.sum())
        return replace(scan, ranges=ranges, hit=hit)

    def rss_draw(self, n: int, rng: np.random.Generator):
        """The RSS faults of ``n`` readings taken now, for :meth:`rss_apply` once the readings are
        complete: the spike added to each (dB) and which drop out; None without RSS faults. They
        come from ``rng``, the radio's own stream, so that whether a radio reads shifts none of
        the other faults' draws."""
        s = self.spec
        if not (s.rss_dropout or s.rss_spike) or n == 0:
            return None
        spike = rng.random(n) < s.rss_spike
        add = np.where(spike, s.rss_spike_db * rng.choice([-1.0, 1.0], n), 0.0)
        drop = rng.random(n) < s.rss_dropout
        self.counts["rss_spiked"] += int(spike.sum())
        self.counts["rss_dropped"] += int(drop.sum())
        return add, drop

    @staticmethod
    def rss_apply(readings: np.ndarray, draw) -> np.ndarray:
        """``readings`` (dBm) with the faults of :meth:`rss_draw` (a dropped reading is NaN)."""
        if draw is None:
            return readings
        add, drop = draw
        out = np.asarray(readings, dtype=float) + add
        out[drop] = np.nan
        return out

    def tick(self, t: float) -> None:
        """Show or remove the blocking box at its times."""
        s = self.spec
        if self.block_center is None:
            return
        due = s.block_from <= t < s.block_from + s.block_for
        if due and self.block_body is None and not self.block_shown:
            x, y, _ = self.scene.pose()
            if math.dist((x, y), self.block_center) > s.block_size / 2 * math.sqrt(2) + 0.3:
                half = s.block_size / 2
                self.block_body = self.scene.add_box(self.block_center, (half, half))
                self.block_shown = True
        elif not due and self.block_body is not None:
            self.scene.remove_body(self.block_body)
            self.block_body = None

    def summary(self) -> dict:
        out = {"spec": self.spec.active, **self.counts}
        if self.block_center is not None:
            out["block_center"] = list(self.block_center)
            out["block_shown"] = self.block_shown
        return out
