"""The one station builder: any robot module in any world, from a scenario (Drake's station pattern).

The diagram (after the MIT manipulation course's ``MakeHardwareStation``)::

    task ─► TaskPlannerSystem ─leaf_subtask─► SkillExecutor ─command─► robot drivers ─► plant
                 ▲                                 ▲                                     │
                 └───────── projection ◄── perception (overhead camera | robot sensors) ◄── scene graph
                                                   robot LIDARs (mounts and rates from the robot module)

The plant comes from the scenario's ``MultibodyPlantConfig``; the objects,
the perception that turns sensors into the projected state, the spec
planners and the regions from the parts of its kind of world
(:mod:`.world_parts`: the Cleanup World's walls, blocks and overhead camera;
Baxter's table, bin and tagged blocks); the robot (model, drivers, sensors,
skill table, control rate) from its robot module (:mod:`groundplan.robots`).
Each system runs at its own rate: the projection at its sensor's, the
planner at ``planner_rate_hz`` (half a control period after the executor's
ticks), the executor at the robot's control rate; sensors are phase-shifted
by :data:`SENSOR_PHASE_S`, so no other work shares an instant with a command.
The diagram's input port ``task`` takes a typed task spec
(:mod:`groundplan.planning.task_spec`); its outputs are ``command``,
``leaf_subtask`` and the robot's sensor outputs (``ranges``, ``detections``,
...). ``meshcat=None`` builds it headless.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role, SceneGraph
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.systems.framework import Diagram, DiagramBuilder

from ..planning.task_spec import TaskSpec
from ..robots import robot_module
from ..robots.base import RobotModel, RobotModule
from .meshcat_overlay import MeshcatOverlay
from ..worlds.scenario import Scenario
from .robot_sensors import SENSOR_PHASE_S, add_robot_sensors
from .skill_executor import SkillExecutor
from .task_planner import TaskPlannerSystem
from .world_parts import AGENT, CleanupParts, TableParts, world_parts

__all__ = ["AGENT", "SENSOR_PHASE_S", "Station", "build_station"]


@dataclass
class Station:
    scenario: Scenario
    robot: RobotModule
    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot_model: RobotModel
    parts: CleanupParts | TableParts
    planner: TaskPlannerSystem
    executor: SkillExecutor
    projection: object
    visualizer: MeshcatVisualizer | None
    meshcat: Meshcat | None

    @property
    def world(self):
        return self.scenario.world_data

    @property
    def detector(self):
        """The system whose detections the projection reads (overhead camera or wrist camera)."""
        return self.parts.detector

    @property
    def block_joints(self) -> dict:
        return getattr(self.parts, "block_joints", {})

    def create_context(self, spec: TaskSpec | None = None, blocking: bool = True):
        """A default context with the scenario's start poses and ``spec`` (default: the scenario's task)
        on ``task``; ``blocking`` as in :class:`TaskPlannerSystem` (False for paced runs)."""
        context = self.diagram.CreateDefaultContext()
        self.parts.init_context(self.plant, self.plant.GetMyMutableContextFromRoot(context))
        self.diagram.GetInputPort("task").FixValue(context, spec if spec is not None else self.scenario.task_spec())
        self.set_blocking(context, blocking)
        return context

    def set_blocking(self, context, blocking: bool) -> None:
        self.planner.set_blocking(context, blocking)
        self.executor.set_blocking(context, blocking)

    def set_task(self, context, spec: TaskSpec | None) -> None:
        """Give the planner a new task (it preempts the running one); the executor's tries start over."""
        self.diagram.GetInputPort("task").FixValue(context, spec)
        self.executor.start_over(context)

    def set_robot_pose(self, root_context, x: float, y: float, yaw: float) -> None:
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.robot.set_start(self.plant, self.robot_model, plant_context, x, y, yaw)

    def set_block_pose(self, root_context, name: str, x: float, y: float, yaw: float) -> None:
        self.parts.set_block_pose(self.plant, self.plant.GetMyMutableContextFromRoot(root_context), name, x, y, yaw)


def build_station(scenario: Scenario, meshcat: Meshcat | None = None, seed: int = 0) -> Station:
    """Build the diagram of ``scenario``'s robot in its world; sensors' noise is seeded from ``seed``."""
    robot = robot_module(scenario.robot)
    parts = world_parts(scenario, seed)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    parts.add_objects(plant)
    model = robot.add_model(plant, scenario)
    plant.Finalize()
    parts.after_finalize(plant)

    command_port = robot.add_drivers(builder, plant, model)
    sensors = add_robot_sensors(builder, plant, scene_graph, robot, model, scenario, seed, meshcat)
    for name, port in sensors.items():
        builder.ExportOutput(port, name)

    projection = parts.add_perception(builder, plant, scene_graph, robot, model, sensors, seed)
    planner = builder.AddNamedSystem("planner", TaskPlannerSystem(
        parts.spec_planners(), scenario.planner_rate_hz, scenario.planning_latency_s,
        offset_s=0.5 / robot.control_rate_hz))
    builder.Connect(projection.GetOutputPort("projected"), planner.GetInputPort("state"))
    builder.ExportInput(planner.GetInputPort("task"), "task")
    executor = builder.AddNamedSystem("executor", SkillExecutor(
        robot.skill_table(scenario), AGENT, robot.command_size, robot.control_rate_hz, parts.region_of,
        robot.recovery_skill(scenario), latency_s=scenario.planning_latency_s, seed=seed,
        retries=scenario.skill_retries))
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
    diagram.set_name(f"{robot.name}_{scenario.world_data.name}_station")
    return Station(scenario, robot, diagram, plant, scene_graph, model, parts, planner, executor, projection,
                   visualizer, meshcat)
