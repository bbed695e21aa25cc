"""The one station builder: any robot module in any world, from a scenario (Drake's station pattern).

The diagram (after the MIT manipulation course's ``MakeHardwareStation``)::

    task ─► TaskPlannerSystem ─leaf_subtask─► SkillExecutor ─command─► robot drivers ─► plant
                 ▲                                 ▲                                     │
                 └──────── StateProjection ◄── FiducialDetector (overhead camera) ◄── scene graph
                                                   robot LIDARs (mounts and rates from the robot module)

The plant comes from the scenario's ``MultibodyPlantConfig``, the world
(walls, blocks) from its world, the robot (model, drivers, sensors, skill
table, control rate) from its robot module (:mod:`groundplan.robots`). Each
system runs at its own rate: the projection at the camera's, the planner at
``planner_rate_hz`` (half a control period after the executor's ticks), the
executor at the robot's control rate; sensors are phase-shifted by
:data:`SENSOR_PHASE_S`, so no other work shares an instant with a command. The diagram's
input port ``task`` takes a typed task spec (:mod:`groundplan.planning.task_spec`);
its outputs are ``command``, ``leaf_subtask``, ``detections`` and the robot's
sensor outputs (``ranges``). ``meshcat=None`` builds it headless.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role, SceneGraph
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.multibody.tree import PlanarJoint
from pydrake.systems.framework import Diagram, DiagramBuilder

from ..planning.task_spec import TaskSpec
from ..robots import robot_module
from ..robots.base import RobotModel, RobotModule
from ..robots.turtlebot import add_block, set_planar_pose
from .cleanup_geometry import region_of_point
from .cleanup_world import add_world
from .fiducials import CameraSpec, FiducialDetector, FiducialTag
from .formula_planner import formula_planner
from .goal_planner import AmdpGoalPlanner
from .lidar import LidarSpec, PlanarLidar
from .meshcat_overlay import MeshcatOverlay
from .scenario import Scenario
from .skill_executor import SkillExecutor
from .state_projection import StateProjection, TrackedTag
from .symbol_planner import SymbolPlanner
from .task_planner import SpecPlanner, TaskPlannerSystem
from .world import World

BLOCK_TAG_HEIGHT = 0.112
SENSOR_PHASE_S = 0.01
"""Sensors (LIDAR, camera, projection) sample at 0.01 s + k / rate: never at the same instant as a 20 Hz
control tick, as unsynchronised hardware does, so a scan's cost never delays a command."""
AGENT = "agent0"


@dataclass
class Station:
    scenario: Scenario
    robot: RobotModule
    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot_model: RobotModel
    block_joints: dict[str, PlanarJoint]
    planner: TaskPlannerSystem
    executor: SkillExecutor
    projection: StateProjection
    detector: FiducialDetector
    visualizer: MeshcatVisualizer | None
    meshcat: Meshcat | None

    @property
    def world(self) -> World:
        return self.scenario.world_data

    def create_context(self, spec: TaskSpec | None = None, blocking: bool = True):
        """A default context with the scenario's start poses and ``spec`` (default: the scenario's task)
        on ``task``; ``blocking`` as in :class:`TaskPlannerSystem` (False for paced runs)."""
        context = self.diagram.CreateDefaultContext()
        self.diagram.GetInputPort("task").FixValue(context, spec if spec is not None else self.scenario.task_spec())
        self.set_blocking(context, blocking)
        return context

    def set_blocking(self, context, blocking: bool) -> None:
        self.planner.set_blocking(context, blocking)
        self.executor.set_blocking(context, blocking)

    def set_task(self, context, spec: TaskSpec | None) -> None:
        """Give the planner a new task (it preempts the running one)."""
        self.diagram.GetInputPort("task").FixValue(context, spec)

    def set_robot_pose(self, root_context, x: float, y: float, yaw: float) -> None:
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.robot.set_start(self.plant, self.robot_model, plant_context, x, y, yaw)

    def set_block_pose(self, root_context, name: str, x: float, y: float, yaw: float) -> None:
        set_planar_pose(self.block_joints[name], self.plant.GetMyMutableContextFromRoot(root_context), x, y, yaw)


def overhead_camera(world: World) -> CameraSpec:
    """The motion-capture stand-in: a camera above the map's centre looking straight down."""
    xmin, ymin, xmax, ymax = world.bounds
    cam = world.overhead_camera
    X_WC = RigidTransform(RollPitchYaw(math.pi, 0.0, -math.pi / 2), [(xmin + xmax) / 2, (ymin + ymax) / 2, cam.height_m])
    width, height = cam.camera.width, cam.camera.height
    return CameraSpec(X_WC=X_WC, width=width, height=height, fx=cam.focal_px, fy=cam.focal_px, cx=width / 2,
                      cy=height / 2, rate_hz=cam.camera.fps, phase_s=SENSOR_PHASE_S, position_noise_std=cam.position_noise_std,
                      yaw_noise_std=cam.yaw_noise_std)


