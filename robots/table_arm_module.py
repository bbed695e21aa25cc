"""A 7-joint arm with a two-finger gripper welded at a table, as a robot module: any such arm is this module
with its own :class:`~.table_arm.TableArm` (Baxter's left arm: :mod:`.baxter_module`).

The command port (:data:`~.table_skills.COMMAND_SIZE` wide) takes
``[valid, q_1..q_7, finger, scan]``; :class:`TableArmDriver` latches it a
millisecond after each control tick at the arm's rate (a zero command,
``valid`` 0, holds the last targets, as the robot module protocol asks) and
feeds the plant's PD-controlled actuators the joint targets with the step's
velocity as feed-forward, like a position-controlled arm. ``finger`` is each
finger's opening from closed (both fingers symmetric); a non-zero ``scan``
becomes the wrist camera's new scan request.

Sensors: ``joints`` (the arm's 7 joints, then the two fingers'), and the
wrist camera (a :class:`~.base.WristCameraMount` on the hand camera's frame,
built by the station) with outputs ``detections``, ``scan_count`` and
``scan_camera``. The scan views are the arm poses (by IK, at construction)
that put the camera :data:`SCAN_HEIGHT` above the blocks' tops over the box
of the table's reveal and aside areas and over the bin. Skills: scan, bin,
aside, wait (:mod:`.table_skills`), a scan as recovery.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Role
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import MatrixGain

from ..planning.domains.pick_place import SCAN
from .arm_model import filter_self_collisions
from .base import RobotModel, RobotModule, WristCameraMount
from .skills import SkillTable
from .table_arm import ArmPlanner, TableArm, arm_planner_for, top_down
from .table_skills import COMMAND_SIZE, TableGeometry, skill_factories

SCAN_HEIGHT = 0.40
"""The camera's height above the blocks' tops during a scan (m)."""


class TableArmDriver(LeafSystem):
    """Command (10) in; ``desired_state`` (the plant's PD targets, actuator order) and ``scan_request`` out,
    latched at ``arm``'s control rate."""

    def __init__(self, actuator_joints: list[str], arm: TableArm, offset_s: float = 0.001):
        super().__init__()
        self._order = actuator_joints
        self._arm = [actuator_joints.index(j) for j in arm.arm_joints]
        self._fingers = [actuator_joints.index(j) for j in arm.finger_joints]
        self._signs = np.array(arm.finger_signs)
        self._rate = 1.0 / arm.period_s
        self._command = self.DeclareVectorInputPort("command", COMMAND_SIZE)
        # state: arm targets (7), arm feed-forward velocities (7), finger opening, scan request; the arm
        # starts held at its home pose, where the module's set_start puts it
        self._state = self.DeclareDiscreteState(np.concatenate([arm.home, np.zeros(7), [arm.finger_open, 0.0]]))
        self.DeclarePeriodicDiscreteUpdateEvent(arm.period_s, offset_s, self._latch)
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
        desired[self._fingers] = self._signs * x[14]
        output.SetFromVector(desired)


def table_geometry(world, planner: ArmPlanner) -> TableGeometry:
    """Heights, bin and aside of ``world`` for the skills, and the scan views of the planner's arm solved by
    IK (the hand placed so that its camera, at ``p_GC`` in the hand frame, is :data:`SCAN_HEIGHT` up)."""
    top = world.table.z + world.block_size
    arm = planner.arm
    R_WG = top_down(np.pi / 2)
    views = []
    (rx0, ry0, rx1, ry1), (ax0, ay0, ax1, ay1) = world.reveal.bounds, world.aside.bounds
    reveal_aside = ((min(rx0, ax0) + max(rx1, ax1)) / 2, (min(ry0, ay0) + max(ry1, ay1)) / 2)  # both areas' box
    for x, y in (reveal_aside, (world.bin.x, world.bin.y)):
        p_WG = np.array([x, y, top + SCAN_HEIGHT]) - R_WG @ np.array(arm.p_GC)
        q = planner.solve_ik(p_WG, R_WG, np.array(arm.home))
        if q is None:
            raise ValueError(f"{world.name}: the {arm.name}'s wrist camera cannot look down on ({x:.2f}, {y:.2f})")
        views.append(q)
    xmin, ymin, xmax, ymax = world.bin.footprint.bounds
    wall = world.bin.wall_thickness
    return TableGeometry(world.table.z, world.block_size, (xmin + wall, ymin + wall, xmax - wall, ymax - wall),
                         world.aside.bounds, tuple(views))


def _hide_from_camera(plant, scene_graph, instance, seen: tuple[str, ...]) -> None:
    """Drop the perception role of the robot's geometry out of the wrist camera's view (bodies not named
    ``seen*``): Baxter's 38 meshes nearly double a render's cost otherwise."""
    inspector, source = scene_graph.model_inspector(), plant.get_source_id()
    for index in plant.GetBodyIndices(instance):
        body = plant.get_body(index)
        if body.name().startswith(seen):
            continue
        frame = plant.GetBodyFrameIdOrThrow(index)
        for geometry in inspector.GetGeometries(frame, Role.kPerception):
            scene_graph.RemoveRole(source, geometry, Role.kPerception)


TABLE_COMMAND = "put all the blocks except the red ones in the bin"
"""The table's default command (dissertation 5.3.2), grounded by the pick-and-place seq2seq translator."""


class TableArmModule(RobotModule):
    """A 7-joint arm with a two-finger gripper welded at the table; subclasses set ``name``, ``arm``,
    ``control_rate_hz`` (``1 / arm.period_s``), ``hand``, ``base_body``, the wrist camera's body and mount
    ``X_BC`` (Drake's camera frame: z forward) and the body names it renders (``seen_by_wrist``)."""

    arm: TableArm
    base_body: str
    camera_body: str
    X_BC: RigidTransform
    seen_by_wrist: tuple[str, ...]
    command_size = COMMAND_SIZE
    tag = None

    @property
    def gripper_closed_m(self) -> float:
        return self.arm.gripper_closed
    world_kinds = ("table",)

    def __init__(self) -> None:
        self._driver: TableArmDriver | None = None
        self._geometry: TableGeometry | None = None

    def _table(self, world) -> TableGeometry:
        """The table's geometry and scan views (IK), solved once per module."""
        if self._geometry is None:
            self._geometry = table_geometry(world, arm_planner_for(world, self.arm))
        return self._geometry

    def check_start(self, world, start, margin: float = 0.0) -> str | None:
        return None  # the base is welded; the arm starts at its home pose

    def add_model(self, plant, scenario) -> RobotModel:
        model = self.arm.add_model(plant, self.arm.X_WBase)
        return RobotModel(model.instance, self.base_body,
                          {j.name(): j for j in model.arm_joints + model.finger_joints})

    def set_start(self, plant, model: RobotModel, plant_context, x: float, y: float, yaw: float) -> None:
        for name, value in zip(self.arm.arm_joints, self.arm.home):
            model.joints[name].set_angle(plant_context, value)
        for name, sign in zip(self.arm.finger_joints, self.arm.finger_signs):
            model.joints[name].set_translation(plant_context, sign * self.arm.finger_open)

    def add_drivers(self, builder, plant, model: RobotModel):
        order = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(model.instance)]
        self._driver = builder.AddNamedSystem(f"{self.name}_driver", TableArmDriver(order, self.arm))
        builder.Connect(self._driver.GetOutputPort("desired_state"), plant.get_desired_state_input_port(model.instance))
        return self._driver.GetInputPort("command")

    def add_sensors(self, builder, plant, scene_graph, model: RobotModel, scenario, seed: int):
        filter_self_collisions(plant, scene_graph, model)
        _hide_from_camera(plant, scene_graph, model.instance, self.seen_by_wrist)
        n = plant.num_positions(model.instance)
        select = np.zeros((9, 2 * n))
        first = plant.GetJointByName(self.arm.arm_joints[0], model.instance).position_start()
        positions = [model.joints[j].position_start() - first for j in self.arm.arm_joints + self.arm.finger_joints]
        for row, column in enumerate(positions):
            select[row, column] = 1.0
        joints = builder.AddNamedSystem("joint_encoders", MatrixGain(select))
        builder.Connect(plant.get_state_output_port(model.instance), joints.get_input_port())
        return {"joints": joints.get_output_port()}

    def wrist_camera(self) -> WristCameraMount:
        return WristCameraMount(self.camera_body, self._driver.GetOutputPort("scan_request"), self.X_BC)

    def recovery_skill(self, scenario):
        """After repeated failures, look again: a scan refreshes where every block is."""
        return self.skill_table(scenario)[SCAN]

    def skill_table(self, scenario) -> SkillTable:
        return skill_factories(scenario.world_data, self._table(scenario.world_data), self.arm)
