import math

import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.controllers.ga import GAParams
from ffs_bullet.errors import InputError
from ffs_bullet.observation import Observation


def obs(x, y, z, yaw=0.0):
    return Observation(time=0.0, step=0, pose=(x, y, yaw), scan=None, rss=np.atleast_1d(np.asarray(z, float)))


def fresh(seed=0, **params):
    c = make_controller("ga", params)
    c.reset(TaskInfo(step_length=0.4), np.random.default_rng(seed))
    return c


def test_defaults_and_validation():
    p = GAParams()
    assert p.eta2 == 1.0 and p.loop_window == 16 and p.loop_radius == 1.0
    with pytest.raises(InputError, match="eta2"):
        make_controller("ga", {"eta2": 0.0})


def test_first_step_is_a_seeded_random_direction():
    headings = [fresh(seed).decide(obs(0.0, 0.0, -50.0)).heading for seed in range(200)]
    assert fresh(3).decide(obs(0, 0, -50)).heading == headings[3]
    assert len(set(headings)) == 200
    assert abs(np.mean(np.cos(headings))) < 0.15 and abs(np.mean(np.sin(headings))) < 0.15
    d = fresh().decide(obs(0, 0, -50))
    assert d.mode == "random" and d.step_length == pytest.approx(0.4)


def test_steps_along_the_eq7_gradient():
    c = fresh()
    c.decide(obs(0.0, 0.0, -50.0))
    c.decide(obs(0.5, 0.0, -49.0))
    d = c.decide(obs(0.5, 0.5, -47.0))
    # eq. 7 at (0.5, 0.5): 2 (0, 0.5) / 0.25 = (0, 4) from (0.5, 0), plus 3 (0.5, 0.5) / 0.5 = (3, 3) from (0, 0)
    assert d.mode == "gradient"
    assert d.heading == pytest.approx(math.atan2(7.0, 3.0))
    assert d.info["gradient"] == pytest.approx([3.0, 7.0])


def test_goes_back_when_the_rss_fell_without_probing():
    c = fresh(probe_spread=0.0)
    c.decide(obs(0.0, 0.0, -50.0))
    d = c.decide(obs(0.5, 0.0, -53.0))
    assert d.mode == "gradient" and abs(abs(d.heading) - math.pi) < 1e-9


def test_probes_across_a_line_of_neighbours():
    sides = set()
    for seed in range(20):
        c = fresh(seed)
        c.decide(obs(0.0, 0.0, -50.0))
        c.decide(obs(0.4, 0.0, -49.0))
        d = c.decide(obs(0.8, 0.02, -48.0))  # all three nearly on the x axis
        assert d.mode == "probe" and abs(math.cos(d.heading)) < 0.1
        sides.add(round(math.sin(d.heading)))
    assert sides == {-1, 1}


def test_no_gradient_means_a_random_step():
    c = fresh()
    c.decide(obs(0.0, 0.0, -50.0))
    assert c.decide(obs(5.0, 0.0, -40.0)).mode == "random"  # nothing within eta2
    assert c.decide(obs(5.3, 0.0, np.nan)).mode == "random"  # every reading dropped out


def test_climbs_a_smooth_field_to_its_peak_then_stops_looping():
    peak = np.array([6.0, 2.0])
    c = fresh(1)
    pos = np.array([0.0, 0.0])
    done = None
    for _ in range(300):
        d = c.decide(obs(*pos, -30 - 2.0 * np.linalg.norm(pos - peak)))
        if d.done:
            done = d
            break
        pos = pos + d.step_length * np.array([math.cos(d.heading), math.sin(d.heading)])
    assert done is not None and done.reason == "looping"
    assert np.linalg.norm(pos - peak) < 1.0


def test_a_trial_ends_looping_once_its_last_positions_converged():
    from ffs_bullet.experiments.recording import TrajectoryLog
    from ffs_bullet.experiments.trial import TrialSpec, run_trial

    log = TrajectoryLog()
    r = run_trial(TrialSpec(world="corridor", source="B", controller="ga", seed=2), log=log)
    a, p = log.arrays(), GAParams()
    pts = np.column_stack([a["decision_x"], a["decision_y"]])
    assert r.controller == "ga" and r.reason == "looping" and r.final_distance_m > 0.6096
    assert r.steps == len(pts) > p.loop_window

    def spread(window):
        return np.hypot(*(window - window.mean(axis=0)).T).max()

    # the trial ends at the first decision whose last loop_window positions lie within loop_radius
    assert spread(pts[-p.loop_window:]) <= p.loop_radius
    assert all(spread(pts[k - p.loop_window:k]) > p.loop_radius for k in range(p.loop_window, len(pts)))
