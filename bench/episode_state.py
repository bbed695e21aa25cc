"""An episode under way, as the runner, its success checks and its perturbations see it; how a task ended.

:class:`Episode` is the state :func:`groundplan.bench.episode.run_station_episode`
hands each :class:`SuccessCheck` (:mod:`.checks`) and each perturbation
(:mod:`.perturbations`): the station and its root Context, the task running
and the tasks ended so far. Kept apart from the runner so the checks and
perturbations depend on it, not on the runner.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ..planning.domains.cleanup_binding import BindingError, bound
from ..planning.task_spec import GoalSpec, TaskSpec
from ..robots.skills import Skill
from ..robots.turtlebot import body_pose_2d
from ..systems.station import AGENT, Station


@dataclass(frozen=True)
class Verdict:
    """How a task ended: ``true_goal_holds`` is the ground truth where a check looked at it (else ``success``)."""

    success: bool
    reason: str
    true_goal_holds: bool | None = None


class SuccessCheck(ABC):
    """Decides when a task has ended and how; :meth:`begin` is told of each new task."""

    def begin(self, episode: "Episode") -> None:
        """A task was given (reset what is measured per task)."""

    @abstractmethod
    def verdict(self, episode: "Episode") -> Verdict | None:
        """None while the task goes on; else how it ended."""


@dataclass
class TaskResult:
    """How one task of an episode ended: success is the checks' verdict, ``true_goal_holds`` the ground truth."""

    spec: TaskSpec | None
    success: bool
    true_goal_holds: bool
    reason: str
    given_at: float
    ended_at: float


class Episode:
    """An episode under way, as its checks and perturbations see it: the station and root Context, the task
    running (``spec``, None between tasks) since ``given_at``, and the tasks ended so far."""

    def __init__(self, station: Station, context, checks: Sequence[SuccessCheck],
                 on_task: Callable[[int, TaskSpec], None] | None):
        self.station, self.context, self._checks, self._on_task = station, context, checks, on_task
        self.spec: TaskSpec | None = None
        self.refused: str | None = None
        """Why the running task was refused when it was given (a goal that binds to nothing), or None."""
        self.given_at = 0.0
        self.tasks: list[TaskResult] = []
        plant = station.plant
        self._plant_context = plant.GetMyContextFromRoot(context)
        self._bodies = {AGENT: plant.GetBodyByName(station.robot_model.base_body, station.robot_model.instance)}
        self._bodies.update({name: plant.GetBodyByName("block", plant.GetModelInstanceByName(name))
                             for name in station.block_joints})

    @property
    def now(self) -> float:
        return self.context.get_time()

    @property
    def planner(self):
        """The task planner's memory (:class:`groundplan.systems.task_planner.PlannerMemory`)."""
        return self.station.planner.memory(self.context)

    @property
    def skill(self) -> Skill | None:
        """The skill the executor runs now."""
        return self.station.executor.memory(self.context).skill

    def true_pose(self, entity: str) -> np.ndarray:
        """(x, y, yaw) in W of the robot (``AGENT``) or a Cleanup block, from the plant."""
        return body_pose_2d(self.station.plant.EvalBodyPoseInWorld(self._plant_context, self._bodies[entity]))

    def symbolic_state(self):
        """The symbolic state the robot sees now (its projection's), or the world's at the start before the first
        projection."""
        projected = self.station.projection.GetOutputPort("projected").Eval(
            self.station.projection.GetMyContextFromRoot(self.context))
        return projected.state if projected.state is not None else self.station.world.state_template(AGENT)

    def give_task(self, spec: TaskSpec | None) -> None:
        """Give the robot ``spec`` now (preempting nothing: end the running task first); a goal not bound where it
        was given is bound here, once, in the state the robot sees (the planner and the checks read it). One
        that cannot be bound ends at once with the binder's reason; the robot is given no task."""
        self.refused = None
        if isinstance(spec, GoalSpec):
            try:
                spec = bound(spec, self.symbolic_state())
            except BindingError as err:
                self.refused = str(err)
        self.station.set_task(self.context, None if self.refused else spec)
        self.spec, self.given_at = spec, self.now
        for check in self._checks:
            check.begin(self)
        if self._on_task is not None:
            self._on_task(len(self.tasks), spec)

    def end_task(self, verdict: Verdict) -> None:
        """End the running task with ``verdict``."""
        truth = verdict.success if verdict.true_goal_holds is None else verdict.true_goal_holds
        self.tasks.append(TaskResult(self.spec, verdict.success, truth, verdict.reason, self.given_at, self.now))
        self.spec = None

    def verdict(self, limit_s: float) -> Verdict | None:
        """How the running task has ended, if it has (see the module docstring)."""
        if self.refused:
            return Verdict(False, self.refused, False)
        memory = self.planner
        if memory.spec != self.spec:
            return None  # the planner has not taken the task yet (its next tick does)
        if memory.error:
            return Verdict(False, memory.error, False)
        executor = self.station.executor.memory(self.context)
        if executor.gave_up:
            return Verdict(False, str(executor.events.last()), False)
        for check in self._checks:
            verdict = check.verdict(self)
            if verdict is not None:
                return verdict
        if self.now >= self.given_at + limit_s - 1e-9:
            return Verdict(False, f"time out after {limit_s:.0f} s of sim time", False)
        return None