def spec_planners(scenario: Scenario) -> dict[str, SpecPlanner]:
    """One planner per kind of task spec this station can plan (a corridor world: symbol sequences)."""
    corridor = scenario.world_data.corridor_map
    if corridor is not None:
        return {SymbolPlanner.kind: SymbolPlanner(corridor, robot_module(scenario.robot).footprint, AGENT)}
    planners: dict[str, SpecPlanner] = {"goal": AmdpGoalPlanner(scenario.world_data.layout)}
    formula = formula_planner(scenario.world_data, AGENT)
    if formula is not None:
        planners[formula.kind] = formula
    return planners


def build_station(scenario: Scenario, meshcat: Meshcat | None = None, seed: int = 0) -> Station:
    """Build the diagram of ``scenario``'s robot in its world; sensors' noise is seeded from ``seed``."""
    world, robot = scenario.world_data, robot_module(scenario.robot)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    add_world(plant, world)
    model = robot.add_model(plant, scenario)
    block_joints = {b.name: add_block(plant, b.name)[1] for b in world.blocks}
    plant.Finalize()
    for b in world.blocks:
        block_joints[b.name].set_default_translation([b.x, b.y])
        block_joints[b.name].set_default_rotation(b.yaw)

    command_port = robot.add_drivers(builder, plant, model)
    sensors = dict(robot.add_sensors(builder, plant, scene_graph, model, scenario, seed))
    for name, mount in robot.lidar_mounts(scenario).items():
        cfg = scenario.lidar
        spec = LidarSpec(fov_deg=cfg.fov_deg, rays=cfg.rays, range_max=cfg.range_max, noise_std=cfg.noise_std,
                         rate_hz=cfg.rate_hz, phase_s=SENSOR_PHASE_S, height=mount.height)
        body = plant.GetBodyByName(mount.body, model.instance)
        lidar = builder.AddNamedSystem(f"lidar_{name}", PlanarLidar(plant, scene_graph, body, spec=spec, seed=seed))
        builder.Connect(scene_graph.get_query_output_port(), lidar.GetInputPort("geometry_query"))
        sensors[name] = lidar.GetOutputPort("ranges")
    for name, port in sensors.items():
        builder.ExportOutput(port, name)

    X_block_tag = RigidTransform([0.0, 0.0, BLOCK_TAG_HEIGHT])
    tags = [FiducialTag(robot.tag.tag_id, model.base_body, robot.tag.X_BT, robot.tag.size,
                        model_instance=plant.GetModelInstanceName(model.instance))]
    tags += [FiducialTag(b.tag_id, "block", X_block_tag, 0.08, model_instance=b.name) for b in world.blocks]
    detector = builder.AddNamedSystem("fiducials", FiducialDetector(
        plant, scene_graph, tags, overhead_camera(world), seed=seed + 1, mode=world.overhead_camera.camera_mode))
    builder.Connect(scene_graph.get_query_output_port(), detector.GetInputPort("geometry_query"))
    builder.ExportOutput(detector.GetOutputPort("detections"), "detections")

    tracked = {robot.tag.tag_id: TrackedTag(AGENT, robot.tag.X_BT)}
    tracked.update({b.tag_id: TrackedTag(b.name, X_block_tag) for b in world.blocks})
    projection = builder.AddNamedSystem("projection", StateProjection(world, AGENT, tracked,
                                                                      world.overhead_camera.camera.fps, SENSOR_PHASE_S))
    builder.Connect(detector.GetOutputPort("detections"), projection.GetInputPort("detections"))
    planner = builder.AddNamedSystem("planner", TaskPlannerSystem(
        spec_planners(scenario), scenario.planner_rate_hz, scenario.planning_latency_s,
        offset_s=0.5 / robot.control_rate_hz))
    builder.Connect(projection.GetOutputPort("projected"), planner.GetInputPort("state"))
    builder.ExportInput(planner.GetInputPort("task"), "task")
    executor = builder.AddNamedSystem("executor", SkillExecutor(
        robot.skill_table(scenario), AGENT, robot.command_size, robot.control_rate_hz,
        lambda x, y: region_of_point(world, x, y), robot.recovery_skill(scenario),
        latency_s=scenario.planning_latency_s, seed=seed))
    builder.Connect(planner.GetOutputPort("leaf_subtask"), executor.GetInputPort("leaf_subtask"))
    builder.Connect(projection.GetOutputPort("projected"), executor.GetInputPort("state"))
    builder.Connect(executor.GetOutputPort("command"), command_port)
    builder.ExportOutput(executor.GetOutputPort("command"), "command")
    builder.ExportOutput(planner.GetOutputPort("leaf_subtask"), "leaf_subtask")

    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                                    MeshcatVisualizerParams(role=Role.kIllustration, publish_period=1 / 30))
        overlay = builder.AddNamedSystem("overlay", MeshcatOverlay(meshcat, planner, executor))
        builder.Connect(planner.GetOutputPort("leaf_subtask"), overlay.GetInputPort("leaf_subtask"))
        builder.Connect(executor.GetOutputPort("planned_path"), overlay.GetInputPort("planned_path"))
    diagram = builder.Build()
    diagram.set_name(f"{robot.name}_{world.name}_station")
    return Station(scenario, robot, diagram, plant, scene_graph, model, block_joints, planner, executor, projection,
                   detector, visualizer, meshcat)
