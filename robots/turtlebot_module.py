"""The Turtlebot as a robot module: planar base with prongs, differential drive at 20 Hz, a 270-degree LIDAR.

Its skill table maps the Cleanup AMDP's leaf subtasks to the skills of
:mod:`.turtlebot_skills` and :mod:`.turtlebot_push`: ``agentToRegion`` to :class:`Navigate`,
``blockToRegion`` to :class:`PushBlock` and the level-0 ``gridStep`` to
:class:`GridStep`; in a corridor world, ``driveToPose`` (the symbol
planner's leaf) to :class:`Navigate` to the poses it names. Where each should end is computed from the world's
metric geometry (:class:`SkillTargets`). An ``agentToRegion`` leaf may
name rooms after its target (``agentToRegion(room_blue, room_red)``, from the
formula planner): the navigation keeps the footprint out of them, each room's
rectangle between its wall lines becoming an obstacle for OMPL
(:func:`keep_out_rectangle`). It fits any Cleanup World whose doorways are
wide enough for its body.
"""

from __future__ import annotations

import math


import numpy as np
from pydrake.math import RigidTransform

from ..planning.amdp import Invocation
from ..planning.domains.cleanup_amdp import AGENT_TO_REGION, BLOCK_TO_REGION, GRID_STEP
from ..planning.domains.corridor import BEHAVIOURS, DRIVE_TO_POSE
from ..planning.motion.occupancy import Footprint, Rectangle
from ..planning.motion.raycast import ScanModel
from ..worlds.cleanup_geometry import check_base_start, door_crossing, occupancy_map, region_centre
from ..worlds.scenario import Scenario
from .base import DemoDefaults, LidarMount, RobotModel, RobotModule, SymbolProfile, TagMount
from .skills import Observation, SkillTable
from .turtlebot import (BODY_RADIUS, LIDAR_HEIGHT, TAG_HEIGHT, TURTLEBOT_FOOTPRINT, DifferentialDriveServo,
                        add_turtlebot, set_planar_pose)
from .turtlebot_push import PushBlock
from .turtlebot_skills import BackAway, GridStep, Navigate, SkillConfig, block_obstacles

"""The leaf of a level-0 step goal (``goNorth``): one grid action, a quarter turn and a one-cell move."""
ROBOT_TAG = TagMount(tag_id=0, size=0.06, X_BT=RigidTransform([-0.058, 0.0, TAG_HEIGHT]))
"""The robot's tag: on the deck behind the LIDAR puck, 0.06 m square (clear of the puck seen from above)."""


def _yaw_candidates(yaw: float, spread: int = 2) -> list[float]:
    return [yaw + k * math.pi / 8 * sign for k in range(spread + 1) for sign in ((1,) if k == 0 else (1, -1))]


class SkillTargets:
    """Where each leaf subtask should bring the robot or the block, in W."""

    def __init__(self, world):
        self.world = world

    def region_poses(self, region: str, coming_from: str | None,
                     beside: bool = False) -> list[tuple[float, float, float]]:
        """Poses inside ``region``: through a doorway, or into a room from the doorway one stands in (``beside``:
        to either side of the way straight in, for when a block pushed in through that doorway stands there)."""
        w, doors = self.world, self.world.layout.door_at.values()
        if region in doors:
            x, y = region_centre(w, region)
            rooms = [r for r in w.layout.adjacent[region] if r != coming_from] or list(w.layout.adjacent[region])
            poses = []
            for room in rooms:
                _, _, yaw = door_crossing(w, region, room)
                poses += [(x, y, a) for a in _yaw_candidates(yaw, 1)]
            return poses
        if coming_from in doors:
            x, y, yaw = door_crossing(w, coming_from, region)
            step, side = 0.6 * w.cell_size, 0.7 * w.cell_size
            c, s = math.cos(yaw), math.sin(yaw)
            return [(x + step * c - lateral * s, y + step * s + lateral * c, a)
                    for lateral in ((side, -side) if beside else (0.0,)) for a in _yaw_candidates(yaw, 2)]
        x, y = region_centre(w, region)
        return [(x, y, k * math.pi / 4) for k in range(8)]

    def block_targets(self, block_region: str | None, region: str) -> list[tuple[float, float, float]]:
        """(x, y, push heading) for the block's centre in ``region``."""
        w, doors = self.world, self.world.layout.door_at.values()
        if region in doors:
            x, y = region_centre(w, region)
            rooms = [r for r in w.layout.adjacent[region] if r != block_region]
            return [(x, y, door_crossing(w, region, room)[2]) for room in rooms]
        if block_region in doors:
            x, y, yaw = door_crossing(w, block_region, region)
            step = 0.8 * w.cell_size
            return [(x + step * math.cos(yaw), y + step * math.sin(yaw), a) for a in _yaw_candidates(yaw, 1)]
        x, y = region_centre(w, region)
        return [(x, y, 0.0)]


