"""Baxter's real model in Drake: the URDF of ``example-robot-data``, made readable once, left arm active.

The PyPI package ``example-robot-data`` ships Rethink Robotics'
``baxter_description`` (BSD; joint limits, inertias, the electric parallel
gripper) with COLLADA meshes, which Drake does not read. On first use
:func:`baxter_urdf` copies the description into the cache
(:func:`groundplan.cache.cache_root` ``/robots``), converts its meshes to OBJ
with the MIT manipulation course's ``MakeDrakeCompatibleModel`` (trimesh and
pycollada; about 3 s), gives the meshes vertex normals (Drake's VTK renderer
needs them), decimates the heaviest and rewrites the URDF for the work here:

- the right arm, its gripper and the head pan are welded still, the arm at
  Rethink's ``tuck_arms`` pose (baxter_tools ``tuck_arms.py``), so only the
  left arm (7 revolute joints) and its two finger joints move;
- the fingers' ``<mimic>`` is dropped: each finger has its own actuator and
  the driver commands them symmetrically;
- transmissions of welded joints are removed.

The left gripper carries the paddle tips (``paddle_tip``): its fingers open
from 16 mm to 58 mm between the pads, which holds a 40 mm block with 9 mm to
spare on each side; the right gripper's half-round tips open to 48 mm.

:func:`add_baxter` welds the base to the world, adds actuators on the left
arm's joints (the URDF declares transmissions only for the fingers) with the
URDF's effort limits, and gives every actuator PD gains: Drake's
PD-controlled actuators, run implicitly at the plant's step, are the joint
position servo of Baxter's position mode. Baxter's controller compensates
gravity for the arm, so gravity is disabled on the robot's model instance
(not on the blocks it carries).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains

from .arm_model import ArmModel
from .description_cache import PACKAGE, convert_description, source_description

DESCRIPTION = Path("robots") / "baxter_description"
MODEL_VERSION = 4
"""Bump when the rewriting below changes, so a cached model is rebuilt."""

ARM_JOINTS = tuple(f"left_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2"))
FINGER_JOINTS = ("l_gripper_l_finger_joint", "l_gripper_r_finger_joint")
FINGER_OPEN = 0.020833
"""Each finger's travel from closed (URDF limit): the pads are 16 mm apart closed, 58 mm open."""
PAD_GAP_CLOSED = 0.016
HAND_FRAME = "left_gripper"
"""The URDF's ``left_endpoint`` frame: between the finger pads, 13 cm beyond the gripper base, z along the fingers."""
CAMERA_BODY = "left_hand_camera_axis_link"
"""The hand camera's frame with z along the hand's z (out through the gripper), as Drake's cameras look."""

TUCKED_RIGHT = {"right_s0": 1.0, "right_s1": -2.07, "right_e0": -3.0, "right_e1": 2.55, "right_w0": 0.0,
                "right_w1": 0.01, "right_w2": 0.0}
"""Rethink's ``tuck_arms.py`` tuck pose of the right arm."""
WELDED = {**TUCKED_RIGHT, "head_pan": 0.0, "r_gripper_l_finger_joint": 0.0, "r_gripper_r_finger_joint": 0.0}

ARM_GAINS = PdControllerGains(p=400.0, d=40.0)
"""Joint position servo (N m/rad, N m s/rad), stiff enough to hold a 50 g block within a millimetre."""
WRIST_GAINS = PdControllerGains(p=100.0, d=8.0)
FINGER_GAINS = PdControllerGains(p=300.0, d=6.0)
FINGER_EFFORT = 20.0
"""The URDF's finger effort limit (N); the fingers squeeze a block with at most this force."""


def baxter_urdf() -> Path:
    """The Drake-readable, rewritten Baxter URDF (built into the cache on first use)."""
    source = source_description(DESCRIPTION, Path("urdf") / "baxter.urdf", "Baxter")
    return convert_description(f"baxter-v{MODEL_VERSION}", source, DESCRIPTION, "urdf/baxter.urdf",
                               "*_from_DAE.obj", _rewrite, "baxter_groundplan.urdf")


def _rewrite(tree: ET.ElementTree) -> ET.ElementTree:
    """Weld :data:`WELDED` at their angles (folded into the joint origin), drop mimics and dead transmissions."""
    robot = tree.getroot()
    for joint in robot.findall("joint"):
        name = joint.get("name")
        mimic = joint.find("mimic")
        if mimic is not None:
            joint.remove(mimic)
        if name not in WELDED:
            continue
        origin = joint.find("origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        axis = np.array([float(v) for v in joint.find("axis").get("xyz").split()])
        X_PJ = RigidTransform(RollPitchYaw(rpy), xyz)
        angle = WELDED[name]
        if joint.get("type") == "prismatic":
            X_JC = RigidTransform(axis * angle)
        else:
            X_JC = RigidTransform(RotationMatrix(_axis_angle(axis, angle)))
        X_PC = X_PJ @ X_JC
        origin.set("xyz", " ".join(f"{v:.9g}" for v in X_PC.translation()))
        origin.set("rpy", " ".join(f"{v:.9g}" for v in RollPitchYaw(X_PC.rotation()).vector()))
        joint.set("type", "fixed")
        for tag in ("axis", "limit", "dynamics", "safety_controller", "calibration"):
            for child in joint.findall(tag):
                joint.remove(child)
    for transmission in robot.findall("transmission"):
        if any(j.get("name") in WELDED for j in transmission.findall("joint")):
            robot.remove(transmission)
    return tree


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation matrix about the unit ``axis`` by ``angle``."""
    k = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


def add_baxter(plant: MultibodyPlant, X_WBase: RigidTransform, name: str = "baxter") -> ArmModel:
    """Parse Baxter into ``plant`` (before Finalize), weld its base at ``X_WBase``, actuate and servo it."""
    parser = Parser(plant)
    parser.package_map().Add(PACKAGE, str(baxter_urdf().parents[3]))
    instance, = parser.AddModels(str(baxter_urdf()))
    plant.RenameModelInstance(instance, name)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base", instance), X_WBase)
    arm = tuple(plant.GetJointByName(j, instance) for j in ARM_JOINTS)
    fingers = tuple(plant.GetJointByName(j, instance) for j in FINGER_JOINTS)
    for joint in arm:
        effort = 50.0 if joint.name()[-2] in "se" else 15.0  # the URDF's limits: shoulder/elbow 50, wrist 15 N m
        actuator = plant.AddJointActuator(f"{joint.name()}_motor", joint, effort)
        actuator.set_controller_gains(ARM_GAINS if effort == 50.0 else WRIST_GAINS)
    for i in range(plant.num_actuators()):  # GetJointActuatorIndices() is empty before Finalize
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() == instance and actuator.joint().name() in FINGER_JOINTS:
            actuator.set_controller_gains(FINGER_GAINS)
    plant.set_gravity_enabled(instance, False)
    return ArmModel(instance, arm, fingers)
