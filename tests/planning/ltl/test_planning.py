"""Planning temporal formulas: exact plans satisfy their formula, unsatisfiable ones are reported,
the planners agree, and GLTL's "all but red" weakness shows while exact LTL never bins red."""

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.planning.domains.cleanup_4room import EXAMPLE_FORMULAS
from groundplan.planning.domains.pick_place_experiment import all_but_red_experiment
from groundplan.planning.ltl import FormulaError, plan_ltl
from groundplan.planning.domains.labelled_scenarios import labelled_scenario
from groundplan.planning.ltl.standing import StandingPolicy, run_standing, solve_standing
from groundplan.planning.planners import ValueIteration


@pytest.fixture(scope="module")
def cleanup():
    return labelled_scenario("cleanup-4room")


@pytest.mark.parametrize("pattern, formula", [p for p in EXAMPLE_FORMULAS if p[0] != "unsatisfiable"])
def test_exact_plans_satisfy_their_formula(cleanup, pattern, formula):
    result = plan_ltl(cleanup, formula)
    assert result.found and result.satisfied, result.message
    assert len(result.trace) == len(result.actions) + 1


def test_unsatisfiable_formula_is_reported(cleanup):
    result = plan_ltl(cleanup, "& F R G ! R")
    assert not result.satisfiable and not result.found and not result.actions
    assert "unsatisfiable" in result.message
    # Under GLTL the G may expire first, so acceptance is merely unlikely; a pure contradiction is not.
    assert not plan_ltl(cleanup, "& R ! R", semantics="gltl").satisfiable


def test_shortest_plan_matches_value_iteration_on_the_product(cleanup):
    bfs = plan_ltl(cleanup, "F & B F C")
    vi = plan_ltl(cleanup, "F & B F C", planner="vi")
    assert vi.found and vi.satisfied
    assert len(bfs.actions) == len(vi.actions) == 13


def test_avoid_plan_never_enters_the_avoided_room(cleanup):
    result = plan_ltl(cleanup, "& F B G ! R")
    assert result.satisfied and all("R" not in letter for letter in result.letters)


def test_gltl_plans_in_the_product_with_the_core_planner(cleanup):
    result = plan_ltl(cleanup, "F chair_in_blue", semantics="gltl", mu=0.99)
    assert result.found and result.satisfied
    assert len(result.actions) == len(plan_ltl(cleanup, "F chair_in_blue").actions)


def test_unknown_proposition_is_refused(cleanup):
    with pytest.raises(FormulaError, match="unknown proposition 'Q'"):
        plan_ltl(cleanup, "F Q")


def test_exact_ltl_never_bins_red_but_gltl_does():
    exact = all_but_red_experiment("exact", blocks=100, seed=0)
    gltl = all_but_red_experiment("gltl", blocks=100, seed=0, mu=0.99)
    assert sum(exact.revealed.values()) >= 100 and sum(gltl.revealed.values()) >= 100
    assert exact.binned["red"] == 0 and exact.non_red_binned_all
    assert gltl.binned["red"] > 0 and gltl.first_red_binned is not None
    assert exact.planning_s < 1.0


def test_standing_gltl_takes_the_actions_of_value_iteration_on_the_product():
    """The standing GLTL policy (the sparse solver, from every state) acts as value iteration on the product does,
    in every product state reachable from the start, and a seeded run of each bins the same blocks."""
    import numpy as np

    from groundplan.planning.domains import pick_place

    scenario = pick_place.labelled_scenario()
    sparse = solve_standing(scenario, pick_place.ALL_BUT_RED, "gltl")
    planner = ValueIteration()
    reference = StandingPolicy(scenario, sparse.formula, "gltl", sparse.problem, planner.plan(sparse.problem), planner)
    states, _ = planner._reachable(sparse.problem)
    live = [x for x in states if not sparse.problem.is_terminal(x)]
    assert len(live) > len(scenario.compiled())
    assert [sparse.act(*x) for x in live] == [reference.act(*x) for x in live]
    runs = []
    for policy in (sparse, reference):
        trace = []
        run_standing(policy, np.random.default_rng(4), 400, lambda before, action, after: trace.append(action) and False)
        runs.append(trace)
    assert runs[0] == runs[1] and "bin" in runs[0]


def test_cli_plan_ltl_prints_plan_trace_and_verdict():
    runner = CliRunner()
    ok = runner.invoke(app, ["plan", "--domain", "cleanup-4room", "--ltl", "F & B F C"])
    assert ok.exit_code == 0, ok.output
    assert "plan (13 steps)" in ok.output and "the trace satisfies the formula" in ok.output
    unsat = runner.invoke(app, ["plan", "--domain", "cleanup-4room", "--ltl", "& F R G ! R"])
    assert unsat.exit_code == 1 and "unsatisfiable" in unsat.output
    bad = runner.invoke(app, ["plan", "--domain", "cleanup-4room", "--ltl", "F & B"])
    assert bad.exit_code == 2 and "second operand" in bad.output


def test_the_corpus_letters_map_onto_the_pick_place_propositions():
    from groundplan.planning.domains.pick_place import (CORPUS_ALL_BUT_RED, from_corpus_letters, propositions)
    from groundplan.planning.ltl.formula import atoms, parse_prefix

    mapped = from_corpus_letters(parse_prefix(CORPUS_ALL_BUT_RED))
    assert set(atoms(mapped)) == {"S", "N_red"} and set(atoms(mapped)) <= set(propositions())
    with pytest.raises(ValueError, match="'Q' means nothing"):
        from_corpus_letters(parse_prefix("F Q"))

