import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, make_controller
from ffs_bullet.observation import Calibration


@pytest.mark.parametrize("name", ["gacrw", "chemotaxis", "ga", "oracle"])
def test_controllers_that_never_read_scans_look_nowhere(name):
    c = make_controller(name)
    c.reset(TaskInfo(), np.random.default_rng(0))
    assert c.scan_reach() == 0.0


def test_ffs_looks_as_far_as_the_laser_reaches():
    c = make_controller("ffs")
    c.reset(TaskInfo(laser_range=7.5, calibration=Calibration(-36.0)), np.random.default_rng(0))
    assert c.scan_reach() == 7.5


def test_tgs_looks_one_step_and_its_margin_beyond_its_front():
    c = make_controller("tgs", {"margin": 0.4})
    c.reset(TaskInfo(step_length=1.5, robot_radius=0.2), np.random.default_rng(0))
    assert c.scan_reach() == pytest.approx(1.5 + 0.2 + 0.4)
