"""Planning a logical goal: A* on the grid from a real start state, and the AMDP propositions it reduces to."""

from __future__ import annotations

import json

from groundplan.datasets import ICRA2018_CORPUS
from groundplan.planning.domains.cleanup import CleanupDomain
from groundplan.planning.domains.cleanup_json import layout_from_json, state_from_json
from groundplan.planning.logical_eval import StateModel, holds
from groundplan.planning.logical_form import parse_term
from groundplan.planning.logical_planning import (amdp_propositions, goal_test, plan_on_grid, plan_within,
                                                  resolved_goal)

ROW = json.loads(ICRA2018_CORPUS.read_text().splitlines()[0])
PRE = ROW["demos"][0]["pre"]
GREEN_ROOM = "(the (lambda $0 e (and (room $0) (green $0))))"


def test_astar_plans_a_block_into_a_room_and_reaches_it():
    start, form = state_from_json(PRE), parse_term(f"(in (the chair) {GREEN_ROOM})")
    plan = plan_on_grid(layout_from_json(PRE), start, form)
    assert plan.success and plan.actions
    assert holds(resolved_goal(form, start), StateModel(plan.states[-1]))
    assert not holds(resolved_goal(form, start), StateModel(start))


def test_in_a_room_reduces_to_amdp_propositions_and_near_does_not():
    start = state_from_json(PRE)
    props = amdp_propositions(resolved_goal(parse_term(f"(in agent {GREEN_ROOM})"), start), start)
    assert [(p.function.name, p.arguments) for p in props] == [("agentInRoom", ("agent0", "room1"))]
    assert amdp_propositions(resolved_goal(parse_term("(near agent (the chair))"), start), start) is None


def test_the_horizon_bounds_the_search():
    start = state_from_json(PRE)
    goal = resolved_goal(parse_term(f"(in agent {GREEN_ROOM})"), start)
    domain = CleanupDomain(layout_from_json(PRE))
    assert plan_within(domain, start, goal_test(goal, start), 1) is None
    assert plan_within(domain, start, goal_test(goal, start), 10) is not None
