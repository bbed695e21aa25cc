"""The skill executor LeafSystem: leaf subtasks in, robot commands out at the control rate.

Inputs ``leaf_subtask`` (an :class:`Invocation` from the planner) and
``state`` (the projected poses). Skills come from the robot's skill table
(:mod:`groundplan.robots.skills`), looked up by the leaf's node name. A new
leaf starts its skill; a skill that finishes while the planner still asks
for the same leaf (the abstract state has not changed yet) starts again from
where things are, unless it says it must not (``Skill.repeats_while_asked``:
a pick and place whose effect is only seen on the next scan); a one-cell grid step finishes its move even after its
goal cell is reached (``Skill.completes_after_goal``). Every start, end,
failure and give-up is a typed :class:`~groundplan.robots.skills.SkillEvent`
in the executor's memory (a persistent :class:`~.log.Log`, so a cloned
Context's events are its own); runners read them, not messages. A running skill is
committed to (Algorithm 1 executes a subtask until it terminates): a new
leaf replaces it only once it ends or
when an object other than the robot has changed region since it started (the
world changed under it). A skill that fails is retried after
``retry_delay_s`` of standing still, and after the third failure in a row
and every second one after it (a recovery takes a try's place in the window
of three) the robot first runs the robot's recovery skill (backing away) so that the
next attempt starts from a freer pose; once the leaf's skill has failed
``retries`` + 1 times in a row the executor gives up on the leaf (an event
with the skill's reason: the task fails with it) and holds the robot still.

Each tick is a transaction (:mod:`groundplan.planning.deferred`): when a
skill asks for a motion plan that is not due yet, everything the tick changed
is discarded, the robot is held still and the tick is replayed with the same
leaf and observation until the plan is due, so no control tick ever waits
for OMPL. Output ``command``: the robot's command vector, held in discrete
state and updated every control period, as a real base receives it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from ..planning.amdp import Invocation
from ..planning.deferred import PendingPlan, PlanPending, Transaction, run_transaction
from ..robots.skills import Observation, Skill, SkillEvent, SkillEventKind, SkillFactory, SkillStatus, SkillTable
from .log import Log
from .state_projection import ProjectedState


RECOVER_EVERY = 3
"""The robot's recovery skill runs once this many tries of a leaf in a row, a recovery counting as one, have
failed: after failures 3, 5, 7, ... (the cadence of the original executor; recovering only after every third
failure, 3, 6, 9, left Turtlebot doorway pushes failing that the earlier recovery frees)."""


@dataclass
class ExecutorMemory:
    """The executor's state in the Context; ``pending`` and ``frozen`` belong to a tick being replayed.

    ``failed_tries`` counts the current leaf's failed skills in a row (its
    recovery runs do not count), ``gave_up`` is set once they exceed the
    executor's ``retries``; ``events`` is every :class:`SkillEvent` so far.
    ``tries_by_leaf`` keeps the failed tries and recoveries of the task's other
    leaves while the planner is on another one: a recovery that backs the robot
    out of a region makes the planner send it back there first, and coming back
    to the failing leaf must not start its count again (it would retry forever).
    The tries count while the world stays as it was: once an object other than
    the robot is in another region than at the last try (a person moved the
    block), they start again.
    """

    leaf: Invocation | None = None
    skill: Skill | None = None
    recovering: bool = False
    starts: int = 0
    failed_tries: int = 0
    recoveries: int = 0
    tries_by_leaf: dict = field(default_factory=dict)
    retry_at: float = 0.0
    finished: bool = False
    gave_up: bool = False
    block_regions: dict = field(default_factory=dict)
    pending: list[PendingPlan] = field(default_factory=list)
    frozen: tuple | None = None
    events: Log = field(default_factory=Log)
    plan_waits: int = 0


class SkillExecutor(LeafSystem):
    """Runs the skill of the current leaf subtask; ``command`` out at ``rate_hz``.

    ``region_of(x, y)`` names the region of a point (to notice the world
    changing under a running skill); ``recovery(leaf, obs, seed)`` builds the
    skill run after repeated failures; ``robot`` is the agent's entity name in the
    projected state; ``retries``: how many times a leaf's failed skill is
    started again before the executor gives up on the leaf. Numeric parameter
    ``blocking`` as in the planner system.
    """

    def __init__(self, skills: SkillTable, robot: str, command_size: int, rate_hz: float,
                 region_of: Callable[[float, float], str | None], recovery: SkillFactory | None = None,
                 latency_s: float = 0.1, seed: int = 0, retry_delay_s: float = 1.0, retries: int = 9):
        super().__init__()
        self._skills: Mapping = dict(skills)
        self._robot, self._region_of, self._recovery = robot, region_of, recovery
        self._latency, self._seed, self._retry_delay, self._retries = latency_s, seed, retry_delay_s, retries
        self._hold = np.zeros(command_size)
        self.leaf_port = self.DeclareAbstractInputPort("leaf_subtask", AbstractValue.Make(None))
        self.state_port = self.DeclareAbstractInputPort("state", AbstractValue.Make(ProjectedState({}, {}, None)))
        self._blocking = self.DeclareNumericParameter(BasicVector([1.0]))
        self._command = self.DeclareDiscreteState(command_size)
        self._memory = self.DeclareAbstractState(AbstractValue.Make(ExecutorMemory()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / rate_hz, 0.0, self._tick)
        self.DeclareStateOutputPort("command", self._command)
        self.DeclareAbstractOutputPort("planned_path", lambda: AbstractValue.Make(None), self._calc_path,
                                       prerequisites_of_calc={self.abstract_state_ticket(self._memory)})

    @property
    def nodes(self) -> tuple[str, ...]:
        """The leaf node names this executor has skills for."""
        return tuple(self._skills)

    def memory(self, root_context) -> ExecutorMemory:
        return self.GetMyContextFromRoot(root_context).get_abstract_state(self._memory).get_value()

    def set_blocking(self, root_context, blocking: bool) -> None:
        self.GetMyMutableContextFromRoot(root_context).get_mutable_numeric_parameter(self._blocking).SetAtIndex(
            0, 1.0 if blocking else 0.0)

    def start_over(self, root_context) -> None:
        """A new task: the leaf given up on (if any) and the failed tries are forgotten."""
        state = self.GetMyMutableContextFromRoot(root_context).get_mutable_abstract_state(self._memory)
        memory = copy.copy(state.get_value())
        memory.gave_up, memory.failed_tries, memory.recoveries, memory.tries_by_leaf = False, 0, 0, {}
        state.set_value(memory)

    def _calc_path(self, context, output) -> None:
        """The (N, 3) poses of the path the current skill follows, or None."""
        skill = context.get_abstract_state(self._memory).get_value().skill
        path = getattr(skill, "path", None)
        output.set_value(None if path is None else path.poses)

    @staticmethod
    def _record(memory: ExecutorMemory, now: float, kind: SkillEventKind, skill: Skill | None,
                reason: str | None = None) -> None:
        name, grasps = (skill.name, skill.grasps) if skill is not None else ("", False)
        memory.events = memory.events.append(SkillEvent(now, kind, memory.leaf, name, reason, grasps))

    def _start(self, memory: ExecutorMemory, leaf: Invocation, obs: Observation, now: float) -> None:
        """Start the leaf's skill, or the recovery skill when the failed tries call for it."""
        recover = (self._recovery is not None
                   and (memory.failed_tries + memory.recoveries) // RECOVER_EVERY > memory.recoveries)
        if recover:
            memory.skill, memory.recoveries = self._recovery(leaf, obs, self._seed), memory.recoveries + 1
        else:
            seed = self._seed + 7919 * memory.starts
            memory.starts += 1
            factory = self._skills.get(leaf.node)
            if factory is None:
                memory.gave_up = True
                self._record(memory, now, SkillEventKind.GAVE_UP, None,
                             f"no skill executes {leaf.node!r} (this robot has {', '.join(self._skills)})")
                return
            memory.skill = factory(leaf, obs, seed)
        memory.recovering = recover
        self._record(memory, now, SkillEventKind.RECOVERING if recover else SkillEventKind.STARTED, memory.skill)

    def _ended(self, memory: ExecutorMemory, status: SkillStatus, now: float) -> None:
        """Record how the running skill ended; count a failed try, give up past ``retries``."""
        skill = memory.skill
        if status.failed:
            reason = skill.failure or f"the {skill.name} skill failed"
            kind = SkillEventKind.GRASP_EMPTY if status is SkillStatus.GRASP_EMPTY else SkillEventKind.FAILED
            self._record(memory, now, kind, skill, reason)
            memory.retry_at = now + self._retry_delay
            if not memory.recovering:
                memory.failed_tries += 1
                if memory.failed_tries > self._retries:
                    memory.gave_up = True
                    self._record(memory, now, SkillEventKind.GAVE_UP, skill,
                                 f"{reason} (failed {memory.failed_tries} times in a row: gave up)")
        else:
            self._record(memory, now, SkillEventKind.FINISHED, skill)
            if not memory.recovering:
                memory.failed_tries, memory.recoveries = 0, 0
                memory.finished = not skill.repeats_while_asked
        memory.skill, memory.recovering = None, False

    def _step(self, memory: ExecutorMemory, leaf: Invocation | None, obs: Observation | None, now: float) -> np.ndarray:
        """One tick's decisions on ``memory``; may raise :class:`PlanPending`."""
        command = self._hold
        if leaf is not None and obs is not None:
            regions = {n: self._region_of(p[0], p[1]) for n, p in obs.objects.items()}
            if leaf != memory.leaf and not (memory.skill is not None and regions == memory.block_regions):
                kept = {k: v for k, v in memory.tries_by_leaf.items() if k != leaf}
                if memory.leaf is not None and memory.failed_tries:
                    kept[memory.leaf] = (memory.failed_tries, memory.recoveries, memory.block_regions)
                memory.failed_tries, memory.recoveries, memory.block_regions = memory.tries_by_leaf.get(
                    leaf, (0, 0, regions))
                memory.tries_by_leaf = kept
                memory.leaf, memory.skill, memory.recovering, memory.finished = leaf, None, False, False
                memory.retry_at, memory.gave_up = 0.0, False
            if memory.skill is None and now >= memory.retry_at and not (memory.finished or memory.gave_up):
                if regions != memory.block_regions:
                    memory.failed_tries, memory.recoveries = 0, 0  # the world changed: the tries start again
                memory.block_regions = regions
                self._start(memory, leaf, obs, now)
            if memory.skill is not None:
                command, status = memory.skill.step(obs)
                if status is not SkillStatus.RUNNING:
                    self._ended(memory, status, now)
        elif leaf is None and memory.skill is not None and memory.skill.completes_after_goal and obs is not None:
            command, status = memory.skill.step(obs)
            if status is not SkillStatus.RUNNING:
                self._ended(memory, status, now)
                memory.leaf = None
        elif leaf is None:
            memory.leaf, memory.skill = None, None
        return np.asarray(command, dtype=float)

    def _tick(self, context, state) -> None:
        before: ExecutorMemory = context.get_abstract_state(self._memory).get_value()
        now = context.get_time()
        if before.frozen is not None:
            leaf, obs = before.frozen
            obs = None if obs is None else Observation(now, obs.robot, obs.objects, obs.joints)
        else:
            leaf = self.leaf_port.Eval(context)
            obs = self._observe(self.state_port.Eval(context), now)
        blocking = context.get_numeric_parameter(self._blocking).GetAtIndex(0) > 0.5
        memory: ExecutorMemory = state.get_mutable_abstract_state(self._memory).get_value()
        transaction = Transaction(now, self._latency, blocking, pending=list(before.pending))
        try:
            command = run_transaction(transaction, lambda: self._step(memory, leaf, obs, now))
        except PlanPending:
            held = copy.deepcopy(before)
            held.pending, held.frozen, held.plan_waits = transaction.pending, (leaf, obs), before.plan_waits + 1
            state.get_mutable_abstract_state(self._memory).set_value(held)
            state.get_mutable_discrete_state(self._command).set_value(self._hold)
            return
        memory.pending, memory.frozen = [], None
        state.get_mutable_discrete_state(self._command).set_value(command)

    def _observe(self, projected: ProjectedState, now: float) -> Observation | None:
        robot = projected.poses.get(self._robot)
        if robot is None:
            return None
        objects = {n: p for n, p in projected.poses.items() if n != self._robot}
        return Observation(now, robot, objects, projected.joints)
