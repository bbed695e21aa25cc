"""The Franka Emika Panda's real model in Drake: the URDF of ``example-robot-data``, made readable once.

The PyPI package ``example-robot-data`` ships ``panda_description``
(its README: upstream ``frankaemika/franka_ros``, ``franka_description``,
licence Apache-2.0, the LICENSE file beside it): the arm's 7 revolute joints
with Franka's joint, velocity and effort limits and inertias, the Franka Hand
and its two prismatic fingers (0 to 40 mm each), COLLADA visual meshes and
STL collision meshes (box shapes for the fingers: screw mount, sledge,
diagonal and the rubber tip that grasps). On first use :func:`panda_urdf`
copies the description into the cache and converts its meshes to OBJ
(:func:`groundplan.robots.description_cache.convert_description`, about 2 s),
then rewrites the URDF for the work here:

- ``safety_controller`` tags (Drake ignores them, with a warning each) are
  dropped;
- the second finger's ``<mimic>`` is dropped: each finger has its own
  actuator and the driver commands them symmetrically (as the Franka Hand's
  single motor drives both);
- the fingers' collision shapes get Coulomb friction 1.0 (Drake's
  ``drake:proximity_properties``), the rubber of the real fingertips, so a
  grasp holds a block by friction alone;
- each rubber tip gets four small spheres at the corners of its gripping
  face (:data:`PAD_SPHERE`): under point contact a box pressed on a box
  touches at one point, about which a held block swings like a pendulum (and
  lands on its side in the bin); four points hold it as the rubber's area
  does.

:func:`add_panda` welds ``panda_link0`` onto a stand (a box under the base,
part of the world) at ``X_WBase``, adds an actuator on every joint (the URDF
declares no transmissions) with the URDF's effort limits, and gives each PD
gains: Drake's PD-controlled actuators, run implicitly at the plant's step,
stand for the joint impedance controller behind libfranka's joint position
interface. That controller compensates gravity, so gravity is disabled on
the robot's model instance (not on the blocks it carries).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import PdControllerGains

from ..planning.motion.joint_space import JointLimits
from .table_arm import TableArm
from .arm_model import ArmModel
from .description_cache import PACKAGE, convert_description, source_description

DESCRIPTION = Path("robots") / "panda_description"
MODEL_VERSION = 3
"""Bump when the rewriting below changes, so a cached model is rebuilt."""

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
FINGER_OPEN = 0.03
"""Each finger's opening from closed while open (m; the URDF allows 0.04): the pads stand 60 mm apart, 10 mm
clear of a 40 mm block on each side, and their outer faces 45 mm from the block's centre, clear of a
neighbour put down 70 mm away."""
FINGER_FRICTION = 1.0
PAD_SPHERE = 0.0015
"""The radius of the spheres at the corners of each rubber tip's gripping face (m), flush with the face."""
HAND_FRAME = "panda_hand_tcp"
"""The URDF's tool centre point: 0.1034 m beyond the hand along its z, between the rubber tips' centres."""
HAND_BODY = "panda_hand"
X_HC = RigidTransform([0.05, 0.0, 0.04])
"""The wrist camera on the hand (a RealSense-style mount beside the hand, which spans x within 31.5 mm),
looking along the hand's z like Drake's cameras look along theirs."""

ARM_GAINS = PdControllerGains(p=600.0, d=50.0)
"""Joint position servo of joints 1-4 (N m/rad, N m s/rad; effort limit 87 N m)."""
WRIST_GAINS = PdControllerGains(p=150.0, d=10.0)
"""Joints 5-7 (effort limit 12 N m)."""
FINGER_GAINS = PdControllerGains(p=500.0, d=5.0)
"""The fingers squeeze a 40 mm block with 500 N/m times the 20 mm each is held from closed: 10 N a finger."""

STAND = Box(0.25, 0.25, 0.75)
"""The stand the base is welded to, its top 5 mm below the base (so the base's hull never touches it)."""

PERIOD_S = 0.05
LIMITS = JointLimits(velocity=tuple(0.5 * v for v in (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61)),
                     acceleration=(2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0),
                     jerk=(12.0, 12.0, 12.0, 12.0, 20.0, 20.0, 20.0))
"""Half of Franka's velocity limits (the URDF's); accelerations and jerks far below Franka's (15 rad/s^2 and
7500 rad/s^3 for joint 1) so the PD servo follows the timed path within a few milliradians."""
HOME = (0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.7854)
"""Above the table, the hand looking down with its fingers closing along W's y (near Franka's ``ready`` pose)."""
X_WBASE = RigidTransform([0.20, 0.30, 0.75])
"""On a stand beside the table's near edge (x 0.45), level with its top, facing +x: the reveal area, the aside
area and the bin lie 0.4 to 0.65 m away, where the arm reaches down with the hand upright."""


