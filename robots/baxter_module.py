"""Baxter as a robot module: its model, its 10 Hz joint-position driver, its wrist camera and its skills.

The dissertation's second robot (5.3.2): at a table, its left arm commanded
at 10 Hz. The command port (:data:`~.baxter_skills.COMMAND_SIZE` wide) takes
``[valid, q_1..q_7, finger, scan]``; :class:`BaxterDriver` latches it a
millisecond after each control tick (a zero command, ``valid`` 0, holds the
last targets, as the robot module protocol asks) and feeds the plant's
PD-controlled actuators (:mod:`.baxter_model`) the joint targets with the
step's velocity as feed-forward, like Baxter's position mode. ``finger`` is
each finger's opening from closed (both fingers symmetric); a non-zero
``scan`` becomes the wrist camera's new scan request.

Sensors: ``joints`` (the arm's 7 joints, then the two fingers'), and the
wrist camera (a :class:`~.base.WristCameraMount` on the hand camera's frame, built by the
station) with outputs ``detections``, ``scan_count`` and
``scan_camera``. The scan views are the arm poses (by IK, at construction)
that put the camera 0.40 m above the blocks' tops over the table's reveal and
aside areas and over the bin.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Role
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import MatrixGain

from .base import DemoDefaults, RobotModel, RobotModule, WristCameraMount
from .baxter_arm import HOME, X_WBASE, ArmPlanner, arm_planner_for, top_down
from .baxter_model import ARM_JOINTS, CAMERA_BODY, FINGER_JOINTS, FINGER_OPEN, HAND_FRAME, add_baxter, filter_self_collisions
from .baxter_skills import COMMAND_SIZE, PERIOD_S, TableGeometry, skill_factories
from .skills import SkillTable

SCAN_HEIGHT = 0.40
"""The camera's height above the blocks' tops during a scan (m)."""


class BaxterDriver(LeafSystem):
    """Command (10) in; ``desired_state`` (the plant's PD targets, actuator order) and ``scan_request`` out."""

    def __init__(self, actuator_joints: list[str], rate_hz: float = 1.0 / PERIOD_S, offset_s: float = 0.001):
        super().__init__()
        self._order = actuator_joints
        self._arm = [actuator_joints.index(j) for j in ARM_JOINTS]
        self._left = actuator_joints.index(FINGER_JOINTS[0])
        self._right = actuator_joints.index(FINGER_JOINTS[1])
        self._rate = rate_hz
        self._command = self.DeclareVectorInputPort("command", COMMAND_SIZE)
        # state: arm targets (7), arm feed-forward velocities (7), finger opening, scan request; the arm
        # starts held at HOME, where the module's set_start puts it
        self._state = self.DeclareDiscreteState(np.concatenate([HOME, np.zeros(7), [FINGER_OPEN, 0.0]]))
        self.DeclarePeriodicDiscreteUpdateEvent(1.0 / rate_hz, offset_s, self._latch)
        n = len(actuator_joints)
        latched = {self.discrete_state_ticket(self._state)}
        self.DeclareVectorOutputPort("desired_state", 2 * n, self._desired, prerequisites_of_calc=latched)
        self.DeclareVectorOutputPort("scan_request", 1, lambda c, out: out.SetAtIndex(
            0, c.get_discrete_state(self._state).GetAtIndex(15)), prerequisites_of_calc=latched)

    def _latch(self, context, discrete_state) -> None:
        cmd = self._command.Eval(context)
        x = np.array(context.get_discrete_state(self._state).value())
        if cmd[0] > 0.5:
            x[7:14] = (cmd[1:8] - x[:7]) * self._rate
            x[:7], x[14] = cmd[1:8], cmd[8]
        else:
            x[7:14] = 0.0
        if cmd[9] != 0.0:
            x[15] = cmd[9]
        discrete_state.get_mutable_vector(self._state).set_value(x)

    def _desired(self, context, output: BasicVector) -> None:
        x = context.get_discrete_state(self._state).value()
        n = len(self._order)
        desired = np.zeros(2 * n)
        desired[self._arm], desired[[n + i for i in self._arm]] = x[:7], x[7:14]
        desired[self._left], desired[self._right] = x[14], -x[14]
        output.SetFromVector(desired)


def table_geometry(world, planner: ArmPlanner) -> TableGeometry:
    """Heights, bin and aside of ``world`` for the skills, and the scan views solved by IK."""
    top = world.table.z + world.block_size
    views = []
    reveal_aside = ((world.reveal.x + world.aside.x) / 2, (world.reveal.y + world.aside.y) / 2)
    for x, y in (reveal_aside, (world.bin.x, world.bin.y)):
        q = planner.solve_ik(np.array([x, y, top + SCAN_HEIGHT - CAMERA_OFFSET]), top_down(np.pi / 2), HOME)
        if q is None:
            raise ValueError(f"{world.name}: Baxter's wrist camera cannot look down on ({x:.2f}, {y:.2f})")
        views.append(q)
    xmin, ymin, xmax, ymax = world.bin.footprint.bounds
    wall = world.bin.wall_thickness
    return TableGeometry(world.table.z, world.block_size, (xmin + wall, ymin + wall, xmax - wall, ymax - wall),
                         world.aside.bounds, tuple(views))


CAMERA_OFFSET = 0.142
"""How far the hand camera sits behind the gripper's endpoint along the hand's z (m, from the URDF: the
endpoint is 0.158 m beyond the hand, the camera 0.015 m)."""


SEEN_BY_WRIST = ("left_hand", "left_gripper", "l_gripper")
"""Baxter's bodies the wrist camera renders (the rest of the robot is never in its view)."""


def _hide_from_camera(plant, scene_graph, instance) -> None:
    """Drop the perception role of Baxter's geometry out of the wrist camera's view: 38 meshes that nearly
    double a render's cost otherwise."""
    inspector, source = scene_graph.model_inspector(), plant.get_source_id()
    for index in plant.GetBodyIndices(instance):
        body = plant.get_body(index)
        if body.name().startswith(SEEN_BY_WRIST):
            continue
        frame = plant.GetBodyFrameIdOrThrow(index)
        for geometry in inspector.GetGeometries(frame, Role.kPerception):
            scene_graph.RemoveRole(source, geometry, Role.kPerception)


class BaxterModule(RobotModule):
    """Rethink's Baxter at a table, its left arm working (dissertation 5.3.2)."""

    name = "baxter"
    control_rate_hz = 1.0 / PERIOD_S
    command_size = COMMAND_SIZE
    tag = None
    hand = HAND_FRAME

    def __init__(self) -> None:
        self._driver: BaxterDriver | None = None
        self._geometry: TableGeometry | None = None

    def _table(self, world) -> TableGeometry:
        """The table's geometry and scan views (IK), solved once per module."""
        if self._geometry is None:
            self._geometry = table_geometry(world, arm_planner_for(world))
        return self._geometry

    world_kinds = ("table",)
    demo = DemoDefaults("baxter-table", "put all the blocks except the red ones in the bin", "seq2seq")

    def check_start(self, world, start, margin: float = 0.0) -> str | None:
        return None  # the base is welded; the arm starts at HOME

    def add_model(self, plant, scenario) -> RobotModel:
        model = add_baxter(plant, X_WBASE)
        return RobotModel(model.instance, "base", {j.name(): j for j in model.arm_joints + model.finger_joints})

    def set_start(self, plant, model: RobotModel, plant_context, x: float, y: float, yaw: float) -> None:
        for name, value in zip(ARM_JOINTS, HOME):
            model.joints[name].set_angle(plant_context, value)
        model.joints[FINGER_JOINTS[0]].set_translation(plant_context, FINGER_OPEN)
        model.joints[FINGER_JOINTS[1]].set_translation(plant_context, -FINGER_OPEN)

    def add_drivers(self, builder, plant, model: RobotModel):
        order = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(model.instance)]
        self._driver = builder.AddNamedSystem("baxter_driver", BaxterDriver(order))
        builder.Connect(self._driver.GetOutputPort("desired_state"), plant.get_desired_state_input_port(model.instance))
        return self._driver.GetInputPort("command")

    def add_sensors(self, builder, plant, scene_graph, model: RobotModel, scenario, seed: int):
        filter_self_collisions(plant, scene_graph, model)
        _hide_from_camera(plant, scene_graph, model.instance)
        n = plant.num_positions(model.instance)
        select = np.zeros((9, 2 * n))
        positions = [model.joints[j].position_start() - plant.GetJointByName(ARM_JOINTS[0], model.instance).position_start()
                     for j in ARM_JOINTS + FINGER_JOINTS]
        for row, column in enumerate(positions):
            select[row, column] = 1.0
        joints = builder.AddNamedSystem("joint_encoders", MatrixGain(select))
        builder.Connect(plant.get_state_output_port(model.instance), joints.get_input_port())
        return {"joints": joints.get_output_port()}

    def wrist_camera(self) -> WristCameraMount:
        return WristCameraMount(CAMERA_BODY, self._driver.GetOutputPort("scan_request"))

    def recovery_skill(self, scenario):
        """After repeated failures, look again: a scan refreshes where every block is."""
        return skill_factories(scenario.world_data, self._table(scenario.world_data))["scan"]

    def skill_table(self, scenario) -> SkillTable:
        return skill_factories(scenario.world_data, self._table(scenario.world_data))
