"""The Movo as a robot module: holonomic base with a 45 Hz twist servo, a 15 Hz front LIDAR, ICP localisation.

The dissertation's third robot (ch. 7): a Kinova Movo learning symbols in
corridors. Its model is :mod:`.movo_model` (our base, torso and head, two
Kinova arms holding a tucked pose); its command port takes a body twist
(v_x, v_y, omega) at 45 Hz, tracked by :class:`HolonomicTwistServo`; its
front LIDAR (270 degrees, 15 Hz) sits on the base's front edge
(:data:`LIDAR_MOUNT`); it localises itself from that LIDAR against the known
map (:class:`groundplan.systems.lidar_localisation.LidarLocaliser`, seeded by
odometry), so the planner plans from the estimate, not from a ground-truth
pose. It works in corridor worlds only; its skill table maps the symbol
planner's ``driveToPose`` to :class:`~.turtlebot_skills.Navigate` with the
Movo's footprint, whose (v, omega) the holonomic base runs as (v, 0, omega).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import PlanarJoint
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from ..planning.amdp import Invocation
from ..planning.domains.corridor import DRIVE_TO_POSE
from ..planning.motion.occupancy import Footprint, Rectangle
from ..planning.motion.raycast import ScanModel
from ..worlds.cleanup_geometry import check_base_start, occupancy_map
from .base import DemoDefaults, LidarLocalisationMount, LidarMount, RobotModel, RobotModule, SymbolProfile, TagMount
from .movo_model import (ARM_JOINTS, BASE_BODY, SIDES, TUCKED, MovoModel, add_movo, filter_self_collisions,
                         tucked_state)
from .skills import Observation, SkillTable
from .turtlebot import set_planar_pose
from .turtlebot_skills import Navigate, SkillConfig

CONTROL_RATE_HZ = 45.0
LIDAR_RATE_HZ = 15.0
HALF_LENGTH, HALF_WIDTH = 0.25, 0.22
MOVO_FOOTPRINT = Footprint(rectangles=(Rectangle(0.0, 0.0, 0.0, HALF_LENGTH, HALF_WIDTH),))
"""The base's outline in B (0.50 x 0.44 m); the tucked arms stay inside it."""
BODY_RADIUS = float(np.hypot(HALF_LENGTH, HALF_WIDTH))
LIDAR_FORWARD, LIDAR_HEIGHT = 0.22, 0.25
LIDAR_MOUNT = LidarMount(body=BASE_BODY, height=LIDAR_HEIGHT, forward=LIDAR_FORWARD, rate_hz=LIDAR_RATE_HZ)
"""The front LIDAR: on the base's front edge, 0.25 m up (under the torso, which it cannot see), 15 Hz."""
MOVO_BEHAVIOURS = ("intersection_left", "intersection_right", "inplace_left", "inplace_right", "intersection")
"""The Movo's five behaviours (dissertation 7.4): straight then left or right at the intersection, a holonomic
turn left or right in place, go to the intersection."""
MOVO_TAG = TagMount(tag_id=0, size=0.1, X_BT=RigidTransform([-0.05, 0.0, 1.28]))
"""The tag the state projection tracks the robot by (on the head's top): the localiser reports its estimate
as this tag's detection."""
SKILL_CONFIG = SkillConfig(v_max=0.3, turning_radius=0.1, omega_max=1.2)