def _footprint_distance(footprint: Footprint, pose, rect: Rectangle) -> float:
    """Smallest distance from ``footprint``'s covering circles at ``pose`` (x, y, yaw in W) to ``rect``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    bx, by, r = footprint.covering_columns
    points = np.column_stack([pose[0] + c * bx - s * by, pose[1] + s * bx + c * by])
    return float(np.min(rect.distance(points) - r))


def keep_out_rectangle(world, room: str, footprint: Footprint, pose, margin: float,
                       clearance: float) -> Rectangle | None:
    """``room`` as an obstacle: its rectangle between its wall lines, grown by ``margin``.

    The footprint at ``pose`` must keep the planner's ``clearance`` from it
    (else OMPL has no valid start), so the margin shrinks when the robot is
    already closer, down to the room's floor (its wall faces); None when the
    footprint is on the floor already (there is no keeping out of it then).
    """
    r, c, h = world.layout.rooms[room], world.cell_size, world.wall_thickness / 2
    bare = Rectangle((r.left + r.right) * c / 2, (r.bottom + r.top) * c / 2, 0.0, (r.right - r.left) * c / 2,
                     (r.top - r.bottom) * c / 2)
    spare = _footprint_distance(footprint, pose, bare) - clearance - 1e-3
    grow = min(margin, spare / math.sqrt(2.0)) if spare > 0 else spare  # growing a corner costs up to sqrt 2
    if grow <= -h:
        return None
    return Rectangle(bare.cx, bare.cy, 0.0, bare.half_length + grow, bare.half_width + grow)


def allowed_space(world, walls, leaf: Invocation, obs: Observation, config: SkillConfig):
    """The walls plus, for an ``agentToRegion(target, keep_out...)`` leaf, the rooms it must keep out of."""
    if leaf.node != AGENT_TO_REGION:
        return walls
    boxes = [keep_out_rectangle(world, room, TURTLEBOT_FOOTPRINT, obs.robot, config.keep_out_margin, config.margin)
             for room in leaf.args[1:]]
    return walls.with_obstacles([b for b in boxes if b is not None])


def turtlebot_skill_table(world, config: SkillConfig = SkillConfig()) -> SkillTable:
    """Leaf node name -> skill factory for the Turtlebot in ``world``."""
    walls = occupancy_map(world)
    targets = SkillTargets(world)
    block_size = {b.name: b.size for b in world.blocks}
    default_size = max(block_size.values(), default=0.11)

    def drive_to(leaf: Invocation, obs: Observation, seed: int):
        return Navigate(walls, config, seed, [tuple(pose) for pose in leaf.args], default_size)

    def navigate(leaf: Invocation, obs: Observation, seed: int):
        here = world.region_of(obs.robot[0], obs.robot[1])
        free = allowed_space(world, walls, leaf, obs, config)
        poses = targets.region_poses(leaf.args[0], here)
        around = free.with_obstacles(block_obstacles(obs.objects, default_size))
        if not any(around.is_free(TURTLEBOT_FOOTPRINT, pose, config.margin) for pose in poses):
            poses = targets.region_poses(leaf.args[0], here, beside=True)
        return Navigate(free, config, seed, poses, default_size)

    def push(leaf: Invocation, obs: Observation, seed: int):
        block, target = leaf.args
        p = obs.objects[block]
        lead_in = config.door_lead_in if target in world.layout.door_at.values() else 0.0
        return PushBlock(walls, config, seed, block, block_size.get(block, default_size),
                         targets.block_targets(world.region_of(p[0], p[1]), target), lead_in=lead_in)

    def grid_step(leaf: Invocation, obs: Observation, seed: int):
        return GridStep(walls, config, seed, leaf.args[0], world.cell_size)

    if world.kind == "corridor":
        return {DRIVE_TO_POSE: drive_to}
    return {AGENT_TO_REGION: navigate, BLOCK_TO_REGION: push, GRID_STEP: grid_step}


class TurtlebotModule(RobotModule):
    """The Turtlebot-like base of the Cleanup experiments (dissertation 3.3.3)."""

    name = "turtlebot"
    control_rate_hz = 20.0
    command_size = 2
    tag = ROBOT_TAG
    lidar = LidarMount(body="base", height=LIDAR_HEIGHT)
    footprint = TURTLEBOT_FOOTPRINT
    world_kinds = ("cleanup", "corridor")
    demo = DemoDefaults("cleanup-3room")
    symbol_profile = SymbolProfile(BEHAVIOURS, ScanModel(), min_skill_s=1.0, demonstrations=26,
                                   default_demonstrations=150,
                                   published={"symbols": 4, "translation": "52.8% +- 4.6 on 26"})
    """Dissertation 7.4: five behaviours, twist at 20 Hz, the 270-degree LIDAR at 30 Hz on the base's centre,
    symbols learned on the whole scan in metres (DBSCAN eps 4 m), skills of at least 1 s."""

    def fits(self, world) -> str | None:
        problem = super().fits(world)
        if problem is None and world.kind == "cleanup" and world.door_width < 2 * BODY_RADIUS + 0.05:
            return f"its {2 * BODY_RADIUS:.2f} m body does not pass {world.door_width:.2f} m doorways"
        return problem

    def check_start(self, world, start, margin: float = 0.0) -> str | None:
        return check_base_start(world, TURTLEBOT_FOOTPRINT, start.x, start.y, start.yaw, BODY_RADIUS, margin)

    def add_model(self, plant, scenario: Scenario) -> RobotModel:
        instance, joint = add_turtlebot(plant)
        start = scenario.start
        joint.set_default_translation([start.x, start.y])
        joint.set_default_rotation(start.yaw)
        return RobotModel(instance, "base", {"planar": joint})

    def set_start(self, plant, model: RobotModel, plant_context, x: float, y: float, yaw: float) -> None:
        set_planar_pose(model.joints["planar"], plant_context, x, y, yaw)

    def add_drivers(self, builder, plant, model: RobotModel):
        servo = builder.AddNamedSystem("servo", DifferentialDriveServo(plant, model.joints["planar"]))
        builder.Connect(plant.get_state_output_port(), servo.GetInputPort("plant_state"))
        builder.Connect(servo.GetOutputPort("generalized_force"), plant.get_applied_generalized_force_input_port())
        return servo.GetInputPort("command")

    def lidar_mounts(self, scenario: Scenario) -> dict[str, LidarMount]:
        return {"ranges": self.lidar} if scenario.lidar.enabled else {}

    def skill_table(self, scenario: Scenario) -> SkillTable:
        return turtlebot_skill_table(scenario.world_data)

    def recovery_skill(self, scenario: Scenario):
        world, config = scenario.world_data, SkillConfig()
        walls = occupancy_map(world)
        return lambda leaf, obs, seed: BackAway(allowed_space(world, walls, leaf, obs, config), config, seed)
