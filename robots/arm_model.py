"""What a table arm put into a plant, and the two things every arm model needs after Finalize.

:class:`ArmModel` is the record an arm's ``add_*`` returns (Baxter's
:func:`~.baxter_model.add_baxter`); :func:`filter_self_collisions` and
:func:`actuated_joint_order` work on any of them.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.geometry import CollisionFilterDeclaration
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex


@dataclass(frozen=True)
class ArmModel:
    """A table arm in a plant: its model instance, its 7 arm joints and its 2 finger joints."""

    instance: ModelInstanceIndex
    arm_joints: tuple
    finger_joints: tuple


def filter_self_collisions(plant: MultibodyPlant, scene_graph, model: ArmModel) -> None:
    """Exclude contact among the arm's own bodies (after Finalize). The URDF's collision shapes of links
    that are not neighbours overlap at every pose (the shoulder cylinders and the torso mesh, the finger
    boxes); the arm's paths are checked against its body by the planner's collision checker instead."""
    bodies = [plant.get_body(index) for index in plant.GetBodyIndices(model.instance)]
    geometries = plant.CollectRegisteredGeometries(bodies)
    scene_graph.collision_filter_manager().Apply(CollisionFilterDeclaration().ExcludeWithin(geometries))


def actuated_joint_order(plant: MultibodyPlant, model: ArmModel) -> list[str]:
    """The joints of ``model``'s actuators in actuator order (the layout of its desired-state port)."""
    return [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(model.instance)]
