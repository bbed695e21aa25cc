"""What each kind of world brings to the one station: its objects, its perception, its planners.

:func:`groundplan.systems.station.build_station` builds every diagram from a
robot module and the parts of the scenario's world (:func:`world_parts`):

- :class:`CleanupParts` (the Cleanup World, :mod:`groundplan.worlds.cleanup`):
  walls and planar pushable blocks; the overhead fiducial camera standing in
  for motion capture and the grid-state projection (:mod:`.state_projection`);
  the AMDP for goals and the region-product planner for formulas.
- :class:`CorridorParts` (a corridor world, :mod:`groundplan.worlds.corridor`):
  the same walls, camera and projection (the agent's continuous pose); symbol
  sequences planned region by region.
- :class:`TableParts` (the table, :mod:`groundplan.worlds.table`): the table,
  the bin and free tagged blocks parked out of sight until a person puts them
  down; the robot's wrist camera (a robot sensor) read by the table-top
  projection (:mod:`.tabletop_projection`); the standing pick-and-place
  formula planner (:mod:`.pick_place_planner`).

Each part adds its objects before the plant is finalised, sets their initial
poses in a new Context, adds the systems that turn sensors into the
``projected`` state, lists its spec planners and names the region of a point
(the executor notices the world changing under a running skill by it).
:data:`WORLD_PARTS` looks them up by the kind the world declares.
"""

from __future__ import annotations

import math
from typing import Mapping

from pydrake.math import RigidTransform, RollPitchYaw

from ..robots import robot_module
from ..robots.base import RobotModel, RobotModule
from ..robots.turtlebot import add_block, set_planar_pose
from ..worlds.cleanup_scene import add_world
from .fiducials import CameraSpec, FiducialDetector, FiducialTag
from ..planning.spec_planners.region_formula import formula_planner
from ..planning.spec_planners.goal import AmdpGoalPlanner
from ..planning.spec_planners.logical import LogicalGoalPlanner
from ..planning.spec_planners.pick_place import PickPlaceFormulaPlanner
from ..worlds.scenario import Scenario
from .robot_sensors import SENSOR_PHASE_S
from .state_projection import StateProjection, TrackedTag
from ..symbols.symbol_planner import SymbolPlanner
from .tabletop_projection import TabletopProjection
from ..worlds.table_scene import add_tabletop, add_world_blocks, park_block
from ..planning.spec_planners.base import SpecPlanner
from ..worlds.world import PlanarWorld

BLOCK_TAG_HEIGHT = 0.112
AGENT = "agent0"


def overhead_camera(world: PlanarWorld) -> CameraSpec:
    """The motion-capture stand-in: a camera above the map's centre looking straight down."""
    xmin, ymin, xmax, ymax = world.bounds
    cam = world.overhead_camera
    X_WC = RigidTransform(RollPitchYaw(math.pi, 0.0, -math.pi / 2), [(xmin + xmax) / 2, (ymin + ymax) / 2, cam.height_m])
    width, height = cam.camera.width, cam.camera.height
    return CameraSpec(X_WC=X_WC, width=width, height=height, fx=cam.focal_px, fy=cam.focal_px, cx=width / 2,
                      cy=height / 2, rate_hz=cam.camera.fps, phase_s=SENSOR_PHASE_S, position_noise_std=cam.position_noise_std,
                      yaw_noise_std=cam.yaw_noise_std)


