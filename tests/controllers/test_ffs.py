"""FFS as a whole: the discarded area respects walls (paper Fig. 4) and the closed loop works."""

import math

import numpy as np

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.controllers.ffs.controller import in_sorted
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.mapping import synthetic_scan
from ffs_bullet.observation import Calibration, Observation

# An L-shaped corridor 2 m wide: legs x in [0, 10] x y in [0, 2] and x in [8, 10] x y in [2, 8].
FACES = np.array([[0, 0, 10, 0], [10, 0, 10, 8], [10, 8, 8, 8], [8, 8, 8, 2], [8, 2, 0, 2], [0, 2, 0, 0]], float)


def ffs_after_one_scan(pose, rss_dbm, p0_dbm=-35.9, **params):
    ffs = make_controller("ffs", params)
    ffs.reset(TaskInfo(calibration=Calibration(p0_dbm)), np.random.default_rng(0))
    obs = Observation(time=0.0, step=0, pose=pose, scan=synthetic_scan(FACES, pose), rss=np.full(10, rss_dbm))
    return ffs, ffs.decide(obs)


def test_discarded_area_stops_at_walls():
    # Weak RSS: d_hat = sqrt(0.35 * 10^((-35.9 + 70) / 10)) = 30 m, so everything seen in line of sight goes
    # (the robot sees the whole L: with nothing left, restart would forget D at once).
    ffs, decision = ffs_after_one_scan((9.0, 1.0, 0.0), -70.0, restart=False)
    assert decision.done and decision.reason == "all_discarded"
    centres, ids = ffs.map.detected_cells(ffs.params.cell_size)
    gone = in_sorted(ids, ffs.discarded)
    assert gone.any()
    # every discarded cell is in the robot's line of sight: none behind the inner corner (8, 2)
    seen = ffs.map.visible_from(np.array([9.0, 1.0]), centres[gone])
    assert seen.all()
    # and cells up the vertical leg that the corner hides from (1, 1) would survive a robot there
    ffs2, _ = ffs_after_one_scan((1.0, 1.0, 0.0), -70.0, restart=False)
    c2, i2 = ffs2.map.detected_cells(ffs2.params.cell_size)
    assert not in_sorted(i2[c2[:, 1] > 3.0], ffs2.discarded).any()


def test_cells_a_refined_wall_line_cuts_are_still_seen():
    """S_k keeps what earlier scans saw while the fused wall line moves as scans refine it: here
    the east wall is first seen 4 mm beyond the centres of the last column of cells (x = 6.1 m)
    and then 2 mm short of them. Those cells are seen all the same (their near side is in line
    of sight), so with weak RSS the whole room goes to D; testing only the centres would leave
    the column as candidates the robot can neither see nor reach. (Walls at an angle to the grid
    leave such cells all along them.)"""
    def room(east):
        corners = np.array([[0, 0], [east, 0], [east, 4], [0, 4]], float)
        return np.hstack([corners, np.roll(corners, -1, axis=0)])

    ffs = make_controller("ffs", {"restart": False})
    ffs.reset(TaskInfo(calibration=Calibration(-35.9)), np.random.default_rng(0))
    # strong RSS (d_hat 0.6 m) while the wall is mapped, then weak (d_hat 30 m) 3 m away
    for k, (east, x, y, rss) in enumerate([(6.104, 1.5, 1.0, -36.0), (6.097, 1.5, 1.5, -36.0),
                                           (6.097, 1.5, 2.0, -36.0), (6.097, 1.5, 2.5, -36.0),
                                           (6.097, 4.5, 2.0, -70.0)]):
        pose = (x, y, 0.0)
        decision = ffs.decide(Observation(time=float(k), step=k, pose=pose, scan=synthetic_scan(room(east), pose),
                                          rss=np.full(10, rss)))
    east_line = ffs.map.lines[np.argmax(ffs.map.lines[:, [0, 2]].min(axis=1))]
    assert 6.097 < east_line[0] < 6.1 and 6.097 < east_line[2] < 6.1
    centres, ids = ffs.map.detected_cells(ffs.params.cell_size)
    assert np.isclose(centres[:, 0].max(), 6.1) and decision.reason == "all_discarded"
    assert len(ffs.discarded) == len(ids)


def test_restart_forgets_the_discarded_area_when_nothing_is_left():
    ffs, decision = ffs_after_one_scan((9.0, 1.0, 0.0), -70.0)
    assert not decision.done and ffs.restarts == 1 and len(ffs.discarded) == 0


def test_strong_rss_discards_only_a_small_disc():
    # P* = P0: d_hat = sqrt(0.35) * 1 m = 0.59 m
    ffs, decision = ffs_after_one_scan((5.0, 1.0, 0.0), -35.9)
    assert math.isclose(decision.info["d_hat"], math.sqrt(0.35), rel_tol=1e-6)
    centres, ids = ffs.map.detected_cells(ffs.params.cell_size)
    gone = centres[in_sorted(ids, ffs.discarded)]
    assert len(gone) and (np.hypot(*(gone - (5.0, 1.0)).T) < math.sqrt(0.35)).all()
    assert not decision.done and decision.step_length == ffs.params.step_length


def decide_in_place(ffs, pose, times):
    """The controller's decisions when the robot stays at one pose for ``times`` decisions."""
    return [ffs.decide(Observation(time=float(k), step=k, pose=pose, scan=synthetic_scan(FACES, pose),
                                   rss=np.full(10, -50.0))) for k in range(times)]


def test_looping_ends_the_trial_unless_the_kick_is_on():
    pose = (5.0, 1.0, 0.0)
    ffs, _ = ffs_after_one_scan(pose, -50.0)
    decisions = decide_in_place(ffs, pose, ffs.params.loop_visits - 1)
    assert decisions[-1].done and decisions[-1].reason == "looping"
    assert not any(d.done for d in decisions[:-1])

    # with the kick: three random steps instead, the visits are forgotten, and the search goes on
    kicker, _ = ffs_after_one_scan(pose, -50.0, random_kick=True, kick_steps=3)
    decisions = decide_in_place(kicker, pose, kicker.params.loop_visits + 3)
    modes = [d.mode for d in decisions]
    first = kicker.params.loop_visits - 2
    assert modes[first:first + 3] == ["kick"] * 3 and "kick" not in modes[:first] + modes[first + 3:]
    assert kicker.kicks == 1 and not any(d.done for d in decisions)
    kicked = decisions[first:first + 3]
    assert len({d.heading for d in kicked}) == 3 and all(d.step_length == kicker.params.step_length for d in kicked)


def test_in_sorted():
    assert in_sorted(np.array([0, 1, 5, 9, 10]), np.array([1, 4, 9])).tolist() == [False, True, False, True, False]
    assert not in_sorted(np.array([3]), np.empty(0, np.int64)).any()


def test_closed_loop_ffs_finds_the_source_in_the_corridor():
    result = run_trial(TrialSpec(world="corridor", source="A", controller="ffs", seed=3, start=(4.0, 1.0)))
    assert result.success, result.reason
    assert result.cost_indicator < 3.0
    assert result.info["decision_ms_median"] > 0
