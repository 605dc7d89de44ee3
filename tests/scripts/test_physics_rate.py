"""scripts/physics_rate.py: the scene's default physics holds the accuracy rule on a programme."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from ffs_bullet.sim.scene import SimConfig

SCRIPT = Path(__file__).parents[2] / "scripts" / "physics_rate.py"


@pytest.fixture(scope="module")
def physics_rate():
    spec = importlib.util.spec_from_file_location("physics_rate", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_default_physics_stays_within_a_centimetre_of_the_reference(physics_rate):
    plan, commands = physics_rate.open_room(), physics_rate.command_sequence("slalom")
    ref, _ = physics_rate.drive(plan, physics_rate.REFERENCE, commands)
    ours, _ = physics_rate.drive(plan, SimConfig(), commands)
    coarse, _ = physics_rate.drive(plan, SimConfig(physics_hz=60), commands)
    # the slalom drove about 4 m; the reference itself converged (960 Hz lies within 1 mm of it)
    assert np.hypot(*(ref[-1, :2] - ref[0, :2])) > 2.0
    assert physics_rate.deviation(ours, ref)[0] < 0.01
    assert physics_rate.deviation(coarse, ref)[0] > 0.01  # the rule can fail: 60 Hz strays
