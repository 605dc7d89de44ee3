"""The one physics owner of a simulation: a DIRECT ``BulletClient`` with the walls and the robot."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..world import FloorPlan
from .bullet import BulletClient, c_output_silenced, pybullet
from .display import require_display
from .robot import RobotSpec
from .walls import wall_mesh

WALL_BODY_HEIGHT_M = 2.5
#: Bullet's collision filter group of static bodies, which do not collide with each other.
_STATIC_GROUP = 2
#: The group bit the laser sees (walls and obstacles, not the floor or the robot itself); the
#: laser's rays test only bodies in it, so they skip the robot's own links they start inside.
LASER_GROUP = 4


@dataclass(frozen=True)
class SimConfig:
    """Physics settings. Rates in Hz; torques in N m; friction coefficients are dimensionless.

    ``contact_threshold`` (m) is Bullet's contact breaking threshold: two shapes get contact
    points once closer than this and keep them until they part by more. Bullet's default of
    0.02 m keeps up to three stale points under each rolling wheel (a point stays until the
    wheel has rolled 2 cm past it), each with its normal and friction rows in the solver; at
    2 mm the robot steps about 1.5 times faster and its motion stays within 1 cm of the 480 Hz
    reference (``scripts/physics_rate.py``). A wall contact (:attr:`Scene.collisions`) is a
    contact point, so the robot touches a wall when it comes within this distance of it. Bullet
    holds the value for the whole process and reads it when a contact starts, so scenes stepped
    side by side in one process must agree on it."""

    physics_hz: int = 120
    control_hz: int = 20
    wheel_max_torque: float = 1.5
    wheel_max_speed: float = 0.7 / 0.035
    implicit_cylinder: bool = True
    solver_iterations: int = 50
    solver_residual: float = 1e-3  # the solver stops iterating once its residual is below this
    contact_threshold: float = 0.002  # m: contact points are kept while closer than this (below)
    floor_friction: float = 1.0
    gui: bool = False

    def __post_init__(self):
        for name in ("physics_hz", "control_hz"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
                raise InputError(f"expected a positive integer (Hz), got {value!r}", key=name)
        if self.physics_hz % self.control_hz:
            raise InputError(f"physics_hz {self.physics_hz} is not a multiple of control_hz {self.control_hz}",
                             key="control_hz")
        for name in ("wheel_max_torque", "wheel_max_speed", "floor_friction", "contact_threshold"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"expected a positive number, got {value!r}", key=name)

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return self.physics_hz // self.control_hz


class Scene:
    """Walls from a :class:`FloorPlan` and one URDF robot in a headless PyBullet client.

    Everything that touches PyBullet for a trial goes through this object; create one per trial
    and :meth:`close` it (or use it as a context manager). ``walls=False`` leaves the plan's
    walls out (the robot alone on the floor, for the physics-only speed figure).

    Static bodies (floor, walls, obstacles) are plain rigid bodies, not multibodies (PyBullet's
    ``useMaximalCoordinates``): the same motion, stepped about 10 % faster.
    """

    def __init__(self, plan: FloorPlan, start_pose: tuple[float, float, float], config: SimConfig = SimConfig(),
                 robot: RobotSpec | None = None, walls: bool = True):
        self.plan = plan
        self.config = config
        self.robot = robot or RobotSpec.from_urdf()
        if config.gui:
            require_display("gui=True")
        with c_output_silenced(1):  # PyBullet prints argv[0]= on connect
            self.client = BulletClient(connection_mode=pybullet.GUI if config.gui else pybullet.DIRECT)
        c = self.client
        # Bound once: BulletClient builds a new partial on every attribute access (hot path).
        self._step_simulation = c.stepSimulation
        self._contact_points = c.getContactPoints
        self._base_pose = c.getBasePositionAndOrientation
        self._motor_array = c.setJointMotorControlArray
        self._link_state = c.getLinkState
        self._joint_states = c.getJointStates
        # One stepSimulation call advances a control period in ``substeps`` physics steps: the same
        # steps as one call each (bit for bit), without a command round trip per physics step.
        c.setPhysicsEngineParameter(fixedTimeStep=1.0 / config.control_hz, numSubSteps=config.substeps,
                                    numSolverIterations=config.solver_iterations,
                                    solverResidualThreshold=config.solver_residual, deterministicOverlappingPairs=1,
                                    contactBreakingThreshold=config.contact_threshold)
        c.setGravity(0, 0, -9.81)
        plane = c.createCollisionShape(pybullet.GEOM_PLANE)
        self.floor_id = self._static_body(plane)
        c.changeDynamics(self.floor_id, -1, lateralFriction=config.floor_friction)
        self.wall_ids = self._build_walls() if walls else []
        flags = pybullet.URDF_USE_IMPLICIT_CYLINDER if config.implicit_cylinder else 0
        x, y, yaw = start_pose
        self.robot_id = c.loadURDF(self.robot.urdf, [x, y, self.robot.axle_height + 0.002],
                                   c.getQuaternionFromEuler([0, 0, yaw]), flags=flags)
        self._com_offset = tuple(c.getDynamicsInfo(self.robot_id, -1)[3][:2])
        names = {c.getJointInfo(self.robot_id, j)[1].decode(): j for j in range(c.getNumJoints(self.robot_id))}
        links = {c.getJointInfo(self.robot_id, j)[12].decode(): j for j in range(c.getNumJoints(self.robot_id))}
        self.wheel_joints = [names[self.robot.left_joint], names[self.robot.right_joint]]
        self.laser_link = links[self.robot.laser_link]
        self.antenna_link = links[self.robot.antenna_link]
        self._torques = [config.wheel_max_torque] * 2
        self.set_wheel_speeds(0.0, 0.0)
        self.time = 0.0
        self.steps = 0
        self.collisions = 0
        self._touching = False
        self.extra_bodies: list[int] = []
        for _ in range(math.ceil(0.1 * config.control_hz)):  # let the robot settle on its wheels
            c.stepSimulation()

    def _build_walls(self) -> list[int]:
        """The walls as one static body of one triangle mesh (:mod:`.walls`)."""
        c = self.client
        vertices, triangles = wall_mesh(self.plan.walls, WALL_BODY_HEIGHT_M)
        mesh = dict(vertices=vertices.tolist(), indices=triangles.ravel().tolist())
        shape = c.createCollisionShape(pybullet.GEOM_MESH, flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH, **mesh)
        visual = c.createVisualShape(pybullet.GEOM_MESH, **mesh) if self.config.gui else -1
        body = self._static_body(shape, visual)
        self._seen_by_laser(body)
        return [body]

    def _static_body(self, shape: int, visual: int = -1, **pose) -> int:
        return self.client.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, baseVisualShapeIndex=visual,
                                           useMaximalCoordinates=True, **pose)

    def _seen_by_laser(self, body: int) -> None:
        """Put a static body in the laser's filter group; it still collides as a static body."""
        self.client.setCollisionFilterGroupMask(body, -1, _STATIC_GROUP | LASER_GROUP, ~_STATIC_GROUP)

    # -- commands and stepping -------------------------------------------------------------
    def set_wheel_speeds(self, left: float, right: float) -> None:
        """Command wheel angular velocities (rad/s), clipped to the motor limit."""
        lim = self.config.wheel_max_speed
        self._motor_array(self.robot_id, self.wheel_joints, pybullet.VELOCITY_CONTROL,
                          targetVelocities=[max(-lim, min(lim, left)), max(-lim, min(lim, right))],
                          forces=self._torques)

    def set_wheel_friction(self, left: float, right: float) -> None:
        """Lateral friction coefficient of each wheel (for wheel-slip faults)."""
        for joint, mu in zip(self.wheel_joints, (left, right)):
            self.client.changeDynamics(self.robot_id, joint, lateralFriction=mu)

    def step(self) -> None:
        """Advance the physics by one control period (``substeps`` physics steps) and count new
        wall contacts."""
        self._step_simulation()
        self.steps += self.config.substeps
        self.time = self.steps / self.config.physics_hz
        contacts, robot = self._contact_points, self.robot_id
        touching = any(contacts(bodyA=robot, bodyB=b) for b in self.wall_ids) or any(
            contacts(bodyA=robot, bodyB=b) for b in self.extra_bodies)
        if touching and not self._touching:
            self.collisions += 1
        self._touching = touching

    # -- state -----------------------------------------------------------------------------
    def pose(self) -> tuple[float, float, float]:
        """True planar pose (x, y, yaw) of the base link frame, the wheel axle's midpoint (m, m, rad).
        PyBullet reports the centre of mass; the URDF's inertial offset is taken back out."""
        pos, orn = self._base_pose(self.robot_id)
        x, y, z, w = orn
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        ox, oy = self._com_offset
        c, s = math.cos(yaw), math.sin(yaw)
        return pos[0] - (c * ox - s * oy), pos[1] - (s * ox + c * oy), yaw

    def wheel_angles(self) -> tuple[float, float]:
        """The (left, right) wheel joints' measured rotation (rad, accumulated since loading;
        positive rolls forward), as of the last physics step."""
        left, right = self._joint_states(self.robot_id, self.wheel_joints)
        return left[0], right[0]

    def link_position(self, link: int) -> tuple[float, float, float]:
        """World position (m) of a link's frame, as of the last physics step."""
        return self._link_state(self.robot_id, link)[4]

    def antenna_position(self) -> np.ndarray:
        """World position (m) of the antenna link."""
        return np.array(self.link_position(self.antenna_link))

    def body_velocity(self) -> tuple[float, float]:
        """Forward speed (m/s) and yaw rate (rad/s) of the base."""
        lin, ang = self.client.getBaseVelocity(self.robot_id)
        _, _, yaw = self.pose()
        return lin[0] * math.cos(yaw) + lin[1] * math.sin(yaw), ang[2]

    def add_box(self, center: tuple[float, float], half_extents: tuple[float, float], yaw: float = 0.0) -> int:
        """A static box obstacle (e.g. a temporarily blocked passage); returns its body id."""
        c = self.client
        shape = c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[*half_extents, WALL_BODY_HEIGHT_M / 2])
        body = self._static_body(shape, basePosition=[center[0], center[1], WALL_BODY_HEIGHT_M / 2],
                                 baseOrientation=c.getQuaternionFromEuler([0, 0, yaw]))
        self._seen_by_laser(body)
        self.extra_bodies.append(body)
        return body

    def remove_body(self, body: int) -> None:
        self.client.removeBody(body)
        self.extra_bodies.remove(body)

    def close(self) -> None:
        if getattr(self, "client", None) is not None:
            self.client.disconnect()
            self.client = None

    def __enter__(self) -> Scene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
