"""The planner LeafSystem: a typed task spec and the projected state in, the current leaf subtask out.

It holds one :class:`SpecPlanner` per kind of task spec (design card,
Planner LeafSystem): goals go to the AMDP (:mod:`.goal_planning`: the
Cleanup hierarchy built from the world's layout, solved online top-down,
Algorithm 1 of ICAPS 2017), formulas to the LTL product planner, whose
automaton state advances on every projected state change. A spec of a kind
the station has no planner for is reported, not guessed at.

Every planning step runs off the control tick (:mod:`groundplan.planning.deferred`):
when the projected grid state or the spec changes, the planner submits "advance
the active task to this state" to the plan worker on a copy of the task, keeps
outputting its current leaf meanwhile, and installs the advanced task and its
new leaf when the result is due. A new spec on the ``task`` port preempts the
old one at once (the leaf becomes None: the executor stops). All mutable state
is in the Context: a cloned Context plans on its own copy (a running task copies
its changing parts and shares what planning never changes, see each task's
``__deepcopy__``).
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field
from typing import Mapping

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from ..planning.amdp import Invocation
from ..planning.deferred import PendingPlan, plan_worker
from ..planning.oomdp import OOState
from ..planning.spec_planners.base import ActiveTask, SpecPlanner
from ..planning.task_spec import TASK_SPEC_TYPES, TaskSpec
from .log import Log
from .state_projection import ProjectedState


NO_TASK: TaskSpec | None = None
"""The ``task`` port's value when no task is given: the port holds a :data:`~groundplan.planning.task_spec.TaskSpec`
or None."""

def _advance(planner: SpecPlanner, spec: TaskSpec, task: ActiveTask | None, state: OOState):
    """The plan worker's job: start the task if needed and advance it to ``state``."""
    if task is None:
        task = planner.start(spec, state)
    return task, task.act(state)


@dataclass
class PlannerMemory:
    """The planner's state in the Context: the spec, its active task, the leaf, the request in flight."""

    spec: TaskSpec | None = None
    task: ActiveTask | None = None
    leaf: Invocation | None = None
    error: str | None = None
    state_planned: OOState | None = None
    pending: PendingPlan | None = None
    history: Log = field(default_factory=Log)
    tick_wall_s: Log = field(default_factory=Log)

    @property
    def task_stack(self) -> tuple[str, ...]:
        stack = tuple(self.task.task_stack) if self.task is not None else ()
        return stack + ((f"leaf {self.leaf}",) if self.leaf is not None else ())

    @property
    def done(self) -> bool:
        return self.task is not None and self.task.status.done

    @property
    def success(self) -> bool:
        return self.done and self.task.status.success


class TaskPlannerSystem(LeafSystem):
    """Ports: ``state`` (ProjectedState), ``task`` (TaskSpec or None) in; ``leaf_subtask`` out.

    Updated every ``1 / rate_hz`` s from ``offset_s``; ``latency_s`` is the modelled planning
    time (sim s) before a submitted step's result is used. Numeric parameter
    ``blocking`` (1 by default): wait for a due result (deterministic runs)
    or, when 0, pick it up once finished (paced runs).
    """

    def __init__(self, planners: Mapping[str, SpecPlanner], rate_hz: float, latency_s: float, offset_s: float = 0.0):
        super().__init__()
        self._planners = dict(planners)
        self._latency = latency_s
        self.state_port = self.DeclareAbstractInputPort("state", AbstractValue.Make(ProjectedState({}, {}, None)))
        # A Python value: Drake types the port as Value[object], so the spec's type is checked on each change
        self.task_port = self.DeclareAbstractInputPort("task", AbstractValue.Make(NO_TASK))
        self._blocking = self.DeclareNumericParameter(BasicVector([1.0]))
        self._index = self.DeclareAbstractState(AbstractValue.Make(PlannerMemory()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / rate_hz, offset_s, self._tick)
        self.DeclareAbstractOutputPort("leaf_subtask", lambda: AbstractValue.Make(None), self._calc_leaf,
                                       prerequisites_of_calc={self.abstract_state_ticket(self._index)})

    @property
    def kinds(self) -> tuple[str, ...]:
        return tuple(self._planners)

    def memory(self, root_context) -> PlannerMemory:
        """The planner's state in the diagram's ``root_context``."""
        return self.GetMyContextFromRoot(root_context).get_abstract_state(self._index).get_value()

    def set_blocking(self, root_context, blocking: bool) -> None:
        self.GetMyMutableContextFromRoot(root_context).get_mutable_numeric_parameter(self._blocking).SetAtIndex(
            0, 1.0 if blocking else 0.0)

    def _calc_leaf(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._index).get_value().leaf)

    def _tick(self, context, state) -> None:
        t0 = time.perf_counter()
        memory: PlannerMemory = state.get_mutable_abstract_state(self._index).get_value()
        projected: ProjectedState = self.state_port.Eval(context)
        spec: TaskSpec | None = self.task_port.Eval(context)
        now = context.get_time()
        if spec != memory.spec:
            memory.spec, memory.task, memory.leaf, memory.error = spec, None, None, None
            memory.pending, memory.state_planned = None, None
            if spec is not None and not isinstance(spec, TASK_SPEC_TYPES):
                memory.error = f"the task port holds a {type(spec).__name__}, not a task spec"
            elif spec is not None and spec.kind not in self._planners:
                memory.error = (f"this station plans {', '.join(self._planners) or 'no'} task specs, "
                                f"not a {spec.kind} ({spec})")
        if spec is None or memory.error or projected.state is None or memory.done:
            memory.tick_wall_s = memory.tick_wall_s.append(time.perf_counter() - t0)
            return
        if memory.pending is not None:
            blocking = context.get_numeric_parameter(self._blocking).GetAtIndex(0) > 0.5
            if memory.pending.ready(now, blocking):
                try:
                    memory.task, memory.leaf = memory.pending.future.result()
                except ValueError as err:
                    memory.task, memory.leaf, memory.error = None, None, str(err)
                memory.pending = None
                stack = memory.task_stack
                if memory.error is None and (not memory.history or memory.history.last()[1] != stack):
                    memory.history = memory.history.append((now, stack))
        elif memory.task is None or projected.state != memory.state_planned:
            planner = self._planners[spec.kind]
            snapshot = copy.deepcopy(memory.task)
            future = plan_worker().submit(_advance, planner, spec, snapshot, projected.state)
            memory.pending, memory.state_planned = PendingPlan(future, now, now + self._latency), projected.state
        memory.tick_wall_s = memory.tick_wall_s.append(time.perf_counter() - t0)
