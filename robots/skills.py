"""The robot-neutral skill interface: a leaf subtask plus an observation in, commands out (design card, Skill).

A robot module supplies a :data:`SkillTable`: the name of each leaf node of
the hierarchy (``agentToRegion``, ``blockToRegion``, ``gridStep``) mapped to
a factory that builds the :class:`Skill` executing one invocation. The skill
executor looks skills up there by node name and steps the running one at
the robot's control rate with an :class:`Observation`; a skill returns a
command for the robot's command port and its status, and declares what it
is doing (the block it moves, whether it grasps it, since when it has been
pushing it) so that the executor's events and an episode's perturbations
need not know skill classes. Motion planning inside
a skill goes through :func:`groundplan.planning.deferred.deferred_call`, so
it never delays a control tick.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from enum import Enum
from typing import Callable, Mapping

import numpy as np

from ..planning.amdp import Invocation


class SkillStatus(Enum):
    """How a skill's tick ended: still running, done, or failed (``GRASP_EMPTY``: the gripper closed on
    nothing, a failure the table's benchmark counts as a missed grasp)."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"
    GRASP_EMPTY = "grasp_empty"

    @property
    def failed(self) -> bool:
        return self in (SkillStatus.FAILED, SkillStatus.GRASP_EMPTY)


@dataclass(frozen=True)
class Observation:
    """What a skill sees each tick: sim time, the robot's base pose (x, y, yaw in W), the objects'
    planar poses by name (W), and the robot's joint positions when it has an arm."""

    def __deepcopy__(self, memo) -> "Observation":
        """An observation is a value: share it."""
        return self


    time: float
    robot: np.ndarray
    objects: Mapping[str, np.ndarray]
    joints: np.ndarray | None = None


class Skill(ABC):
    """A leaf subtask being executed; ``path`` is its current planned path (for display), ``failure`` why it failed."""

    name = "skill"
    path = None
    failure: str | None = None
    completes_after_goal = False
    """True for a skill that finishes its motion even once the planner's goal holds (a one-cell grid move)."""
    repeats_while_asked = True
    """False for a skill whose effect the robot can only see after it looks again (a pick and place): once
    done, it is not started again for the same leaf, and the robot holds still until the planner's leaf changes."""
    block: str | None = None
    """The block this skill moves (a push, a pick and place); None for a skill that moves only the robot."""
    grasps = False
    """True for a skill that closes a gripper on its block: its finishing is a grasp that held."""

    @property
    def pushing_since(self) -> float | None:
        """The sim time the skill began pushing its block ahead of the robot (the moment Figure 3.6's person
        may lift it away), or None while it is not pushing."""
        return None

    @abstractmethod
    def step(self, obs: Observation) -> tuple[tuple[float, ...], SkillStatus]:
        """The command for this tick and whether the skill is running, done or failed."""


class SkillEventKind(Enum):
    """What happened to a leaf's skill (:class:`SkillEvent`)."""

    STARTED = "started"
    RECOVERING = "recovering"
    """The robot's recovery skill started after repeated failures."""
    FINISHED = "finished"
    FAILED = "failed"
    GRASP_EMPTY = "grasp_empty"
    """The skill failed: its grasp closed on nothing."""
    GAVE_UP = "gave_up"
    """The skill failed as often as the scenario allows: the executor stops trying the leaf."""


@dataclass(frozen=True)
class SkillEvent:
    """One event of the skill executor at sim time ``t``: the leaf, the skill's name, why it failed or gave up
    (None otherwise) and whether the skill grasps its block (a finished grasping skill is a grasp that held)."""

    t: float
    kind: SkillEventKind
    leaf: Invocation | None
    skill: str
    reason: str | None = None
    grasps: bool = False

    def __str__(self) -> str:
        return f"{self.leaf}: {self.reason}" if self.reason else f"{self.leaf}: {self.skill} {self.kind.value}"


SkillFactory = Callable[[Invocation, Observation, int], Skill]
"""Builds the skill for one invocation of its node, from the observation when it starts and a seed."""
SkillTable = Mapping[str, SkillFactory]
