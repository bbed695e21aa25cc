"""A table arm's planner: grasp and place poses by Drake's inverse kinematics, joint paths by OMPL under a
Drake collision checker, timed by ruckig (dissertation 5.3.2's pick-and-place, on the real kinematics).

What the planner, the table skills and the driver need to know of one arm is
a :class:`TableArm` (:data:`BAXTER` here; another arm declares its own in its model module).
The planner owns a model of its own (Drake's ``RobotDiagramBuilder``): the
robot (Baxter: :mod:`.baxter_model`), the table and bin of the world
(:mod:`groundplan.worlds.table_scene`), and the world's blocks as free
bodies placed where the robot last saw them, so a path is
checked against the table, the bin, the blocks and the robot's own torso,
head and tucked right arm (Drake's ``SceneGraphCollisionChecker``; the
arm's neighbouring links, overlapping at every pose in the URDF's collision
shapes, are filtered at the arm's home pose). A block held in the gripper is a
box added to the hand while a path carries it.

Baxter's limits (rad/s, rad/s^2, rad/s^3): velocities are the URDF's (1.5 for the
shoulder and elbow, 4.0 for the wrist), capped at :data:`SPEED_SCALE` of
them as Rethink's joint trajectory action does by default (its
``goal_speed_ratio``); accelerations 1.5 and 3.0 and jerks 10 and 20 are our
choice, below what the arm's 50 / 15 N m effort limits allow for its link
inertias, so the PD servo can follow the timed path closely.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.planning import CollisionCheckerParams, RobotDiagramBuilder, SceneGraphCollisionChecker
from pydrake.solvers import Solve

from ..planning.motion.joint_space import JointLimits, JointTrajectory, plan_joint_path, time_joint_path
from ..worlds.table_scene import add_tabletop, add_world_blocks
from .baxter_model import ARM_JOINTS, FINGER_JOINTS, FINGER_OPEN, HAND_FRAME, PAD_GAP_CLOSED, add_baxter

SPEED_SCALE = 0.6
ARM_LIMITS = JointLimits(velocity=tuple(SPEED_SCALE * v for v in (1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0)),
                         acceleration=(1.5, 1.5, 1.5, 1.5, 3.0, 3.0, 3.0),
                         jerk=(10.0, 10.0, 10.0, 10.0, 20.0, 20.0, 20.0))
X_WBASE = RigidTransform([0.0, 0.0, 0.93])
"""Baxter's base frame on its pedestal: torso height 0.93 m, facing +x."""
HOME = np.array([-0.55, -0.75, 0.0, 1.30, 0.0, 1.0, 0.0])
"""A pose above the table with the hand looking down (also the scan pose's IK seed)."""
SELF_OVERLAP = 0.005
"""The URDF's coarse cylinders of the wrist links touch at some poses the real arm reaches: robot-robot
pairs may overlap by this much (m) before they count as a collision."""


@dataclass(frozen=True, eq=False)
class TableArm:
    """One robot's arm at the table, as the planner, the skills and the driver see it (picklable: it travels to
    the planner process). ``add_model(plant, X_WBase)`` adds the robot welded at ``X_WBase`` and returns its
    model (``instance``); ``finger_signs`` turn an opening (m from closed) into each finger joint's position;
    ``held_offset`` is where a held block's centre sits along the hand frame's z; ``p_GC`` is the wrist
    camera's position in the hand frame; ``period_s`` is the arm's control period; a finger nearer than
    ``gripper_closed`` (m) to closed means the gripper has closed (on a block or on nothing)."""

    name: str
    add_model: Callable[[Any, RigidTransform], Any]
    X_WBase: RigidTransform
    arm_joints: tuple[str, ...]
    finger_joints: tuple[str, str]
    finger_signs: tuple[float, float]
    finger_open: float
    pad_gap_closed: float
    hand_frame: str
    home: tuple[float, ...]
    limits: JointLimits
    period_s: float
    self_overlap: float
    held_offset: float
    p_GC: tuple[float, float, float]
    gripper_closed: float


BAXTER = TableArm("baxter", add_baxter, X_WBASE, ARM_JOINTS, FINGER_JOINTS, (1.0, -1.0), FINGER_OPEN, PAD_GAP_CLOSED,
                  HAND_FRAME, tuple(HOME), ARM_LIMITS, 0.1, SELF_OVERLAP, -0.012, (0.0, 0.0, -0.142), 0.019)
"""Baxter's left arm, commanded at 10 Hz; its hand camera sits 0.142 m behind the gripper's endpoint along the
hand's z (the URDF: the endpoint is 0.158 m beyond the hand, the camera 0.015 m); its fingers stand 0.0208 m
from closed open, 0.0165-0.017 holding a 4 cm block."""


