"""From fiducial detections to the OO-MDP state of the Cleanup domain (dissertation 3.3.3).

:class:`StateProjection` turns the latest tag detections into planar poses of
the robot and every block (each tag's body pose is ``X_WB = X_WT X_BT^-1``;
an entity keeps its last seen pose while its tag is out of view), and those
into the symbolic state the planner reads, by the world's own projection
(``world.ground_state``: the Cleanup grid state, :mod:`groundplan.worlds.cleanup`;
a corridor world's continuous agent pose, :mod:`groundplan.worlds.corridor`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from ..planning.oomdp import OOState
from ..worlds.world import World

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


class StateProjection(LeafSystem):
    """Detections in, ``projected`` (a :class:`ProjectedState`) out, updated at ``rate_hz``.

    Input ``detections``: a tuple of detections with ``tag_id`` and ``X_WT``.
    Output ``projected``: poses, when each was last seen, and the grid state
    (the agent and every block of the world; None until each has been seen).
    """

    def __init__(self, world: World, agent: str, tags: Mapping[int, TrackedTag], rate_hz: float,
                 offset_s: float = 0.0):
        super().__init__()
        self._world, self._agent = world, agent
        self._tags = dict(tags)
        self._template = world.state_template(agent)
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
        grid = self._world.ground_state(self._agent, poses, self._template)
        state.get_mutable_abstract_state(self._index).set_value(
            ProjectedState(poses, seen, grid if grid is not None else previous.state))
