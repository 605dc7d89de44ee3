"""The belief searcher as a whole: it infers the source from readings and scans alone, ends
loops with a named reason, reports its belief, and finds the source in closed loop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, controller_names, make_controller
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.mapping import segment_crossings, synthetic_scan
from ffs_bullet.observation import Calibration, Observation

# An L-shaped corridor 2 m wide: legs x in [0, 10] x y in [0, 2] and x in [8, 10] x y in [2, 8].
FACES = np.array([[0, 0, 10, 0], [10, 0, 10, 8], [10, 8, 8, 8], [8, 8, 8, 2], [8, 2, 0, 2], [0, 2, 0, 0]], float)
P0 = -35.9


def law(pose, source, exponent=2.0, wall_db=5.0):
    """Readings (dBm) of a log-distance law with the exponent and ``wall_db`` per wall face the
    straight path crosses, with a little noise that depends on the place."""
    d = math.hypot(pose[0] - source[0], pose[1] - source[1])
    walls = segment_crossings(np.array([pose[:2]]), np.array([source]), FACES)[0]
    rng = np.random.default_rng(int(1000 * (pose[0] + 3 * pose[1])))
    return P0 - 10 * exponent * math.log10(math.hypot(d, 0.5)) - wall_db * walls + rng.normal(0, 1.0, 10)


def fresh(**params):
    c = make_controller("bayes", params)
    c.reset(TaskInfo(calibration=Calibration(P0)), np.random.default_rng(0))
    return c


def observe(c, poses, source, start=0):
    decisions = []
    for k, pose in enumerate(poses):
        decisions.append(c.decide(Observation(time=float(start + k), step=start + k, pose=pose,
                                              scan=synthetic_scan(FACES, pose), rss=law(pose, source))))
    return decisions


def test_registered_with_validated_parameters():
    assert "bayes" in controller_names()
    assert make_controller("bayes", {"commit_mass": "0.4"}).params.commit_mass == 0.4
    with pytest.raises(InputError, match="exponent_max"):
        make_controller("bayes", {"exponent_min": 2.4, "exponent_max": 1.6})
    with pytest.raises(InputError, match="did you mean"):
        make_controller("bayes", {"comit_mass": 0.4})
    with pytest.raises(InputError, match="calibration"):
        make_controller("bayes").reset(TaskInfo(), np.random.default_rng(0))


def test_the_belief_gathers_on_the_source_from_readings_and_scans_alone():
    """Walking the horizontal leg toward the corner while the readings grow: of the belief in the
    corridor the robot has seen, most is within 1.5 m of the source up the vertical leg, hardly
    any is left in the leg it walked, and the planned target is up the vertical leg too (the rest
    of the belief is in unseen space beyond the walls, which a corridor seen from one leg leaves)."""
    source = (9.0, 6.0)
    c = fresh()
    poses = [(x, 1.0, 0.0) for x in np.arange(1.0, 9.01, 0.5)]
    decisions = observe(c, poses, source)
    w = c.window
    x, y = w.centres.T
    corridor = ((x > 0) & (x < 10) & (y > 0) & (y < 2)) | ((x > 8) & (x < 10) & (y > 2) & (y < 8))
    near = np.hypot(x - source[0], y - source[1]) < 1.5
    assert c.belief[corridor & near].sum() > 0.5 * c.belief[corridor].sum()
    assert c.belief[corridor & (y < 2)].sum() < 0.01
    target = decisions[-1].target
    assert target is not None and 8 < target[0] < 10 and target[1] > 3
    snap = c.snapshot()
    assert snap["belief"].shape == w.shape and snap["belief"].sum() == pytest.approx(1.0, abs=1e-3)
    assert {"origin", "cell_size", "lines", "target", "mode", "path", "entropy", "capture"} <= set(snap)
    report = c.diagnose(source)
    within = np.hypot(x - source[0], y - source[1]) <= 0.6096
    assert report["belief_at_source"] == pytest.approx(c.belief[within].sum()) and report["observations"] == len(poses)


def test_the_same_readings_give_the_same_decisions():
    poses = [(x, 1.0, 0.0) for x in np.arange(1.0, 5.01, 0.5)]
    a = observe(fresh(), poses, (9.0, 6.0))
    b = observe(fresh(), poses, (9.0, 6.0))
    assert [(d.heading, d.step_length, d.target, d.mode) for d in a] == [(d.heading, d.step_length, d.target, d.mode)
                                                                          for d in b]


def test_looping_ends_the_trial_after_max_loops():
    c = fresh(loop_visits=3, max_loops=2)
    pose = (3.0, 1.0, 0.0)
    decisions = observe(c, [pose] * 6, (9.0, 6.0))
    assert [d.done for d in decisions] == [False] * 5 + [True]
    assert decisions[-1].reason == "looping" and c.loops == 2 and c.given_up_count >= 1


def test_closed_loop_finds_the_source_in_the_corridor():
    result = run_trial(TrialSpec(world="corridor", source="A", controller="bayes", seed=3, start=(4.0, 1.0)))
    assert result.success, result.reason
    assert result.cost_indicator < 3.0
    assert result.info["observations"] == result.steps


def test_seen_walls_are_left_out_when_they_leave_the_belief_no_cell(monkeypatch):
    """Seen walls that close every cell (as a wall seen across an opening can close a way) leave
    the prior no cell even after the visited places are forgotten: the searcher goes on with the
    lines alone for the rest of the trial instead of ending with ``belief_empty``."""
    import ffs_bullet.controllers.bayes.grid as grid

    poses = [(x, 1.0, 0.0) for x in np.arange(1.0, 3.01, 0.5)]
    kept = fresh()
    assert not any(d.done for d in observe(kept, poses, (9.0, 6.0))) and kept.seen_walls
    monkeypatch.setattr(grid, "surface_cells", lambda window, line_map, slack: np.ones(window.count, dtype=bool))
    c = fresh()
    decisions = observe(c, poses, (9.0, 6.0))
    assert not any(d.done for d in decisions) and not c.seen_walls
    assert c.restarts == 1 and c.diagnose((9.0, 6.0))["seen_walls"] is False


@pytest.mark.parametrize("share, mode", [(0.9, "cover"), (0.0, "explore")])
def test_a_belief_concentrated_below_the_commit_mass_is_toured(share, mode):
    """A belief spread evenly over 5 x 4 cells of 0.4 m up the vertical leg (the leg's width by
    1.6 m; the success radius holds 3 x 3 cells, so no place holds more than 9/20 of it, below
    ``commit_mass``): with ``cover_share`` the robot heads for the block's nearest row, y = 5.4 m,
    instead of exploring."""
    c = fresh(cover_share=share)
    poses = [(x, 1.0, 0.0) for x in np.arange(1.0, 9.01, 0.5)]
    observe(c, poses, (9.0, 6.0))
    w = c.window
    x, y = w.centres.T
    block = (np.abs(x - 9.0) < 1.0) & (np.abs(y - 6.0) < 0.8)
    assert block.sum() == 20
    c.belief = block / 20.0
    here = np.array(poses[-1][:2])
    layers, sight = c._layers(w, here)
    joint = np.repeat(c.belief[None] / len(c.model.exponents), len(c.model.exponents), axis=0)
    decision = c._move(here, w, layers, joint, sight)
    assert decision.mode == mode
    if mode == "cover":
        assert decision.target[1] == pytest.approx(5.4) and 8.0 < decision.target[0] < 10.0