def panda_urdf() -> Path:
    """The Drake-readable, rewritten Panda URDF (built into the cache on first use)."""
    source = source_description(DESCRIPTION, Path("urdf") / "panda.urdf", "Panda")
    return convert_description(f"panda-v{MODEL_VERSION}", source, DESCRIPTION, "urdf/panda.urdf",
                               "*_from_dae.obj", _rewrite, "panda_groundplan.urdf")


def _rewrite(tree: ET.ElementTree) -> ET.ElementTree:
    """Drop safety controllers and the finger's mimic; give the fingers' collision shapes :data:`FINGER_FRICTION`
    and their rubber tips corner spheres."""
    robot = tree.getroot()
    robot.set("xmlns:drake", "http://drake.mit.edu")
    for joint in robot.findall("joint"):
        for tag in ("mimic", "safety_controller"):
            for child in joint.findall(tag):
                joint.remove(child)
    for link in robot.findall("link"):
        if not link.get("name").endswith("finger"):
            continue
        _add_pad_spheres(link)
        for collision in link.findall("collision"):
            properties = ET.SubElement(collision, "drake:proximity_properties")
            for name in ("drake:mu_static", "drake:mu_dynamic"):
                ET.SubElement(properties, name, value=f"{FINGER_FRICTION}")
    return tree


def _add_pad_spheres(finger: ET.Element) -> None:
    """Four :data:`PAD_SPHERE` spheres inside the corners of the gripping face of ``finger``'s rubber tip (its
    collision box farthest along the finger; the face nearer the hand's centre line, at y = 0)."""
    def origin(collision):
        return [float(v) for v in collision.find("origin").get("xyz").split()]

    tip = max((c for c in finger.findall("collision") if c.find("geometry/box") is not None),
              key=lambda c: origin(c)[2])
    x, y, z = origin(tip)
    sx, sy, sz = (float(v) for v in tip.find("geometry/box").get("size").split())
    face_y = y - sy / 2 if y > 0 else y + sy / 2
    inward = 1.0 if y > 0 else -1.0
    for dx in (-1.0, 1.0):
        for dz in (-1.0, 1.0):
            sphere = ET.SubElement(finger, "collision")
            centre = (dx * (sx / 2 - PAD_SPHERE), face_y + inward * PAD_SPHERE, z + dz * (sz / 2 - PAD_SPHERE))
            ET.SubElement(sphere, "origin", xyz=" ".join(f"{v:.6g}" for v in centre), rpy="0 0 0")
            ET.SubElement(ET.SubElement(sphere, "geometry"), "sphere", radius=f"{PAD_SPHERE}")


def effort_limits(urdf: Path) -> dict[str, float]:
    """Each moving joint's effort limit in ``urdf`` (N m or N)."""
    return {joint.get("name"): float(joint.find("limit").get("effort"))
            for joint in ET.parse(urdf).getroot().findall("joint") if joint.find("limit") is not None}


def add_panda(plant: MultibodyPlant, X_WBase: RigidTransform, name: str = "panda") -> ArmModel:
    """Parse the Panda into ``plant`` (before Finalize), weld its base on a stand at ``X_WBase``, actuate and
    servo every joint."""
    urdf = panda_urdf()
    parser = Parser(plant)
    parser.package_map().Add(PACKAGE, str(urdf.parents[3]))
    instance, = parser.AddModels(str(urdf))
    plant.RenameModelInstance(instance, name)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0", instance), X_WBase)
    X_WS = X_WBase @ RigidTransform([0.0, 0.0, -STAND.height() / 2 - 0.005])
    world = plant.world_body()
    plant.RegisterCollisionGeometry(world, X_WS, STAND, f"{name}_stand", CoulombFriction(0.6, 0.6))
    plant.RegisterVisualGeometry(world, X_WS, STAND, f"{name}_stand", [0.3, 0.3, 0.32, 1.0])
    arm = tuple(plant.GetJointByName(j, instance) for j in ARM_JOINTS)
    fingers = tuple(plant.GetJointByName(j, instance) for j in FINGER_JOINTS)
    gains = 4 * [ARM_GAINS] + 3 * [WRIST_GAINS] + 2 * [FINGER_GAINS]
    efforts = effort_limits(urdf)
    for joint, joint_gains in zip(arm + fingers, gains):
        actuator = plant.AddJointActuator(f"{joint.name()}_motor", joint, efforts[joint.name()])
        actuator.set_controller_gains(joint_gains)
    plant.set_gravity_enabled(instance, False)
    return ArmModel(instance, arm, fingers)


PANDA = TableArm("panda", add_panda, X_WBASE, ARM_JOINTS, FINGER_JOINTS, (1.0, 1.0), FINGER_OPEN, 0.0, HAND_FRAME,
                 HOME, LIMITS, PERIOD_S, 0.005, 0.005, tuple(X_HC.translation() - (0.0, 0.0, 0.1034)), 0.025)
"""The Panda at the table for the planner, the skills and the driver: fingers both open along +q from pads that
touch when closed; a held block's centre 5 mm beyond the tool centre point (the grasp is 5 mm above it); a
finger nearer than 25 mm to closed has closed (open 30 mm, 19.5-20 mm holding a 4 cm block)."""