@dataclass(frozen=True)
class BlockObstacle:
    """Where a block is for planning: its centre in W and its yaw about z."""

    position: np.ndarray
    yaw: float


def top_down(yaw: float) -> RotationMatrix:
    """The hand's orientation with its z (along the fingers) straight down and its closing axis at ``yaw``."""
    return RotationMatrix.MakeZRotation(yaw) @ RotationMatrix.MakeXRotation(math.pi)


class ArmPlanner:
    """IK and collision-free timed joint paths for a table arm (default Baxter's left) in a table-top world."""

    def __init__(self, world, arm: TableArm = BAXTER):
        builder = RobotDiagramBuilder(time_step=0.0)
        plant = builder.plant()
        self.arm = arm
        self.model = arm.add_model(plant, arm.X_WBase)
        add_tabletop(plant, world)
        block_names = tuple(block.name for block in add_world_blocks(plant, world))
        plant.Finalize()
        self._diagram = builder.Build()
        self.plant = plant
        self.block_size = world.block_size
        self._block_starts = {n: plant.GetJointByName(n).position_start() for n in block_names}
        """Each block's free joint (named after it, :mod:`groundplan.worlds.table_scene`): [qw qx qy qz x y z]."""
        self._arm_index = [plant.GetJointByName(j).position_start() for j in arm.arm_joints]
        self._finger_index = [plant.GetJointByName(j).position_start() for j in arm.finger_joints]
        params = CollisionCheckerParams()
        params.model = self._diagram
        params.robot_model_instances = [self.model.instance]
        params.edge_step_size = 0.02
        params.env_collision_padding = 0.005
        self.checker = SceneGraphCollisionChecker(params)
        self.lower = plant.GetPositionLowerLimits()[self._arm_index]
        self.upper = plant.GetPositionUpperLimits()[self._arm_index]
        self._q = plant.GetPositions(plant.CreateDefaultContext())
        self._hand = plant.GetBodyByName(arm.hand_frame)
        self.checker.SetPaddingAllRobotRobotPairs(-arm.self_overlap)
        self._filter_self_overlaps()

    def __deepcopy__(self, memo) -> "ArmPlanner":
        """Shared, never copied: a skill's copy in a cloned Context plans with the same model and checker."""
        return self

    def _filter_self_overlaps(self) -> None:
        """Filter the robot's body pairs already in contact at the arm's home pose (overlapping URDF shapes)."""
        context = self.plant.GetMyMutableContextFromRoot(self._diagram.CreateDefaultContext())
        self.plant.SetPositions(context, self.full(np.array(self.arm.home), {}))
        query = self.plant.get_geometry_query_input_port().Eval(context)
        inspector = query.inspector()
        for pair in query.ComputePointPairPenetration():
            a = self.plant.GetBodyFromFrameId(inspector.GetFrameId(pair.id_A))
            b = self.plant.GetBodyFromFrameId(inspector.GetFrameId(pair.id_B))
            if self.checker.IsPartOfRobot(a) and self.checker.IsPartOfRobot(b):
                self.checker.SetCollisionFilteredBetween(a, b, True)

    # -- configurations --------------------------------------------------------------------------------
    def full(self, arm_q: np.ndarray, blocks: Mapping[str, BlockObstacle], finger: float | None = None) -> np.ndarray:
        """The planning model's positions: the arm at ``arm_q``, each finger ``finger`` m from closed (default
        open), each block where ``blocks`` puts it (others far below the table)."""
        q = self._q.copy()
        q[self._arm_index] = arm_q
        q[self._finger_index] = np.multiply(self.arm.finger_signs, self.arm.finger_open if finger is None else finger)
        for slot, (name, start) in enumerate(self._block_starts.items()):
            obstacle = blocks.get(name)
            if obstacle is None:
                q[start:start + 7] = [1, 0, 0, 0, 5.0 + 0.1 * slot, 0.0, -1.0]
                continue
            half = obstacle.yaw / 2
            q[start:start + 7] = [math.cos(half), 0, 0, math.sin(half), *obstacle.position]
        return q

    def hand_pose(self, arm_q: np.ndarray) -> RigidTransform:
        context = self.plant.CreateDefaultContext()
        self.plant.SetPositions(context, self.full(arm_q, {}))
        return self.plant.EvalBodyPoseInWorld(context, self._hand)

    def solve_ik(self, p_WG: np.ndarray, R_WG: RotationMatrix, seed_q: np.ndarray,
                 blocks: Mapping[str, BlockObstacle] | None = None, finger: float | None = None,
                 tolerance: float = 0.002, angle_tolerance: float = 0.02, attempts: int = 6) -> np.ndarray | None:
        """Collision-free arm joints (against ``blocks`` and the scene) putting the hand frame at ``p_WG`` with
        orientation ``R_WG``, nearest ``seed_q``; restarts from perturbed seeds; None if none is found."""
        ik = InverseKinematics(self.plant, self.plant.CreateDefaultContext(), with_joint_limits=True)
        hand = self.plant.GetFrameByName(self.arm.hand_frame)
        ik.AddPositionConstraint(hand, np.zeros(3), self.plant.world_frame(), p_WG - tolerance, p_WG + tolerance)
        ik.AddOrientationConstraint(self.plant.world_frame(), R_WG, hand, RotationMatrix(), angle_tolerance)
        q, prog = ik.q(), ik.get_mutable_prog()
        fixed = [i for i in range(len(self._q)) if i not in self._arm_index]
        nominal = self.full(seed_q, {})
        prog.AddBoundingBoxConstraint(nominal[fixed], nominal[fixed], q[fixed])
        prog.AddQuadraticErrorCost(np.eye(len(self._arm_index)), seed_q, q[self._arm_index])
        rng = np.random.default_rng(0)
        for attempt in range(attempts):
            guess = nominal.copy()
            if attempt:
                guess[self._arm_index] = np.clip(seed_q + rng.normal(0, 0.5, len(seed_q)), self.lower, self.upper)
            prog.SetInitialGuess(q, guess)
            result = Solve(prog)
            if not result.is_success():
                continue
            arm_q = result.GetSolution(q)[self._arm_index]
            if self.checker.CheckConfigCollisionFree(self.full(arm_q, blocks or {}, finger)):
                return arm_q
        return None

    def grasp_yaw(self, block_yaw: float, seed_q: np.ndarray) -> float:
        """Of a cube's four equivalent grasp yaws, the one that turns the wrist least from ``seed_q``'s hand."""
        R = self.hand_pose(seed_q).rotation().matrix()
        hand_yaw = math.atan2(R[1, 0], R[0, 0])
        options = [block_yaw + k * math.pi / 2 for k in range(4)]
        return min(options, key=lambda a: abs(math.remainder(a - hand_yaw, 2 * math.pi)))

    # -- paths -----------------------------------------------------------------------------------------
    def plan(self, start: np.ndarray, goal: np.ndarray, blocks: Mapping[str, BlockObstacle],
             holding: bool = False, seed: int = 0, time_limit: float = 2.0) -> JointTrajectory:
        """A timed collision-free path for the arm; ``holding`` adds a block between the fingers."""
        return time_joint_path(self.path(start, goal, blocks, holding, seed, time_limit), self.arm.limits)

    def path(self, start: np.ndarray, goal: np.ndarray, blocks: Mapping[str, BlockObstacle],
             holding: bool = False, seed: int = 0, time_limit: float = 2.0) -> np.ndarray:
        """The vertices of a collision-free path for the arm (see :meth:`plan`)."""
        group = "held"
        finger = (self.block_size - self.arm.pad_gap_closed) / 2 if holding else None
        if holding:
            self.checker.AddCollisionShapeToBody(group, self._hand, Box(*(3 * [self.block_size])),
                                                 RigidTransform([0.0, 0.0, self.arm.held_offset]))
        try:
            def valid(arm_q: np.ndarray) -> bool:
                return bool(self.checker.CheckConfigCollisionFree(self.full(arm_q, blocks, finger)))

            return plan_joint_path(start, goal, valid, self.lower, self.upper, time_limit=time_limit, seed=seed)
        finally:
            if holding:
                self.checker.RemoveAllAddedCollisionShapes(group)


def straight(start: np.ndarray, goal: np.ndarray, limits: JointLimits = ARM_LIMITS) -> JointTrajectory:
    """A timed straight joint move (an approach or retreat of a few centimetres)."""
    return time_joint_path(np.array([start, goal]), limits)


_PLANNERS: dict[tuple[str, str], ArmPlanner] = {}


def arm_planner_for(world, arm: TableArm = BAXTER) -> ArmPlanner:
    """This process's planner of ``arm`` for ``world`` (built on first use: the planner process keeps one per
    arm and world, since the Drake model cannot travel over its pipe)."""
    key = (arm.name, repr(world))
    if key not in _PLANNERS:
        _PLANNERS[key] = ArmPlanner(world, arm)
    return _PLANNERS[key]


def plan_arm_path(world, start: np.ndarray, goal: np.ndarray, blocks: Mapping[str, BlockObstacle],
                  holding: bool, seed: int, arm: TableArm = BAXTER) -> np.ndarray:
    """:meth:`ArmPlanner.path` with ``arm``'s planner of ``world``: a pure function for the planner process."""
    return arm_planner_for(world, arm).path(start, goal, blocks, holding, seed)

