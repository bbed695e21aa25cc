import pytest

from groundplan.planning.amdp import OnlineAMDPSolver
from groundplan.planning.conformance import (GridCase, check_hierarchical_solver, check_planner, grid_amdp_hierarchy,
                                             grid_maxq_hierarchy, grid_problem)
from groundplan.planning.maxq import MAXQQ
from groundplan.planning.planners import AStar, BRTDP, RTDP, ValueIteration, BackupBudget


@pytest.mark.parametrize("make", [
    lambda b: ValueIteration(b),
    lambda b: RTDP(b, seed=1),
    lambda b: BRTDP(b, seed=1),
], ids=["vi", "rtdp", "brtdp"])
def test_planner_conformance(make):
    check_planner(make)


def test_astar_conformance_on_deterministic_grid():
    check_planner(lambda b: AStar(b), deterministic_only=True)


def test_online_amdp_solver_conformance():
    check_hierarchical_solver(lambda case, budget, seed: OnlineAMDPSolver(grid_amdp_hierarchy(case, seed), budget))


def test_maxq_conformance():
    check_hierarchical_solver(
        lambda case, budget, seed: MAXQQ(grid_maxq_hierarchy(case), case.domain, case.task, case.start, budget,
                                         seed=seed),
        proves_infeasibility=False)


class _Overspender:
    """A solver that breaks one clause: it spends past its budget (the suite must catch it)."""

    def __init__(self, case, budget, seed):
        self.inner = OnlineAMDPSolver(grid_amdp_hierarchy(case, seed), budget)
        self.budget, self.stats, self.status = budget, self.inner.stats, self.inner.status

    @property
    def task_stack(self):
        return self.inner.task_stack

    def act(self, state):
        action = self.inner.act(state)
        self.budget.spend(10)
        self.stats.backups += 10
        self.status = self.inner.status
        return action


class _Silent(_Overspender):
    """A solver that never reports running out of budget."""

    def act(self, state):
        action = self.inner.act(state)
        self.stats.budget_exhausted = False
        self.status = self.inner.status
        return action


@pytest.mark.parametrize("solver, clause", [(_Overspender, "counted|overspent"), (_Silent, "ran out")])
def test_hierarchical_suite_catches_a_broken_clause(solver, clause):
    with pytest.raises(AssertionError, match=clause):
        check_hierarchical_solver(solver)


def test_flat_suite_catches_a_planner_that_hides_an_exhausted_budget():
    class Hiding(ValueIteration):
        def plan(self, problem):
            policy = super().plan(problem)
            self.stats.budget_exhausted = False
            return policy

    with pytest.raises(AssertionError, match="ran out"):
        check_planner(lambda b: Hiding(b))


def test_grid_case_rooms():
    case = GridCase()
    assert case.room_of((5, 4)) == (2, 2) and sorted(case.rooms_next_to((0, 0))) == [(0, 1), (1, 0)]
    assert case.steps_to_room((0, 0), (2, 2)) == 8 and case.steps_to_room((4, 5), (2, 2)) == 0


def test_brtdp_and_rtdp_agree_with_value_iteration():
    problem = grid_problem(n=5, noise=0.2)
    vi = ValueIteration().plan(problem)
    for planner in (BRTDP(epsilon=1e-4, seed=0), RTDP(epsilon=1e-6, patience=50, seed=0)):
        policy = planner.plan(grid_problem(n=5, noise=0.2))
        assert abs(policy.value((0, 0)) - vi.value((0, 0))) < 0.05, type(planner).__name__


def test_brtdp_bounds_bracket_the_optimal_value():
    problem = grid_problem(n=5, noise=0.2)
    optimal = ValueIteration().plan(problem).value((0, 0))
    planner = BRTDP(budget=BackupBudget(40), seed=0)
    policy = planner.plan(grid_problem(n=5, noise=0.2))
    assert policy.value((0, 0)) >= optimal - 1e-9  # U is an upper bound even when stopped early


def test_astar_finds_shortest_plan_length():
    problem = grid_problem(n=6, noise=0.0)
    planner = AStar()
    plan = planner.search(problem, (0, 0), lambda s: abs(5 - s[0]) + abs(5 - s[1]))
    assert len(plan) == 10
    assert planner.stats.backups <= 11  # Manhattan is exact on an open grid: no wasted expansions


@pytest.mark.parametrize("refine_trials, expected", [(1, 1), (None, 3)])
def test_brtdp_refines_a_known_wide_gap_state_with_refine_trials(refine_trials, expected):
    planner = BRTDP(max_trials=3, refine_trials=refine_trials, seed=0)
    policy = planner.plan(grid_problem(n=6, noise=0.2))
    assert planner.stats.trials == 3  # the start's bounds are still apart after 3 trials
    policy.action((0, 0))  # known, still wide: refined with refine_trials (None: as many as a new state)
    assert planner.stats.trials == 3 + expected
