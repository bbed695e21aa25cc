"""The Movo-like model in Drake: our holonomic base, torso and head, and two Kinova arms from ``example-robot-data``.

The dissertation's third robot (ch. 7) is a Kinova Movo: a holonomic base,
a torso and two Kinova arms. The body is ours (``package://groundplan/movo/movo.sdf``:
base, torso column, shoulder plate, head, with simple collision shapes); it
moves on a planar joint (x, y, yaw) to the world, driven by the holonomic
twist servo of :mod:`.movo_module`. The arms are Kinova's 6-DOF
``j2s6s200`` from ``kinova_description`` of the PyPI package
``example-robot-data`` (Kinova's ``kinova-ros``, BSD). Its meshes are
COLLADA, which Drake does not read: on first use :func:`kinova_urdf` copies
the description into the cache (:func:`groundplan.cache.cache_root`
``/robots``), converts the meshes to OBJ with the manipulation course's
``MakeDrakeCompatibleModel`` and gives them normals (:func:`~.description_cache.lighten_obj`), and drops the arms' mesh collision
geometry and the transmissions of its fixed finger joints: the arms stay tucked
within the base's outline, above the walls,
in this issue, so nothing can touch them (manipulation will give them
simple collision shapes).

:func:`add_movo` welds one arm either side of the shoulder plate, and gives
each arm joint a PD-controlled actuator (Drake's implicit PD at the plant's
step, Kinova's joint position mode) with the URDF's effort limits; the
Movo's controller compensates gravity, so gravity is off on the arms. The
arms hold :data:`TUCKED` through their desired-state ports (connected by the
robot module).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JointActuatorIndex, ModelInstanceIndex, PdControllerGains, PlanarJoint

from .description_cache import PACKAGE, convert_description, source_description
from .turtlebot import groundplan_parser

DESCRIPTION = Path("robots") / "kinova_description"
MODEL_VERSION = 5
"""Bump when the rewriting below changes, so a cached model is rebuilt."""
MOVO_URL = "package://groundplan/movo/movo.sdf"
BASE_BODY = "base_link"
ARM_JOINTS = tuple(f"j2s6s200_joint_{i}" for i in range(1, 7))
SIDES = ("left", "right")
X_TORSO_SHOULDER = {"left": RigidTransform(RollPitchYaw(0.0, np.pi / 2, 0.0), [0.0, 0.14, 0.62]),
                    "right": RigidTransform(RollPitchYaw(0.0, np.pi / 2, 0.0), [0.0, -0.14, 0.62])}
"""Each arm's base frame on the torso: on the shoulder plate's ends, its z axis pointing out to the side."""
TUCKED = {"left": (2.40, 1.35, 4.78, 2.71, 4.39, 0.55), "right": (-2.85, 5.24, 0.33, 2.62, 0.70, 2.51)}
"""The tucked pose of each arm (rad, joints 1..6), found by a search over the joint limits: every link
within the base's outline (0.50 x 0.44 m) and above 0.6 m, over the walls (0.4 m)."""
ARM_GAINS = PdControllerGains(p=200.0, d=20.0)
WRIST_GAINS = PdControllerGains(p=50.0, d=5.0)


def kinova_urdf() -> Path:
    """The Drake-readable Kinova arm URDF (built into the cache on first use, a few seconds)."""
    source = source_description(DESCRIPTION, Path("robots") / "kinova.urdf", "Movo's arms")
    return convert_description(f"kinova-v{MODEL_VERSION}", source, DESCRIPTION, "robots/kinova.urdf",
                               "*_from_dae.obj", _rewrite, "kinova_groundplan.urdf")  # Kinova's meshes are .dae


def _rewrite(tree: ET.ElementTree) -> ET.ElementTree:
    """The arms' mesh collision geometry and their fixed fingers' transmissions dropped; material names made
    unique; no gear ratios (Drake's PD acts on the joint)."""
    robot = tree.getroot()
    for link in robot.findall("link"):
        for collision in link.findall("collision"):
            link.remove(collision)
    for k, material in enumerate(robot.iter("material")):  # the URDF defines one name in two colours
        if material.get("name"):
            material.set("name", f"{material.get('name')}_{k}")
    fixed = {j.get("name") for j in robot.findall("joint") if j.get("type") == "fixed"}
    for transmission in robot.findall("transmission"):  # the fingers' joints are fixed in this URDF
        if any(j.get("name") in fixed for j in transmission.findall("joint")):
            robot.remove(transmission)
        for actuator in transmission.findall("actuator"):  # Drake models no gear ratio: the PD acts on the joint
            for reduction in actuator.findall("mechanicalReduction"):
                actuator.remove(reduction)
    return tree


@dataclass(frozen=True)
class MovoModel:
    """What :func:`add_movo` put into the plant: the body's instance and planar joint, each arm's instance and
    joints (by side)."""

    instance: ModelInstanceIndex
    planar: PlanarJoint
    arms: dict
    arm_joints: dict


def add_movo(plant: MultibodyPlant, name: str = "movo") -> MovoModel:
    """The Movo's body on a planar joint, and its two arms welded to the torso and servoed (before Finalize)."""
    parser = groundplan_parser(plant)
    parser.SetAutoRenaming(True)
    instance, = parser.AddModels(url=MOVO_URL)
    plant.RenameModelInstance(instance, name)
    planar = plant.AddJoint(PlanarJoint(f"{name}_planar", plant.world_frame(),
                                        plant.GetFrameByName(BASE_BODY, instance), np.zeros(3)))
    arm_parser = Parser(plant)
    arm_parser.SetAutoRenaming(True)
    arm_parser.package_map().Add(PACKAGE, str(kinova_urdf().parents[3]))
    torso = plant.GetFrameByName("torso", instance)
    arms, joints = {}, {}
    for side in SIDES:
        arm, = arm_parser.AddModels(str(kinova_urdf()))
        plant.RenameModelInstance(arm, f"{name}_{side}_arm")
        plant.WeldFrames(torso, plant.GetFrameByName("base", arm), X_TORSO_SHOULDER[side])
        plant.set_gravity_enabled(arm, False)
        arms[side] = arm
        joints[side] = tuple(plant.GetJointByName(j, arm) for j in ARM_JOINTS)
    _servo_arms(plant, arms)
    return MovoModel(instance, planar, arms, joints)


def _servo_arms(plant: MultibodyPlant, arms: dict) -> None:
    """PD gains on every arm actuator (the URDF's transmissions declare one per joint)."""
    arm_instances = set(arms.values())
    for i in range(plant.num_actuators()):  # GetJointActuatorIndices() is empty before Finalize
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() in arm_instances:
            wrist = actuator.joint().name()[-1] in "456"
            actuator.set_controller_gains(WRIST_GAINS if wrist else ARM_GAINS)


def filter_self_collisions(plant: MultibodyPlant, scene_graph, model: MovoModel) -> None:
    """Exclude contact among the Movo's own bodies (after Finalize): the torso stands on the base."""
    bodies = [plant.get_body(i) for inst in (model.instance, *model.arms.values()) for i in plant.GetBodyIndices(inst)]
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(plant.CollectRegisteredGeometries(bodies)))


def tucked_state(plant: MultibodyPlant, model: MovoModel, side: str) -> np.ndarray:
    """The desired state (positions, zero velocities, actuator order) that holds ``side``'s arm tucked."""
    order = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(model.arms[side])]
    q = np.array([TUCKED[side][ARM_JOINTS.index(name)] for name in order])
    return np.concatenate([q, np.zeros(len(q))])
