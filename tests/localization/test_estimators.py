"""The estimators in the physics: what they read, how close they stay, and where faults act."""

import math

import numpy as np
import pytest

from ffs_bullet.experiments.faults import FaultSpec
from ffs_bullet.experiments.recording import TrajectoryLog
from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial
from ffs_bullet.localization import EncoderConfig, LocalizationConfig, make_estimator
from ffs_bullet.motion.kinematics import wheel_speeds
from ffs_bullet.sim.scene import Scene
from ffs_bullet.world import load_world

EXACT = EncoderConfig(scale_error=0.0, track_error=0.0)


class NoTruth:
    """A scene that refuses to tell the pose: the wheel-based estimators must not need it."""

    def __init__(self, scene):
        self.scene, self.robot = scene, scene.robot

    def wheel_angles(self):
        return self.scene.wheel_angles()

    def pose(self):
        raise AssertionError("an estimator read the true pose")


def drive(scene, estimator, commands):
    r, b = scene.robot.wheel_radius, scene.robot.wheel_separation
    for v, w in commands:
        scene.set_wheel_speeds(*wheel_speeds(v, w, r, b))
        scene.step()
        estimator.tick()


@pytest.mark.parametrize("mode", ["odometry", "scan-matching"])
def test_wheel_odometry_follows_the_robot_without_reading_its_pose(mode):
    plan = load_world("corridor")
    start = (3.0, 1.0, 0.0)
    with Scene(plan, start) as scene:
        est = make_estimator(LocalizationConfig(mode=mode, encoder=EXACT), NoTruth(scene), start,
                             np.random.default_rng(0))
        ramp = [(min(0.3, 0.05 * k), 0.0) for k in range(60)] + [(0.0, min(1.0, 0.2 * k)) for k in range(30)]
        drive(scene, est, ramp)
        true = scene.pose()
    travelled = math.dist(true[:2], start[:2])
    assert travelled > 0.7
    assert math.dist(est.pose[:2], true[:2]) < 0.01 * travelled + 0.005  # the wheels roll true to 1 %
    assert abs(est.pose[2] - true[2]) < math.radians(1.0)


def test_a_scale_error_shows_in_the_distance_the_odometry_reports():
    plan = load_world("corridor")
    start = (3.0, 1.0, 0.0)
    cfg = LocalizationConfig(mode="odometry", encoder=EncoderConfig(scale_error=0.05, track_error=0.0))
    with Scene(plan, start) as scene:
        est = make_estimator(cfg, scene, start, np.random.default_rng(4))
        scale = 1 + np.random.default_rng(4).normal(0.0, 0.05, 2)
        exact = make_estimator(LocalizationConfig(mode="odometry", encoder=EXACT), scene, start,
                               np.random.default_rng(0))
        drive(scene, _Both(est, exact), [(min(0.3, 0.05 * k), 0.0) for k in range(60)])
    ds_exact = exact.pose[0] - start[0]
    assert est.travel == pytest.approx(exact.travel * scale.mean(), rel=0.02)
    assert math.hypot(est.pose[0] - start[0], est.pose[1] - start[1]) == pytest.approx(ds_exact * scale.mean(),
                                                                                      rel=0.02)


class _Both:
    def __init__(self, *estimators):
        self.estimators = estimators

    def tick(self):
        for e in self.estimators:
            e.tick()


def logged(spec, settings):
    log = TrajectoryLog()
    result = run_trial(spec, settings, log=log)
    return result, log.arrays()


def test_a_scan_matching_trial_stays_within_centimetres_and_repeats_bit_for_bit():
    spec = TrialSpec(world="corridor", source="B", controller="oracle", seed=2, start=(4.0, 1.0))
    settings = TrialSettings(localization=LocalizationConfig(mode="scan-matching"))
    a, ta = logged(spec, settings)
    b, tb = logged(spec, settings)
    assert a.success and a.localization == "scan-matching"
    err = np.hypot(ta["est_x"] - ta["x"], ta["est_y"] - ta["y"])
    assert a.pose_error_m["p95"] == pytest.approx(np.percentile(err, 95))
    assert 0 < a.pose_error_m["p95"] < 0.05 and a.heading_error_rad["p95"] < math.radians(1.0)
    assert a.info["estimator"]["accepted"] > 0.9 * a.info["estimator"]["matches"]
    for k in ta:
        assert np.array_equal(ta[k], tb[k]), k


def test_truth_is_the_simulators_pose():
    result, arrays = logged(TrialSpec(world="corridor", source="B", controller="oracle", seed=2, start=(4.0, 1.0)),
                            TrialSettings(localization=LocalizationConfig(mode="truth")))
    assert result.localization == "truth" and result.pose_error_m == {"p50": 0.0, "p95": 0.0, "max": 0.0}
    assert np.array_equal(arrays["est_x"], arrays["x"]) and np.array_equal(arrays["est_yaw"], arrays["yaw"])


