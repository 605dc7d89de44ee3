"""The speed figures measure what they say: the physics-only replay is the closed loop's motion."""

import numpy as np

from ffs_bullet.experiments.bench import closed_loop_vs_physics, physics_replay, setup_seconds
from ffs_bullet.experiments.recording import TrajectoryLog
from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial


def test_the_physics_replay_drives_the_trial_again(corridor):
    settings = TrialSettings()
    log = TrajectoryLog()
    result = run_trial(TrialSpec(world="corridor", source="A", controller="oracle", seed=1), settings, log=log)
    a = log.arrays()
    commands = (corridor, tuple(result.start), a["wheel_left"], a["wheel_right"], settings)
    seconds, pose = physics_replay(*commands)
    assert seconds > 0
    assert np.array_equal(pose, result.final_pose)  # the same steps of the same scene, open loop
    assert len(a["wheel_left"]) / settings.sim.control_hz == result.sim_time_s
    # this trial never touches a wall, so on the empty floor the robot drives the same path
    assert result.collisions == 0
    assert np.allclose(physics_replay(*commands, walls=False)[1], result.final_pose, atol=1e-6)


def test_closed_loop_figures_add_up():
    figures = closed_loop_vs_physics("corridor", "oracle", ["A"], [1], TrialSettings())
    assert figures["closed_loop_rtf"] < figures["physics_rtf"]  # the loop adds sensing and control
    assert np.isclose(figures["overhead_ratio"], figures["physics_rtf"] / figures["closed_loop_rtf"])
    assert figures["physics_rtf_empty"] > 0
    assert 0 < setup_seconds("corridor", "oracle", ["A"], [1], TrialSettings()) < figures["trial_wall_s_p50"]
