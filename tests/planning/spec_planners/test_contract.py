"""The spec planners behind the one online contract, run without a simulator: a spec and a state in, an active
task out whose ``act`` yields the next leaf until the task ends.

The leaves are carried out symbolically here (the agent or the block put into a cell of the named region), as
a robot's skills would in Drake, so each planner is checked end to end on the grid state alone.
"""

import pytest

from groundplan.planning.domains.cleanup import X, Y, CleanupLayout
from groundplan.planning.domains.cleanup_amdp import AGENT_TO_REGION, BLOCK_TO_REGION
from groundplan.planning.domains.cleanup_binding import bound
from groundplan.planning.domains.cleanup_scenarios import TASKS
from groundplan.planning.spec_planners.base import SpecPlanner
from groundplan.planning.spec_planners.goal import AmdpGoalPlanner
from groundplan.planning.spec_planners.logical import LogicalGoalPlanner
from groundplan.planning.task_spec import parse_goal, parse_logical_spec

LAYOUT = CleanupLayout(TASKS["cleanup-3rm"].config)
START = LAYOUT.initial_state()


def _carry_out(state, leaf):
    """The state after a leaf's skill: the agent in a free cell of the region (``agentToRegion``), or the block
    there with the agent, which pushed it, where the block stood (``blockToRegion``)."""
    if leaf.node == AGENT_TO_REGION:
        name, region = "agent0", leaf.args[0]
    else:
        name, region = leaf.args
        block = state.object(name)
        state = state.replace(state.object("agent0").with_values(**{X: block[X], Y: block[Y]}))
    taken = {(o[X], o[Y]) for o in state.objects_of_class("block") + state.objects_of_class("agent") if o.name != name}
    x, y = next(c for c in LAYOUT.region_cells[region] if c not in taken)
    return state.replace(state.object(name).with_values(**{X: x, Y: y}))


def _run(planner: SpecPlanner, spec, state, limit: int = 20):
    task, leaves = planner.start(spec, state), []
    for _ in range(limit):
        leaf = task.act(state)
        if leaf is None:
            return task, leaves, state
        assert leaf.node in (AGENT_TO_REGION, BLOCK_TO_REGION), leaf
        leaves.append(leaf)
        state = _carry_out(state, leaf)
    pytest.fail(f"no end after {limit} leaves: {leaves}")


def test_the_goal_planner_takes_the_block_to_the_green_room_by_leaves():
    spec = bound(parse_goal("blockInRoom block0 room1"), START)
    task, leaves, end = _run(AmdpGoalPlanner(LAYOUT), spec, START)
    assert task.status.done and task.status.success
    assert leaves[-1].node == BLOCK_TO_REGION and leaves[-1].args[0] == "block0"
    assert (end.object("block0")[X], end.object("block0")[Y]) in LAYOUT.region_cells["room1"]


def test_a_goal_that_holds_ends_at_once():
    here = LAYOUT.region_at[(START.object("agent0")[X], START.object("agent0")[Y])]
    task, leaves, _ = _run(AmdpGoalPlanner(LAYOUT), parse_goal(f"agentInRoom agent0 {here}"), START)
    assert leaves == [] and task.status.success


def test_the_logical_planner_resolves_its_references_where_it_starts():
    spec = parse_logical_spec("(in (the (lambda $0 e (and (block $0) (red $0)))) "
                              "(the (lambda $1 e (and (room $1) (blue $1)))))")
    task, leaves, end = _run(LogicalGoalPlanner(LAYOUT), spec, START)
    assert task.status.success and leaves
    assert LAYOUT.region_at[(end.object("block1")[X], end.object("block1")[Y])] == "room2"