def test_pose_noise_jitters_a_pose_sensor_but_only_drifts_wheel_odometry():
    spec = TrialSpec(world="corridor", source="B", controller="oracle", seed=2, start=(4.0, 1.0))
    noise = FaultSpec(pose_noise=0.05, pose_yaw_noise=0.02)
    jumps = {}
    for mode in ("truth", "odometry"):
        _, t = logged(spec, TrialSettings(faults=noise, localization=LocalizationConfig(mode=mode, encoder=EXACT)))
        est_step = np.hypot(np.diff(t["est_x"]), np.diff(t["est_y"]))
        true_step = np.hypot(np.diff(t["x"]), np.diff(t["y"]))
        jumps[mode] = np.max(np.abs(est_step - true_step))
    assert jumps["truth"] > 0.1  # 5 cm sigma on every tick
    assert jumps["odometry"] < 0.04  # 5 cm per square-root metre: 8 mm sigma on a tick of 2.5 cm


class Wheels:
    """Wheel angles (rad) set by hand, and the robot geometry the estimators read."""

    def __init__(self):
        from ffs_bullet.sim.robot import RobotSpec

        self.robot = RobotSpec.from_urdf()
        self.angles = (0.0, 0.0)

    def wheel_angles(self):
        return self.angles

    def roll(self, distance):
        step = distance / self.robot.wheel_radius
        self.angles = (self.angles[0] + step, self.angles[1] + step)


def test_scan_matching_corrects_the_odometry_and_maps_only_accepted_scans_that_moved():
    from localization.rooms import CORRIDOR, ROOM
    from ffs_bullet.mapping import synthetic_scan

    wheels, start = Wheels(), (1.0, 2.0, 0.0)
    cfg = LocalizationConfig(mode="scan-matching", encoder=EncoderConfig(scale_error=0.05, track_error=0.0))
    est = make_estimator(cfg, wheels, start, np.random.default_rng(2))

    def scan_from(faces, pose):
        return synthetic_scan(faces, pose, sigma=0.01, rng=np.random.default_rng(int(100 * pose[0])))

    est.correct(scan_from(ROOM, start))  # the first scan seeds the map at the start pose
    cells = len(est.map)
    est.correct(scan_from(ROOM, start))  # the robot has not moved: nothing new for the map
    assert len(est.map) == cells and est.accepted == 1
    true = start
    for _ in range(6):  # 30 cm a step; the encoders read 5 % wrong
        wheels.roll(0.3)
        est.tick()
        true = (true[0] + 0.3, true[1], 0.0)
        scan = est.correct(scan_from(ROOM, true))
        assert scan.origin == est.pose
        assert math.dist(est.pose[:2], true[:2]) < 0.01 and abs(est.pose[2]) < math.radians(0.3)
    dead = est.dead_reckoning  # the wheels alone
    assert math.dist(dead[:2], true[:2]) > 0.03 or abs(dead[2]) > math.radians(2.0)
    assert len(est.map) > cells and est.accepted == 7
    wheels.roll(0.3)
    before, cells = est.tick(), len(est.map)
    est.correct(scan_from(CORRIDOR, (20.0, 1.0, 0.0)))  # a scan of another place: rejected
    assert est.pose == before and len(est.map) == cells and sum(est.rejected.values()) == 1


@pytest.mark.parametrize("calibrate", [True, False])
def test_the_odometry_is_calibrated_from_the_matches_only_when_asked(calibrate):
    from localization.rooms import ROOM
    from ffs_bullet.localization import MatcherConfig
    from ffs_bullet.mapping import synthetic_scan

    wheels, start = Wheels(), (1.0, 2.0, 0.0)
    cfg = LocalizationConfig(mode="scan-matching", encoder=EncoderConfig(scale_error=0.05, track_error=0.0),
                             matcher=MatcherConfig(calibrate=calibrate))
    est = make_estimator(cfg, wheels, start, np.random.default_rng(2))
    for k in range(5):
        true = (start[0] + 0.3 * k, start[1], 0.0)
        est.correct(synthetic_scan(ROOM, true, sigma=0.01, rng=np.random.default_rng(k)))
        wheels.roll(0.3)
        est.tick()
    updates = est.calibration.updates
    assert (updates["heading"] > 0) == calibrate and (est.calibration.heading.any()) == calibrate


def test_scans_too_sparse_for_lines_seed_the_map_until_a_first_match():
    from ffs_bullet.mapping import synthetic_scan

    # A 16 m x 12 m hall seen from its middle: 360 beams hit the walls 10-14 cm apart, too
    # sparse for one scan's 5 cm cells to make lines, so no match is possible against the first.
    hall = np.array([[-8, -6, 8, -6], [8, -6, 8, 6], [8, 6, -8, 6], [-8, 6, -8, -6]], dtype=float)
    wheels, start = Wheels(), (0.0, 0.0, 0.3)
    est = make_estimator(LocalizationConfig(mode="scan-matching"), wheels, start, np.random.default_rng(1))
    true = start
    for step in range(12):
        if step:
            wheels.roll(0.06)
            est.tick()
            true = (true[0] + 0.06 * math.cos(0.3), true[1] + 0.06 * math.sin(0.3), 0.3)
        est.correct(synthetic_scan(hall, true, sigma=0.01, rng=np.random.default_rng(step)))
        if step == 1:  # the second scan found no lines: it joined the map at the prediction
            assert est.accepted == 0 and est.unmapped == 1 and est.rejected == {"few_points": 1}
    assert est.accepted >= 5 and sum(est.rejected.values()) == est.unmapped
    assert math.dist(est.pose[:2], true[:2]) < 0.03
