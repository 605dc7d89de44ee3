import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.experiments.recording import TrajectoryLog
from ffs_bullet.experiments.starts import start_geodesic
from ffs_bullet.experiments.trial import Budget, TrialSession, TrialSettings, TrialSpec, run_trial
from ffs_bullet.world import SUCCESS_RADIUS_M, load_world


def run_logged(spec, settings=TrialSettings()):
    log = TrajectoryLog()
    result = run_trial(spec, settings, log=log)
    return result, log.arrays()


def test_same_seed_gives_a_bit_identical_trajectory():
    spec = TrialSpec(world="steinman6", source="B", controller="oracle", seed=5, trial=2)
    a, ta = run_logged(spec)
    b, tb = run_logged(spec)
    assert a.final_pose == b.final_pose and a.path_length_m == b.path_length_m
    for k in ta:
        assert np.array_equal(ta[k], tb[k]), k


def test_different_trials_start_elsewhere_and_starts_do_not_depend_on_the_controller():
    short = TrialSettings(budget=Budget(travel_factor=0.05, min_travel=1.0))  # the start is all we look at
    starts = {(c, t): run_trial(TrialSpec(world="steinman6", source="B", controller=c, seed=5, trial=t), short).start
              for c in ("oracle", "gacrw", "ffs") for t in (0, 1)}
    for t in (0, 1):
        assert starts["oracle", t] == starts["gacrw", t] == starts["ffs", t]
    assert starts["oracle", 0][:2] != starts["oracle", 1][:2]


def test_decision_timings_are_the_median_and_max_of_the_decide_calls_in_ms(monkeypatch):
    import ffs_bullet.experiments.trial as trial_module

    class Clock:
        """A clock that advances 2 ms each time it is read: a decide() call, bracketed by two
        readings, takes exactly 2 ms."""

        def __init__(self):
            self.now = 0.0

        def perf_counter(self):
            self.now += 0.002
            return self.now

    monkeypatch.setattr(trial_module, "time", Clock())
    result = run_trial(TrialSpec(world="corridor", source="B", controller="oracle", seed=1))
    assert result.success and result.steps > 5
    assert result.info["decision_ms_median"] == pytest.approx(2.0)
    assert result.info["decision_ms_max"] == pytest.approx(2.0)


def test_fixed_start_and_budget_failure():
    spec = TrialSpec(world="corridor", source="A", controller="oracle", seed=0, start=(3.0, 1.0))
    tight = TrialSettings(budget=Budget(travel_factor=0.05, min_travel=2.0))
    result = run_trial(spec, tight)
    assert not result.success and result.reason == "travel_budget"
    assert result.start[:2] == [3.0, 1.0]
    assert 2.0 < result.path_length_m < 2.5
    assert result.geodesic_m == pytest.approx(26.0 - 3.0 - SUCCESS_RADIUS_M, abs=1e-6) and result.spl == 0.0


def test_the_geodesic_is_the_straight_corridor_distance_to_the_success_radius():
    plan = load_world("corridor")
    b = plan.source("B")  # at (15, 1) in a straight corridor
    assert start_geodesic(plan, b, (3.0, 1.0, 0.0)) == pytest.approx(12.0 - 0.6096, abs=1e-6)
    assert start_geodesic(plan, b, (20.0, 1.2, 2.0)) == pytest.approx(np.hypot(5.0, 0.2) - 0.6096, abs=1e-6)
    assert start_geodesic(plan, b, (15.3, 1.0, 0.0)) == 0.0  # inside the success radius


def test_a_straight_oracle_run_has_spl_near_1():
    result = run_trial(TrialSpec(world="corridor", source="B", controller="oracle", seed=0))
    assert result.success and result.geodesic_m == pytest.approx(12.0 - 0.6096, abs=1e-6)
    assert result.spl == pytest.approx(result.geodesic_m / max(result.path_length_m, result.geodesic_m))
    assert 0.98 < result.spl <= 1.0


def test_start_inside_a_wall_is_refused():
    with pytest.raises(InputError, match="inside a wall"):
        run_trial(TrialSpec(world="corridor", source="A", controller="oracle", start=(0.0, 1.0)))


def test_a_session_stepped_by_hand_is_the_trial_run_trial_runs():
    spec = TrialSpec(world="corridor", source="A", controller="ffs", seed=3, start=(4.0, 1.0))
    expected, ticks = run_logged(spec)
    log = TrajectoryLog()
    with TrialSession(spec, log=log) as session:
        decisions = 0
        obs = session.observe()
        while obs is not None:
            assert obs.step == decisions
            session.act(session.controller.decide(obs))
            decisions += 1
            obs = session.observe()
        assert session.observe() is None
        with pytest.raises(RuntimeError):
            session.act(None)
        result = session.result()
    assert decisions == expected.steps and result.reason == expected.reason
    assert result.final_pose == expected.final_pose and result.path_length_m == expected.path_length_m
    for k, v in log.arrays().items():
        assert np.array_equal(v, ticks[k]), k


def test_a_session_cannot_be_judged_before_it_ends():
    with TrialSession(TrialSpec(world="corridor", source="A", controller="oracle", seed=1)) as session:
        assert session.observe() is not None
        with pytest.raises(RuntimeError):
            session.result()


def test_a_radio_that_reads_and_a_longer_decision_scan_shift_nothing_the_robot_does():
    """The oracle reads no RSS and casts its decision scans only as far as the motion layer looks;
    the same oracle made to read RSS and scan to the full range drives the same trajectory bit for
    bit (each sensor draws from its own stream, and near returns do not depend on the reach)."""
    from ffs_bullet.controllers.oracle import OracleController

    class ReadingOracle(OracleController):
        uses_radio = True
        reads_scan = True

    spec = TrialSpec(world="office", source="A", controller="oracle", seed=2, trial=0)
    expected, ticks = run_logged(spec)
    log = TrajectoryLog()
    with TrialSession(spec, log=log, controller=ReadingOracle()) as session:
        assert session.controller.scan_reach() == 10.0
        obs = session.observe()
        assert obs.rss.size and obs.scan.max_range == 10.0
        while obs is not None:
            session.act(session.controller.decide(obs))
            obs = session.observe()
        result = session.result()
    assert result.path_length_m == expected.path_length_m and result.final_pose == expected.final_pose
    for k in ("t", "x", "y", "yaw", "v", "omega", "decision_heading", "decision_step"):
        assert np.array_equal(log.arrays()[k], ticks[k]), k
