"""From fiducial detections to the OO-MDP state of the Cleanup domain (dissertation 3.3.3).

:class:`StateProjection` turns the latest tag detections into planar poses of
the robot and every block (each tag's body pose is ``X_WB = X_WT X_BT^-1``;
an entity keeps its last seen pose while its tag is out of view), and those
into the grid state the AMDP plans over: each position to its cell of the
level-1 grid (the doorway cell in a doorway, else the nearest interior cell
of its room) and the robot's yaw to the nearest of the four bearings. In a
corridor world (no grid) the state is the agent's continuous pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from ..planning.domains.cleanup import AGENT, BLOCK, DIRECTION, EAST, NORTH, SOUTH, WEST, X, Y
from ..planning.domains.corridor import YAW
from ..planning.oomdp import ObjectInstance, OOState
from ..worlds.cleanup_geometry import cell_of_point

if TYPE_CHECKING:
    from ..worlds.cleanup import World

BEARINGS = (EAST, NORTH, WEST, SOUTH)
CORRIDOR_RESOLUTION = 0.01
"""A corridor world's state keeps the agent's pose to 1 cm and 0.01 rad (continuous planning reads it)."""


def bearing_of(yaw: float) -> str:
    """The nearest of the four grid headings to ``yaw`` (rad, 0 = east)."""
    return BEARINGS[int(round(yaw / (math.pi / 2))) % 4]


@dataclass(frozen=True)
class TrackedTag:
    """Which entity a tag marks and where it sits on that entity's body (X_BT)."""

    entity: str
    X_BT: RigidTransform


@dataclass(frozen=True)
class ProjectedState:
    """Latest planar poses by entity name (W frame) and the symbolic state the planner reads (the grid
    state here; the pick-and-place state at a table), None until all are seen; ``joints``: the robot's arm
    joint positions, for a robot with an arm."""

    def __deepcopy__(self, memo) -> "ProjectedState":
        """A projected state is a value: share it."""
        return self

    poses: Mapping[str, np.ndarray]
    seen_at: Mapping[str, float]
    state: OOState | None
    joints: np.ndarray | None = None


def cleanup_ground_state(world: "World", agent: str, poses: Mapping[str, np.ndarray],
                         template: OOState) -> OOState | None:
    """The Cleanup grid state for continuous poses; None until every entity is seen, or if one is inside a wall.
    In a corridor world, the agent's continuous pose (x, y, yaw to :data:`CORRIDOR_RESOLUTION`)."""
    if world.corridor_map is not None:
        pose = poses.get(agent)
        if pose is None:
            return None
        return template.replace(template.object(agent).with_values(
            **{key: round(float(v) / CORRIDOR_RESOLUTION) * CORRIDOR_RESOLUTION for key, v in zip((X, Y, YAW), pose)}))
    objects = []
    for obj in template.objects_of_class(AGENT) + template.objects_of_class(BLOCK):
        pose = poses.get(obj.name)
        if pose is None:
            return None
        cell = cell_of_point(world, pose[0], pose[1])
        if cell is None:
            return None
        changes = {X: cell[0], Y: cell[1]}
        if obj.cls == AGENT:
            changes[DIRECTION] = bearing_of(pose[2])
        objects.append(obj.with_values(**changes))
    return template.replace(*objects)


def state_template(world: "World", agent: str = "agent0", at: tuple[float, float, float] | None = None) -> OOState:
    """Rooms, doors, the agent and every block of ``world``: the blocks in their cells, the agent in the cell of
    ``at`` (x, y, yaw in W) when given, else in a free room cell (positions the projection replaces)."""
    from ..planning.domains.cleanup import AgentSpec, CleanupConfig, CleanupLayout, ObjectSpec

    if world.corridor_map is not None:
        x, y, yaw = at if at is not None else (0.0, 0.0, 0.0)
        return OOState([ObjectInstance(agent, AGENT, x=float(x), y=float(y), yaw=float(yaw))])
    cells = [c for c in world.layout.region_at if world.layout.region_at[c] in world.layout.rooms]
    objects = []
    for block in world.blocks:
        cell = cell_of_point(world, block.x, block.y) or cells[0]
        objects.append(ObjectSpec(block.name, cell[0], cell[1], block.shape, block.colour))
    taken = {(o.x, o.y) for o in objects}
    agent_cell = (cell_of_point(world, at[0], at[1]) if at is not None else None) or next(c for c in cells if c not in taken)
    heading = bearing_of(at[2]) if at is not None else EAST
    placed = CleanupConfig(rooms=world.room_specs(), doors=world.door_specs(), objects=tuple(objects),
                           agent=AgentSpec(agent_cell[0], agent_cell[1], heading, agent), move_noise=0.0)
    return CleanupLayout(placed).initial_state()


class StateProjection(LeafSystem):
    """Detections in, ``projected`` (a :class:`ProjectedState`) out, updated at ``rate_hz``.

    Input ``detections``: a tuple of detections with ``tag_id`` and ``X_WT``.
    Output ``projected``: poses, when each was last seen, and the grid state
    (the agent and every block of the world; None until each has been seen).
    """

    def __init__(self, world: "World", agent: str, tags: Mapping[int, TrackedTag], rate_hz: float,
                 offset_s: float = 0.0):
        super().__init__()
        self._world, self._agent = world, agent
        self._tags = dict(tags)
        self._template = state_template(world, agent)
        self.detections_port = self.DeclareAbstractInputPort("detections", AbstractValue.Make(()))
        self._index = self.DeclareAbstractState(AbstractValue.Make(ProjectedState({}, {}, None)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / rate_hz, offset_s, self._update)
        self.DeclareStateOutputPort("projected", self._index)

    def _update(self, context, state) -> None:
        previous: ProjectedState = context.get_abstract_state(self._index).get_value()
        poses, seen = dict(previous.poses), dict(previous.seen_at)
        for detection in self.detections_port.Eval(context):
            tag = self._tags.get(detection.tag_id)
            if tag is None:
                continue
            X_WB = detection.X_WT.multiply(tag.X_BT.inverse())
            R = X_WB.rotation().matrix()
            poses[tag.entity] = np.array([X_WB.translation()[0], X_WB.translation()[1], math.atan2(R[1, 0], R[0, 0])])
            seen[tag.entity] = context.get_time()
        grid = cleanup_ground_state(self._world, self._agent, poses, self._template)
        state.get_mutable_abstract_state(self._index).set_value(
            ProjectedState(poses, seen, grid if grid is not None else previous.state))