class CleanupParts:
    """The Cleanup World's walls, pushable blocks, overhead camera, grid projection and planners."""

    def __init__(self, scenario: Scenario, seed: int = 0):
        self.scenario, self.world = scenario, scenario.world_data
        self.block_joints: dict = {}
        self.detector = None

    def add_objects(self, plant) -> None:
        add_world(plant, self.world)
        self.block_joints = {b.name: add_block(plant, b.name)[1] for b in self.world.blocks}

    def after_finalize(self, plant) -> None:
        for b in self.world.blocks:
            self.block_joints[b.name].set_default_translation([b.x, b.y])
            self.block_joints[b.name].set_default_rotation(b.yaw)

    def init_context(self, plant, plant_context) -> None:
        """Nothing to do: the defaults set after finalising are the scenario's poses."""

    def add_perception(self, builder, plant, scene_graph, robot: RobotModule, model: RobotModel,
                       sensors: Mapping, seed: int):
        """The overhead camera's detections (exported) and the grid projection; returns the projection. A robot
        that localises itself (a ``localisation`` sensor: its tag's detections, in a world without blocks) is
        projected from that instead of the camera."""
        world = self.world
        if "localisation" in sensors and not world.blocks:
            self.detector = sensors["localisation"].get_system()
            projection = builder.AddNamedSystem("projection", StateProjection(
                world, AGENT, {robot.tag.tag_id: TrackedTag(AGENT, robot.tag.X_BT)}, self.detector.rate_hz,
                self.detector.offset_s + 0.002))
            builder.Connect(sensors["localisation"], projection.GetInputPort("detections"))
            return projection
        X_block_tag = RigidTransform([0.0, 0.0, BLOCK_TAG_HEIGHT])
        tags = [FiducialTag(robot.tag.tag_id, model.base_body, robot.tag.X_BT, robot.tag.size,
                            model_instance=plant.GetModelInstanceName(model.instance))]
        tags += [FiducialTag(b.tag_id, "block", X_block_tag, 0.08, model_instance=b.name) for b in world.blocks]
        self.detector = builder.AddNamedSystem("fiducials", FiducialDetector(
            plant, scene_graph, tags, overhead_camera(world), seed=seed + 1, mode=world.overhead_camera.camera_mode))
        builder.Connect(scene_graph.get_query_output_port(), self.detector.GetInputPort("geometry_query"))
        builder.ExportOutput(self.detector.GetOutputPort("detections"), "detections")
        tracked = {robot.tag.tag_id: TrackedTag(AGENT, robot.tag.X_BT)}
        tracked.update({b.tag_id: TrackedTag(b.name, X_block_tag) for b in world.blocks})
        projection = builder.AddNamedSystem("projection", StateProjection(
            world, AGENT, tracked, world.overhead_camera.camera.fps, SENSOR_PHASE_S))
        builder.Connect(self.detector.GetOutputPort("detections"), projection.GetInputPort("detections"))
        return projection

    def spec_planners(self) -> dict[str, SpecPlanner]:
        """Goals to the AMDP, formulas to the region product, logical goals to the AMDP or A*."""
        planners: dict[str, SpecPlanner] = {"goal": AmdpGoalPlanner(self.world.layout),
                                             LogicalGoalPlanner.kind: LogicalGoalPlanner(self.world.layout)}
        formula = formula_planner(self.world, AGENT)
        if formula is not None:
            planners[formula.kind] = formula
        return planners

    def region_of(self, x: float, y: float) -> str | None:
        return self.world.region_of(x, y)

    def set_block_pose(self, plant, plant_context, name: str, x: float, y: float, yaw: float) -> None:
        set_planar_pose(self.block_joints[name], plant_context, x, y, yaw)


class CorridorParts(CleanupParts):
    """A corridor world: walls, the overhead camera (or the robot's own localisation), symbol planning."""

    def spec_planners(self) -> dict[str, SpecPlanner]:
        """Symbol sequences, each symbol's region driven to in turn (dissertation ch. 7)."""
        footprint = robot_module(self.scenario.robot).footprint
        return {SymbolPlanner.kind: SymbolPlanner(self.world.corridor_map, footprint, AGENT)}


class TableParts:
    """Baxter's table: table, bin, parked tagged blocks, the table-top projection and the formula planner."""

    PROJECTION_RATE_HZ = 10.0

    def __init__(self, scenario: Scenario, seed: int = 0):
        self.scenario, self.world, self.seed = scenario, scenario.world_data, seed
        self.blocks: list = []
        self.detector = None

    def add_objects(self, plant) -> None:
        add_tabletop(plant, self.world)
        self.blocks = add_world_blocks(plant, self.world)

    def after_finalize(self, plant) -> None:
        """Nothing: blocks are parked per Context (joint locks live in the Context)."""

    def init_context(self, plant, plant_context) -> None:
        """Every block out of sight under the table until the person puts it down."""
        for slot, block in enumerate(self.blocks):
            park_block(plant, plant_context, block, self.world, slot)

    def add_perception(self, builder, plant, scene_graph, robot: RobotModule, model: RobotModel,
                       sensors: Mapping, seed: int):
        projection = builder.AddNamedSystem("projection", TabletopProjection(
            self.world, AGENT, 7, self.PROJECTION_RATE_HZ, SENSOR_PHASE_S + 0.02,
            gripper_closed=robot.gripper_closed_m))
        for port in ("detections", "scan_count", "scan_camera", "joints"):
            builder.Connect(sensors[port], projection.GetInputPort(port))
        self.detector = sensors["detections"].get_system()
        return projection

    def spec_planners(self) -> dict[str, SpecPlanner]:
        return {"formula": PickPlaceFormulaPlanner(self.seed)}

    def region_of(self, x: float, y: float) -> str | None:
        return self.world.region_of(x, y)


WORLD_PARTS = {"cleanup": CleanupParts, "corridor": CorridorParts, "table": TableParts}
"""The station parts of each kind of world, by the kind its file declares."""


def world_parts(scenario: Scenario, seed: int = 0):
    """The parts of ``scenario``'s kind of world."""
    return WORLD_PARTS[scenario.world_data.kind](scenario, seed)
