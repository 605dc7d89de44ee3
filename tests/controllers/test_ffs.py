"""FFS as a whole: the discarded area respects walls (paper Fig. 4) and the closed loop works."""

import math

import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.controllers.ffs.controller import in_sorted
from ffs_bullet.experiments.trial import TrialSpec, run_trial
from ffs_bullet.mapping import synthetic_scan
from ffs_bullet.observation import Calibration, Observation

# An L-shaped corridor 2 m wide: legs x in [0, 10] x y in [0, 2] and x in [8, 10] x y in [2, 8].
FACES = np.array([[0, 0, 10, 0], [10, 0, 10, 8], [10, 8, 8, 8], [8, 8, 8, 2], [8, 2, 0, 2], [0, 2, 0, 0]], float)


def fresh(name="ffs", p0_dbm=-35.9, **params):
    ffs = make_controller(name, params)
    ffs.reset(TaskInfo(calibration=Calibration(p0_dbm)), np.random.default_rng(0))
    return ffs


def at(pose, rss, step=0):
    """An observation at ``pose`` in the L corridor with ten readings of ``rss`` (dBm)."""
    return Observation(time=float(step), step=step, pose=pose, scan=synthetic_scan(FACES, pose),
                       rss=np.full(10, rss, dtype=float))


def ffs_after_one_scan(pose, rss_dbm, p0_dbm=-35.9, **params):
    ffs = fresh("ffs", p0_dbm, **params)
    return ffs, ffs.decide(at(pose, rss_dbm))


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


def test_the_gradient_is_eq7_where_the_robot_is_and_none_when_its_readings_dropped_out():
    ffs = fresh()
    ffs.decide(at((2.0, 1.0, 0.0), -50.0, 0))
    ffs.decide(at((2.5, 1.0, 0.0), -49.0, 1))
    d = ffs.decide(at((2.5, 1.5, 0.0), -47.0, 2))
    # eq. 7 at (2.5, 1.5): 3 (0.5, 0.5) / 0.5 = (3, 3) from (2, 1), plus 2 (0, 0.5) / 0.25 = (0, 4) from (2.5, 1)
    assert d.info["gradient"] == pytest.approx([3 / math.sqrt(58), 7 / math.sqrt(58)])
    # at (3, 1.5) every reading dropped out: no z_n, no gradient (not the last place's gradient)
    d = ffs.decide(at((3.0, 1.5, 0.0), np.nan, 3))
    assert d.info["gradient"] == [0.0, 0.0]


def test_readings_at_one_place_and_around_it_are_averaged_as_powers():
    # ten readings, five at -40 dBm and five at -60 dBm: 10 log10((1e-4 + 1e-6) / 2) = -42.97 dBm
    ffs = fresh()
    rss = np.array([-40.0] * 5 + [-60.0] * 5)
    d = ffs.decide(Observation(time=0.0, step=0, pose=(5.0, 1.0, 0.0), scan=synthetic_scan(FACES, (5.0, 1.0, 0.0)),
                               rss=rss))
    p_star = 10 * math.log10((1e-4 + 1e-6) / 2)
    assert d.info["d_hat"] == pytest.approx(math.sqrt(0.35) * 10 ** ((-35.9 - p_star) / 20))


def test_ffs_paper_is_ffs_with_every_addition_off():
    ours, paper = make_controller("ffs").params, make_controller("ffs-paper").params
    additions = {"commitment": 1.0, "patience": 0, "restart": False, "seen_readings": False,
                 "compensation_floor_d_hat": False, "frontier_targets": False, "targets_with_room": False,
                 "plan_paths": False}
    for name, value in vars(ours).items():
        assert getattr(paper, name) == additions.get(name, value), name
    for name, value in additions.items():
        assert getattr(ours, name) != value, name  # each addition is on in ffs
    assert make_controller("ffs-paper", {"commitment": 5}).params.commitment == 5.0


