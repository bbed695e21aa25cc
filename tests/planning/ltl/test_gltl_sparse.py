"""The sparse GLTL solver gives the reference's values, policy and verdicts (planning core VI on the product)."""

import numpy as np
import pytest

from groundplan.planning.ltl import plan_ltl
from groundplan.planning.ltl.gltl import GLTLProduct, SpecificationMDP, SpecificationTask
from groundplan.planning.ltl.gltl_reachable import _reachable_by_products, reachable_states
from groundplan.planning.ltl.gltl_sparse import LetterMoves, letter_groups, solve_gltl, spec_layers
from groundplan.planning.ltl.planner import parse_formula
from groundplan.planning.domains.labelled_scenarios import labelled_scenario
from groundplan.planning.mdp import Problem
from groundplan.planning.planners import ValueIteration


@pytest.fixture(scope="module")
def cleanup():
    scenario = labelled_scenario("cleanup-4room")
    scenario.compiled()
    return scenario


REFERENCE_TOLERANCE = 1e-4
"""The reference stops at a max residual of 1e-6, so its values are within 1e-6 * gamma / (1 - gamma) ~ 1e-4 of
the fixpoint; the layered solver's are as close to it (or, by policy iteration, exact)."""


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
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=REFERENCE_TOLERANCE)
    live = [x for x in states if not problem.is_terminal(x)]
    assert [solution.action(x) for x in live] == [reference.action(x) for x in live]


@pytest.mark.parametrize("text", ["& F B G ! R", "F & B F C"])
def test_policy_iteration_gives_the_fixpoint_and_the_same_actions(cleanup, text):
    """With too few sweeps every layer finishes by policy iteration (exact evaluation by a sparse LU solve):
    the values are the fixpoint's (value iteration to a residual of 1e-13), the actions value iteration's."""
    env = cleanup.compiled()
    spec = SpecificationMDP(parse_formula(text, cleanup.propositions), 0.99)
    tight = solve_gltl(env, spec, 0.99, epsilon=1e-13, vi_sweeps=100_000)
    fast = solve_gltl(env, spec, 0.99, vi_sweeps=2)
    usual = solve_gltl(env, spec, 0.99)
    reach = tight.reachable
    assert fast.sweeps < tight.sweeps
    np.testing.assert_allclose(fast.values[reach], tight.values[reach], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(fast.greedy, usual.greedy)
    np.testing.assert_array_equal(fast.greedy, tight.greedy)


def test_layers_put_every_specification_state_after_the_states_it_leads_to(cleanup):
    spec = SpecificationMDP(parse_formula("F & B F & C F & B F C", cleanup.propositions), 0.99)
    layers = spec_layers(spec)
    position = {int(i): depth for depth, layer in enumerate(layers) for i in layer}
    assert sorted(position) == list(range(len(spec)))
    for i, row in enumerate(spec.step):
        for outs in row:
            for _, j in outs:
                assert position[j] <= position[i]  # a successor is solved before (or with) its predecessor


def test_plan_ltl_gltl_agrees_with_the_reference_path(cleanup):
    fast = plan_ltl(cleanup, "F & B F C", semantics="gltl", seed=3)
    slow = plan_ltl(cleanup, "F & B F C", semantics="gltl", seed=3, planner="vi")
    assert fast.found and fast.satisfied
    assert (fast.actions, fast.trace) == (slow.actions, slow.trace)


@pytest.mark.parametrize("text", ["& F R G ! R", "& G ! B F B"])
def test_unsatisfiable_formulas_are_reported_under_gltl(cleanup, text):
    result = plan_ltl(cleanup, text, semantics="gltl")
    assert not result.satisfiable and not result.found and "unsatisfiable" in result.message


def test_a_noisy_environment_takes_the_sparse_product_and_matches_the_reference():
    noisy = labelled_scenario("cleanup-4room", move_noise=0.1)
    env = noisy.compiled()
    assert max(matrix.getnnz(axis=1).max() for matrix in env.transition_matrices()) > 1  # not one successor
    spec = SpecificationMDP(parse_formula("& F B G ! R", noisy.propositions), 0.99)
    problem = Problem(GLTLProduct(env, spec), SpecificationTask(spec), (0, 0), 0.99)
    reference = ValueIteration().plan(problem)
    solution = solve_gltl(env, spec, 0.99)
    states = [(int(s), int(i)) for s, i in zip(*np.nonzero(solution.reachable))]
    np.testing.assert_allclose([solution.value(x) for x in states], [reference.value(x) for x in states],
                               rtol=0, atol=REFERENCE_TOLERANCE)
    live = [x for x in states if not problem.is_terminal(x)]
    assert [solution.action(x) for x in live] == [reference.action(x) for x in live]


@pytest.mark.parametrize("text", ["F & B F C", "& F B G ! R",
                                  pytest.param("F & B F & C F & B F C", marks=pytest.mark.slow)])
def test_the_bit_mask_search_reaches_exactly_the_reference_states(cleanup, text):
    """The reachable product states are the reference planner's own breadth-first search's, and the boolean-table
    search (any number of specification states) finds the same."""
    env = cleanup.compiled()
    spec = SpecificationMDP(parse_formula(text, cleanup.propositions), 0.99)
    problem = Problem(GLTLProduct(env, spec), SpecificationTask(spec), (0, 0), 0.99)
    states, _ = ValueIteration()._reachable(problem)
    solution = solve_gltl(env, spec, 0.99)
    assert {(int(s), int(i)) for s, i in zip(*np.nonzero(solution.reachable))} == set(states)
    order, groups = letter_groups(env, spec)
    moves = LetterMoves(env.transition_matrices(), order, groups)
    start = (int(np.flatnonzero(order == 0)[0]), 0)
    np.testing.assert_array_equal(reachable_states(moves.union, groups, len(spec), start),
                                  _reachable_by_products(moves.union, groups, (len(env), len(spec)), start))


@pytest.mark.slow
def test_the_patrol_formula_matches_the_reference_on_every_live_state(cleanup):
    """The largest Cleanup specification (17 states, a layer of 8): the single-precision sweeps and the double
    precision ones after them give the reference's values and actions."""
    env = cleanup.compiled()
    spec = SpecificationMDP(parse_formula("F & B F & C F & B F C", cleanup.propositions), 0.99)
    problem = Problem(GLTLProduct(env, spec), SpecificationTask(spec), (0, 0), 0.99)
    reference = ValueIteration().plan(problem)
    solution = solve_gltl(env, spec, 0.99)
    assert max(len(layer) for layer in spec_layers(spec)) == 8
    states = [(int(s), int(i)) for s, i in zip(*np.nonzero(solution.reachable))]
    np.testing.assert_allclose([solution.value(x) for x in states], [reference.value(x) for x in states],
                               rtol=0, atol=REFERENCE_TOLERANCE)
    live = [x for x in states if not problem.is_terminal(x)]
    assert [solution.action(x) for x in live] == [reference.action(x) for x in live]
