"""The sparse GLTL solver gives the reference's values, policy and verdicts (planning core VI on the product)."""

import numpy as np
import pytest

from groundplan.planning.ltl import plan_ltl
from groundplan.planning.ltl.gltl import GLTLProduct, SpecificationMDP, SpecificationTask
from groundplan.planning.ltl.gltl_sparse import solve_gltl
from groundplan.planning.ltl.planner import parse_formula
from groundplan.planning.ltl.scenarios import labelled_scenario
from groundplan.planning.mdp import Problem
from groundplan.planning.planners import ValueIteration


@pytest.fixture(scope="module")
def cleanup():
    scenario = labelled_scenario("cleanup-4room")
    scenario.compiled()
    return scenario


@pytest.mark.parametrize("text", ["F B", "& U ! B C F B", "F chair_in_blue", "& F B G ! R"])
def test_values_and_actions_match_value_iteration_on_the_product(cleanup, text):
    env = cleanup.compiled()
    spec = SpecificationMDP(parse_formula(text, cleanup.propositions), 0.99)
    problem = Problem(GLTLProduct(env, spec), SpecificationTask(spec), (0, 0), 0.99)
    reference = ValueIteration().plan(problem)
    solution = solve_gltl(env, spec, 0.99)
    states = [(int(s), int(i)) for s, i in zip(*np.nonzero(solution.reachable))]
    assert len(states) > len(env)  # the product, not the environment alone
    ours = np.array([solution.value(x) for x in states])
    theirs = np.array([reference.value(x) for x in states])
    np.testing.assert_allclose(ours, theirs, atol=1e-9)
    live = [x for x in states if not problem.is_terminal(x)]
    assert [solution.action(x) for x in live[:300]] == [reference.action(x) for x in live[:300]]


def test_plan_ltl_gltl_agrees_with_the_reference_path(cleanup):
    fast = plan_ltl(cleanup, "F & B F C", semantics="gltl", seed=3)
    slow = plan_ltl(cleanup, "F & B F C", semantics="gltl", seed=3, planner="vi")
    assert fast.found and fast.satisfied
    assert (fast.actions, fast.trace) == (slow.actions, slow.trace)


@pytest.mark.parametrize("text", ["& F R G ! R", "& G ! B F B"])
def test_unsatisfiable_formulas_are_reported_under_gltl(cleanup, text):
    result = plan_ltl(cleanup, text, semantics="gltl")
    assert not result.satisfiable and not result.found and "unsatisfiable" in result.message
