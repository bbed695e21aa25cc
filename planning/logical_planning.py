"""Planning for a logical goal condition in a Cleanup World: A* on the grid, or the AMDP's propositions.

Williams et al. (ICRA 2018; dissertation 6.2) hand the parser's goal
condition to the Cleanup planners. Its references are resolved in the start
state (:func:`.logical_eval.resolve`); the resolved form is the goal test of
a :class:`~.mdp.PredicateTask` planned by A* (:mod:`.planners.astar`) on the
deterministic grid (:func:`plan_on_grid`). Where the form is a conjunction
of ``in`` between the agent or a block and a room it is exactly a goal of
the AMDP hierarchy's propositions (``agentInRoom``, ``blockInRoom``:
:func:`amdp_propositions`), which the robot's goal planner solves.
:func:`plan_within` is the bounded-horizon breadth-first search of the
planning-based validation baseline (dissertation table 6.3).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Callable

from .domains.cleanup import (AGENT_IN_DOOR, AGENT_IN_ROOM, BLOCK_IN_DOOR, BLOCK_IN_ROOM, HEADINGS, PULL, X, Y,
                              CleanupDomain, CleanupLayout)
from .logical_eval import StateModel, holds, resolve
from .logical_form import Term, to_text
from .mdp import PredicateTask, Problem
from .oomdp import GroundedProposition, OOState
from .planners.astar import AStar
from .planners.base import PlanningFailure

GoalTest = Callable[[OOState], bool]


class LogicalGoalError(ValueError):
    """A goal condition that cannot be planned here; the message says which reference or why."""


def _conjuncts(term: Term) -> list[Term]:
    if term[0] == "a" and term[1][0] == "a" and term[1][1] == ("c", "and"):
        return _conjuncts(term[1][2]) + _conjuncts(term[2])
    return [term]


def resolved_goal(form: Term, start: OOState) -> Term:
    """``form`` with its references resolved in ``start``; :class:`LogicalGoalError` when one fails."""
    resolved = resolve(form, StateModel(start))
    if resolved is None:
        raise LogicalGoalError(f"{to_text(form)}: a reference names no object of the start state, or several")
    return resolved


def goal_test(resolved: Term, start: OOState) -> GoalTest:
    """A fast test of a resolved condition: conjunctions of relations between named objects read the objects'
    cells directly (rooms and doors never move); anything else is evaluated on the state's model."""
    model = StateModel(start)
    checks = []
    for conjunct in _conjuncts(resolved):
        if not (conjunct[0] == "a" and conjunct[1][0] == "a" and conjunct[1][1][0] == "c"
                and conjunct[1][2][0] == "c" and conjunct[2][0] == "c"):
            return lambda s: holds(resolved, StateModel(s))
        checks.append((conjunct[1][1][1], conjunct[1][2][1], conjunct[2][1]))
    movable = set(model.cell) - model.sets["door"]

    def test(state: OOState) -> bool:
        for relation, x, y in checks:
            if x in movable:
                o = state.object(x)
                model.cell[x] = (o[X], o[Y])
            if y in movable:
                o = state.object(y)
                model.cell[y] = (o[X], o[Y])
            if not model.relation(relation, x, y):
                return False
        return True

    return test


def amdp_propositions(resolved: Term, start: OOState) -> tuple[GroundedProposition, ...] | None:
    """The AMDP goal propositions a resolved condition is exactly (``in`` of the agent or a block and a room or
    door, conjoined), or None when it says more (``near``, ``left_of``, ...)."""
    model = StateModel(start)
    out = []
    for c in _conjuncts(resolved):
        if not (c[0] == "a" and c[1][0] == "a" and c[1][1] == ("c", "in") and c[1][2][0] == "c" and c[2][0] == "c"):
            return None
        x, y = c[1][2][1], c[2][1]
        agent = x == model.agent
        if not agent and x not in model.sets["block"]:
            return None
        if y in model.rooms:
            function = AGENT_IN_ROOM if agent else BLOCK_IN_ROOM
        elif y in model.sets["door"]:
            function = AGENT_IN_DOOR if agent else BLOCK_IN_DOOR
        else:
            return None
        out.append(GroundedProposition(function, (x, y)))
    return tuple(out)


@dataclass
class GridPlan:
    actions: list[str]
    states: list[OOState]
    success: bool
    reason: str
    backups: int


def plan_on_grid(layout: CleanupLayout, start: OOState, form: Term, budget: int = 200_000,
                 max_steps: int = 400) -> GridPlan:
    """Plan ``form`` from ``start`` with A* on the deterministic grid and follow the plan."""
    resolved = resolved_goal(form, start)
    test = goal_test(resolved, start)
    domain = CleanupDomain(layout)
    problem = Problem(domain, PredicateTask(test, description=to_text(resolved)), start, gamma=1.0)
    planner = AStar(budget=budget)
    try:
        policy = planner.plan(problem)
        state, actions, states = start, [], [start]
        while not test(state) and len(actions) < max_steps:
            action = policy.action(state)
            state = domain.move(state, action) if action != PULL else domain.pull(state)
            actions.append(action)
            states.append(state)
    except PlanningFailure as err:
        return GridPlan([], [start], False, str(err), planner.stats.backups)
    ok = test(state)
    return GridPlan(actions, states, ok, "goal reached" if ok else f"not reached in {max_steps} steps",
                    planner.stats.backups)


def plan_within(domain: CleanupDomain, start: OOState, test: GoalTest, horizon: int) -> OOState | None:
    """The first state that passes ``test`` within ``horizon`` deterministic steps (breadth first), or None."""
    if test(start):
        return start
    seen = {start}
    frontier = deque([(start, 0)])
    while frontier:
        state, depth = frontier.popleft()
        if depth == horizon:
            continue
        for action in (*HEADINGS, PULL):
            nxt = domain.move(state, action) if action != PULL else domain.pull(state)
            if nxt in seen:
                continue
            if test(nxt):
                return nxt
            seen.add(nxt)
            frontier.append((nxt, depth + 1))
    return None
