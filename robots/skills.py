"""The robot-neutral skill interface: a leaf subtask plus an observation in, commands out (design card, Skill).

A robot module supplies a :data:`SkillTable`: the name of each leaf node of
the hierarchy (``agentToRegion``, ``blockToRegion``, ``gridStep``) mapped to
a factory that builds the :class:`Skill` executing one invocation. The skill
executor looks skills up there by node name and steps the running one at
the robot's control rate with an :class:`Observation`; a skill returns a
command for the robot's command port and its status. Motion planning inside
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
    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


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

    @abstractmethod
    def step(self, obs: Observation) -> tuple[tuple[float, ...], SkillStatus]:
        """The command for this tick and whether the skill is running, done or failed."""


SkillFactory = Callable[[Invocation, Observation, int], Skill]
"""Builds the skill for one invocation of its node, from the observation when it starts and a seed."""
SkillTable = Mapping[str, SkillFactory]