class HolonomicTwistServo(LeafSystem):
    """Body twist commands (v_x, v_y, omega in B) to generalized forces on the base's planar joint.

    Output ``generalized_force``: the plant's applied-generalized-force
    vector, nonzero only on the planar joint: ``K M (v_des - v)`` with
    ``v_des`` the commanded twist in W, saturated to the drive's limits
    (the Movo's base runs the same velocity loop on its mecanum wheels).
    """

    def __init__(self, plant: MultibodyPlant, joint: PlanarJoint, mass: float, inertia: float, gain: float = 25.0,
                 v_max: float = 0.5, omega_max: float = 1.5, force_max: float = 400.0, torque_max: float = 80.0):
        super().__init__()
        self._nq, self._nv = plant.num_positions(), plant.num_velocities()
        self._q0, self._v0 = joint.position_start(), joint.velocity_start()
        self._gains = gain * np.array([mass, mass, inertia])
        self._v_max, self._omega_max, self._force_max, self._torque_max = v_max, omega_max, force_max, torque_max
        self.command_port = self.DeclareVectorInputPort("command", 3)
        self.state_port = self.DeclareVectorInputPort("plant_state", self._nq + self._nv)
        self.DeclareVectorOutputPort("generalized_force", self._nv, self._calc_force)

    def _calc_force(self, context, output: BasicVector) -> None:
        vx, vy, omega = self.command_port.Eval(context)
        speed = float(np.hypot(vx, vy))
        if speed > self._v_max:
            vx, vy = vx * self._v_max / speed, vy * self._v_max / speed
        omega = float(np.clip(omega, -self._omega_max, self._omega_max))
        x = self.state_port.Eval(context)
        yaw = x[self._q0 + 2]
        c, s = np.cos(yaw), np.sin(yaw)
        desired = np.array([c * vx - s * vy, s * vx + c * vy, omega])
        force = self._gains * (desired - x[self._nq + self._v0:self._nq + self._v0 + 3])
        norm = np.linalg.norm(force[:2])
        if norm > self._force_max:
            force[:2] *= self._force_max / norm
        force[2] = np.clip(force[2], -self._torque_max, self._torque_max)
        tau = np.zeros(self._nv)
        tau[self._v0:self._v0 + 3] = force
        output.SetFromVector(tau)


class MovoNavigate(Navigate):
    """:class:`Navigate` planned for the Movo's footprint; its (v, omega) runs on the holonomic base as
    (v, 0, omega)."""

    footprint = MOVO_FOOTPRINT

    def step(self, obs: Observation):
        (v, omega), status = super().step(obs)
        return (v, 0.0, omega), status


def movo_skill_table(world, config: SkillConfig = SKILL_CONFIG) -> SkillTable:
    walls = occupancy_map(world)

    def drive_to(leaf: Invocation, obs: Observation, seed: int):
        return MovoNavigate(walls, config, seed, [tuple(p) for p in leaf.args], 0.0)

    return {DRIVE_TO_POSE: drive_to}


