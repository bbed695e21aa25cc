"""The ``optimal_steps`` recorded for each Cleanup scenario is the length of
the shortest deterministic plan: flat A* (admissible Manhattan bound) on the
noise-free scenario finds a plan of exactly that length."""

import pytest

from groundplan.planning.domains.cleanup_scenarios import TASKS, cleanup_scenario, flat_steps_bound
from groundplan.planning.mdp import Problem
from groundplan.planning.planners import AStar

# A* proves these optima in well under 2 s; the others take much longer
# (cleanup-4rm: about a minute and 2-3 GB).
FAST = {"cleanup-rss2017", "cleanup-3rm-1obj", "cleanup-3rm"}

CASES = [pytest.param(name, id=name, marks=() if name in FAST else pytest.mark.slow)
         for name, task in TASKS.items() if task.optimal_steps is not None]


def test_paper_configurations_have_their_published_optima():
    assert TASKS["cleanup-3rm"].optimal_steps == 25
    assert TASKS["cleanup-4rm"].optimal_steps == 48


@pytest.mark.parametrize("name", CASES)
def test_flat_astar_finds_a_plan_of_exactly_optimal_steps(name):
    task = TASKS[name]
    sc = cleanup_scenario(name, move_noise=0.0)
    start = sc.start(None)
    planner = AStar(heuristic=flat_steps_bound(sc.domain.layout, task.goal))
    problem = Problem(sc.domain, sc.goal, start, 1.0)
    plan = planner.search(problem, start, planner.heuristic)
    assert plan is not None
    # Follow the plan: it is a path from the start to a goal state.
    state, steps = start, 0
    while not sc.goal.is_goal(state):
        (probability, state), = sc.domain.transitions(state, plan[state])
        assert probability == 1.0
        steps += 1
    assert steps == len(plan) == task.optimal_steps
    assert sc.optimal_steps == task.optimal_steps
