"""Logical goal conditions to the robot: the spec planner of the semantic parser's goals (dissertation ch. 6).

A :class:`LogicalGoalSpec` (Williams et al., ICRA 2018) has its references
resolved in the state the task starts from. Where the resolved condition is
exactly AMDP propositions (the agent or a block in a room or doorway:
:func:`groundplan.planning.logical_planning.amdp_propositions`) it is solved
by the online AMDP over the world's Cleanup hierarchy, as goal specs are
(:mod:`.goal_planner`); otherwise (``near``, ``left_of``, ...) A* plans on
the grid from every new projected state and the leaf is one
``gridStep(heading)`` of that plan, until the condition holds.
"""

from __future__ import annotations

import copy

from ..amdp import Invocation, OnlineAMDPSolver, SolverStatus
from ..domains.cleanup import HEADINGS, CleanupDomain, CleanupLayout
from ..logical_planning import amdp_propositions, goal_test, resolved_goal
from ..logical_form import to_text
from ..mdp import PredicateTask, Problem
from ..oomdp import OOState
from ..planners.astar import AStar
from ..planners.base import PlanningFailure
from ..domains.cleanup_amdp import GRID_STEP
from ..task_spec import LogicalGoalSpec
from .base import SpecPlanner
from .goal import upper_hierarchy


class _Moves(CleanupDomain):
    """The grid without ``pull``: the robot's grid step drives, it does not drag."""

    def actions(self, state: OOState):
        return HEADINGS


class GridConditionTask:
    """A resolved condition on the grid: the first step of an A* plan from each state, until it holds."""

    def __init__(self, layout: CleanupLayout, resolved, start: OOState, budget: int = 100_000):
        self.domain, self.test, self.budget = _Moves(layout), goal_test(resolved, start), budget
        self.description = to_text(resolved)
        self.status = SolverStatus()
        self.task_stack = [f"L0 {self.description}"]
        self.plan: dict = {}

    def __deepcopy__(self, memo) -> "GridConditionTask":
        """Share the domain and the goal test (planning never changes them); copy the plan and the status."""
        twin = copy.copy(self)
        twin.plan, twin.task_stack = dict(self.plan), list(self.task_stack)
        return twin

    def act(self, state: OOState) -> Invocation | None:
        if self.test(state):
            self.status = SolverStatus(done=True, success=True, reason="goal reached")
            return None
        if state not in self.plan:
            problem = Problem(self.domain, PredicateTask(self.test, description=self.description), state, gamma=1.0)
            planner = AStar(budget=self.budget)
            try:
                found = planner.search(problem, state, lambda s: 0.0)
            except PlanningFailure as err:
                self.status = SolverStatus(done=True, success=False, reason=str(err))
                return None
            if found is None:
                self.status = SolverStatus(done=True, success=False, reason="A* ran out of its budget")
                return None
            self.plan = found
        return Invocation(GRID_STEP, (self.plan[state],))


class LogicalGoalPlanner(SpecPlanner):
    """Logical goal specs in the Cleanup World ``layout``: the AMDP where they reduce to it, else A*."""

    kind = LogicalGoalSpec.kind

    def __init__(self, layout: CleanupLayout):
        self.layout = layout

    def start(self, spec: LogicalGoalSpec, state: OOState):
        resolved = resolved_goal(spec.form, state)
        props = amdp_propositions(resolved, state)
        if props:
            return OnlineAMDPSolver(upper_hierarchy(self.layout, props, state))
        return GridConditionTask(self.layout, resolved, state)