class MovoModule(RobotModule):
    """A Kinova Movo-like mobile manipulator in the corridor worlds of the symbol experiments (dissertation ch. 7)."""

    name = "movo"
    control_rate_hz = CONTROL_RATE_HZ
    command_size = 3
    tag = MOVO_TAG
    lidar = LIDAR_MOUNT
    footprint = MOVO_FOOTPRINT
    demo = DemoDefaults("corridor-unseen-1", "go straight and then turn right", "symbols")
    symbol_profile = SymbolProfile(
        MOVO_BEHAVIOURS, ScanModel(rate_hz=15.0, offset_x=0.22),
        demonstrator={"control_hz": 45.0, "v_max": 0.3, "omega_max": 0.8, "a_max": 1.0, "k_lateral": 0.8,
                      "holonomic": True},
        features={"eps": 200.0, "min_samples": 5, "crop_deg": 90.0, "feature_scale": 100.0},
        min_skill_s=0.5, demonstrations=75, default_demonstrations=75,
        published={"symbols": 5, "translation": "75.7%"})
    """Dissertation 7.4-7.5: five behaviours, twist at 45 Hz (its (v_x, omega) logged, as published), its front
    LIDAR at 15 Hz on the base's front edge, symbols learned on the forward 90 degrees of the scan, skills
    under 0.5 s dropped, DBSCAN min 5 as published. The published eps 88 does not fit our features: in
    centimetres (90 rays clipped at 2 m) a straight skill's ends at one crossing have their 5th nearest
    neighbour 80-110 cm away, a turn's 140-330 cm (the demonstrator's 3-degree turn noise moves the grazing
    rays along the corridor walls), so at eps 88 most turn ends are noise: 3 symbols of 7-45 ends, the
    in-place turns reach none, 36% success planned on the unseen maps. We use eps 200 (cm): 3 symbols (the
    straight skill's end at a crossing, the left and the right turn's), 97% planned success
    (``bench symbols --robot movo``). Each skill ends in one kind of place here, so eps only has to keep
    outliers out."""

    def __init__(self) -> None:
        self._model: MovoModel | None = None
        """What :meth:`add_model` put into the plant (its drivers and sensors are added to the same plant)."""

    world_kinds = ("corridor",)

    def check_start(self, world, start, margin: float = 0.0) -> str | None:
        return check_base_start(world, MOVO_FOOTPRINT, start.x, start.y, start.yaw, BODY_RADIUS, margin)

    def add_model(self, plant, scenario) -> RobotModel:
        model = add_movo(plant)
        start = scenario.start
        model.planar.set_default_translation([start.x, start.y])
        model.planar.set_default_rotation(start.yaw)
        joints = {"planar": model.planar}
        for side in SIDES:
            for joint, q in zip(model.arm_joints[side], TUCKED[side]):
                joint.set_default_angle(q)
                joints[f"{side}_{joint.name()}"] = joint
        self._model = model
        return RobotModel(model.instance, BASE_BODY, joints)

    def set_start(self, plant, model: RobotModel, plant_context, x: float, y: float, yaw: float) -> None:
        set_planar_pose(model.joints["planar"], plant_context, x, y, yaw)
        for side in SIDES:
            for name, q in zip(ARM_JOINTS, TUCKED[side]):
                joint = model.joints[f"{side}_{name}"]
                joint.set_angle(plant_context, q)
                joint.set_angular_rate(plant_context, 0.0)

    def add_drivers(self, builder, plant, model: RobotModel):
        context = plant.CreateDefaultContext()
        instances = [self._model.instance, *self._model.arms.values()]
        base_frame = plant.GetBodyByName(BASE_BODY, self._model.instance).body_frame()
        spatial = plant.CalcSpatialInertia(context, base_frame, [i for inst in instances for i in plant.GetBodyIndices(inst)])
        yaw_inertia = float(spatial.CalcRotationalInertia().CopyToFullMatrix3()[2, 2])
        servo = builder.AddNamedSystem("servo", HolonomicTwistServo(
            plant, model.joints["planar"], plant.CalcTotalMass(context, instances), yaw_inertia))
        builder.Connect(plant.get_state_output_port(), servo.GetInputPort("plant_state"))
        builder.Connect(servo.GetOutputPort("generalized_force"), plant.get_applied_generalized_force_input_port())
        for side in SIDES:
            hold = builder.AddNamedSystem(f"{side}_arm_hold", ConstantVectorSource(tucked_state(plant, self._model, side)))
            builder.Connect(hold.get_output_port(), plant.get_desired_state_input_port(self._model.arms[side]))
        return servo.GetInputPort("command")

    def lidar_mounts(self, scenario) -> dict[str, LidarMount]:
        return {"ranges": self.lidar} if scenario.lidar.enabled else {}

    def add_sensors(self, builder, plant, scene_graph, model: RobotModel, scenario, seed: int):
        filter_self_collisions(plant, scene_graph, self._model)
        return {}

    def lidar_localisation(self, scenario) -> LidarLocalisationMount | None:
        """ICP on the front LIDAR (none when the scenario turns the LIDAR off)."""
        if not scenario.lidar.enabled:
            return None
        return LidarLocalisationMount("ranges", "planar", (2 * HALF_LENGTH, 2 * HALF_WIDTH))

    def skill_table(self, scenario) -> SkillTable:
        return movo_skill_table(scenario.world_data)