def test_with_c_empty_ffs_heads_for_a_frontier_and_the_papers_rule_follows_g():
    # From (1, 1) weak RSS discards everything seen; the vertical leg, hidden by the corner, is
    # behind compensation lines. ffs picks a target on B; the paper picks x_m from C only, and
    # with C empty the step follows G, the pull of B, toward the far end of the corridor.
    ffs, d = ffs_after_one_scan((1.0, 1.0, 0.0), -70.0, restart=False)
    assert not d.done and d.mode.startswith("frontier") and d.info["candidate_cells"] == 0
    paper = fresh("ffs-paper")
    d = paper.decide(at((1.0, 1.0, 0.0), -70.0))
    assert d.mode == "force-direction" and d.target is None and not d.done
    assert d.heading == math.atan2(*paper._last["g"][::-1]) and math.cos(d.heading) > 0.9
    # with nothing to pull (no B either: the whole L seen from its corner) the paper's search ends
    d = fresh("ffs-paper").decide(at((9.0, 1.0, 0.0), -70.0))
    assert d.done and d.reason == "all_discarded"


def test_readings_behind_a_wall_count_only_in_the_papers_rule():
    # (7.7, 1.8) and (8.2, 2.3) are 0.71 m apart, on either side of the inner corner (8, 2): the
    # wall x = 8 (y >= 2) lies between. The robot reads -80 dBm at the first, -40 dBm at the second.
    def d_hat_at_second(name):
        c = fresh(name)
        c.decide(at((7.7, 1.8, 0.0), -80.0, 0))
        return c.decide(at((8.2, 2.3, 1.57), -40.0, 1)).info["d_hat"]

    bound = lambda p_star: math.sqrt(0.35) * 10 ** ((-35.9 - p_star) / 20)  # noqa: E731
    assert d_hat_at_second("ffs") == pytest.approx(bound(-40.0))
    assert d_hat_at_second("ffs-paper") == pytest.approx(bound(10 * math.log10((1e-8 + 1e-4) / 2)))


def test_the_target_is_the_best_cell_with_room_even_beyond_the_first_batch():
    from types import SimpleNamespace

    from ffs_bullet.controllers.ffs.controller import ROOM_CHECK_BATCH

    ffs = fresh()
    n = ROOM_CHECK_BATCH + 8
    # cells along y = 0.1, 0.1 m from a wall on y = 0, scoring highest first, except the last
    # eight, which stand 1 m from the wall
    choices = np.column_stack([np.arange(n) * 0.2, np.where(np.arange(n) < n - 8, 0.1, 1.0)])
    scores = 1.0 / (1.0 + np.arange(n))
    ffs.map = SimpleNamespace(lines=np.array([[-1.0, 0.0, 100.0, 0.0]]))
    assert ffs._best_with_room(choices, scores) == n - 8
    ffs.map = SimpleNamespace(lines=np.array([[-1.0, 0.0, 100.0, 0.0], [-1.0, 1.05, 100.0, 1.05]]))
    assert ffs._best_with_room(choices, scores) == 0  # no cell has room: the best overall


def test_the_target_with_room_among_many_tied_cells_is_the_one_a_full_sort_gives():
    from types import SimpleNamespace

    ffs = fresh()
    rng = np.random.default_rng(4)
    n = 600
    choices = rng.uniform(0.0, 10.0, (n, 2))
    scores = rng.choice([0.5, 1.0, 2.0, -np.inf], n, p=[0.5, 0.3, 0.1, 0.1])  # many ties
    lines = rng.uniform(0.0, 10.0, (30, 4))
    ffs.map = SimpleNamespace(lines=lines)
    order = [k for k in np.argsort(-scores, kind="stable") if np.isfinite(scores[k])]  # best first, ties by index
    dist = np.array([min(np.hypot(*(choices[k] - closest(choices[k], s))) for s in lines) for k in range(n)])
    expected = next((k for k in order if dist[k] >= ffs.task.robot_radius), order[0])
    assert ffs._best_with_room(choices, scores) == expected


def closest(p, segment):
    """The point of ``segment`` (4,) nearest ``p`` (2,)."""
    a, b = segment[:2], segment[2:]
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return a + t * (b - a)
