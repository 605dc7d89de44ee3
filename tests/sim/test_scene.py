import math

import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.motion.kinematics import wheel_speeds
from ffs_bullet.sim.robot import RobotSpec
from ffs_bullet.sim.scene import Scene, SimConfig


def test_robot_spec_from_urdf():
    spec = RobotSpec.from_urdf()
    assert spec.wheel_radius == pytest.approx(0.035)
    assert spec.wheel_separation == pytest.approx(0.23)
    assert spec.laser_height == pytest.approx(0.30)


def test_rates_must_divide():
    with pytest.raises(InputError, match="not a multiple"):
        SimConfig(physics_hz=100, control_hz=30)


def test_robot_drives_straight_at_the_commanded_speed(corridor):
    spec = RobotSpec.from_urdf()
    with Scene(corridor, (3.0, 1.0, 0.0)) as scene:
        for _ in range(20 * 4):  # 4 s at 0.4 m/s
            scene.set_wheel_speeds(*wheel_speeds(0.4, 0.0, spec.wheel_radius, spec.wheel_separation))
            scene.step()
        x, y, yaw = scene.pose()
    # wheels roll true (implicit cylinders): 1.6 m less a short acceleration transient
    assert x - 3.0 == pytest.approx(1.6, abs=0.03)
    assert abs(y - 1.0) < 0.01 and abs(yaw) < 0.01


def test_driving_into_a_wall_counts_one_collision(corridor):
    with Scene(corridor, (3.0, 1.0, -math.pi / 2)) as scene:
        for _ in range(60):
            scene.set_wheel_speeds(8.0, 8.0)
            scene.step()
        assert scene.collisions == 1
        assert scene.pose()[1] > 0.075 + 0.17  # the wall stopped the robot


@pytest.mark.parametrize("world", ["steinman6", "office"])
def test_every_wall_blocks_rays_and_the_robot(world):
    from ffs_bullet.world import load_world

    plan = load_world(world)
    with Scene(plan, plan.reachable().representative_point().coords[0] + (0.0,)) as scene:
        c = scene.client
        starts, ends = [], []
        for w in plan.walls:  # a ray across each wall's middle, perpendicular to it
            (mx, my), a = w.midpoint, w.angle
            nx, ny = -math.sin(a), math.cos(a)
            d = w.thickness / 2 + 0.05
            starts.append([mx - d * nx, my - d * ny, 1.0])
            ends.append([mx + d * nx, my + d * ny, 1.0])
        hits = c.rayTestBatch(starts, ends)
        missed = [i for i, h in enumerate(hits) if h[0] not in scene.wall_ids]
        assert not missed, f"walls without a body: {missed}"


def test_a_scene_without_walls_has_the_robot_alone_on_the_floor(corridor):
    w = corridor.walls[0]
    (mx, my), a = w.midpoint, w.angle
    nx, ny = -math.sin(a), math.cos(a)
    ray = ([mx - 0.3 * nx, my - 0.3 * ny, 1.0], [mx + 0.3 * nx, my + 0.3 * ny, 1.0])
    for walls, blocked in ((True, True), (False, False)):
        with Scene(corridor, (3.0, 1.0, 0.0), walls=walls) as scene:
            assert (scene.client.rayTest(*ray)[0][0] >= 0) is blocked
            assert bool(scene.wall_ids) is walls
            scene.set_wheel_speeds(8.0, 8.0)
            for _ in range(40):  # 2 s at up to 0.28 m/s
                scene.step()
            assert scene.pose()[0] > 3.4  # it drives on the floor
            assert abs(scene.link_position(scene.laser_link)[2] - scene.robot.laser_height) < 0.01
