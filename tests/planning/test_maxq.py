"""MAXQ-Q: the generic learner on a corridor, and Dietterich's Taxi hierarchy under a budget."""

import numpy as np
import pytest

from groundplan.planning.amdp import Invocation
from groundplan.planning.domains.taxi import TaxiDomain, TaxiTask, random_start
from groundplan.planning.domains.taxi_maxq import taxi_maxq_hierarchy
from groundplan.planning.domains.taxi_scenario import taxi_scenario
from groundplan.planning.execution import run_episode
from groundplan.planning.maxq import MAXQHierarchy, MAXQQ, MaxNode
from groundplan.planning.mdp import Domain, PredicateTask


class Corridor(Domain):
    """Cells 0..5, deterministic left/right moves; the goal is cell 5."""

    def actions(self, state):
        return ("left", "right")

    def transitions(self, state, action):
        return [(1.0, max(0, state - 1) if action == "left" else min(5, state + 1))]


def _corridor_hierarchy():
    """Root -> Go -> {left, right}: two composite levels over primitives, no abstraction."""
    left, right, go = Invocation("left"), Invocation("right"), Invocation("go")
    nodes = {
        "left": MaxNode("left", 0, action=lambda args: "left"),
        "right": MaxNode("right", 0, action=lambda args: "right"),
        "go": MaxNode("go", 1, terminal=lambda args, s: s == 5, children=lambda args, s: (left, right),
                      exploration_decay=0.999),
        "root": MaxNode("root", 2, terminal=lambda args, s: s == 5, children=lambda args, s: (go,)),
    }
    return MAXQHierarchy(nodes, Invocation("root"))


def test_corridor_values_converge_to_the_optimum():
    task = PredicateTask(goal=lambda s: s == 5, step_reward=-1.0, goal_reward=-1.0)
    learner = MAXQQ(_corridor_hierarchy(), Corridor(), task, start=lambda rng: int(rng.integers(5)),
                    budget=None, seed=0, episodes=400, epsilon0=0.5)
    assert learner.act(0) == "right"
    assert learner.stats.trials == 400
    for s in range(5):
        assert learner._value(Invocation("root"), s) == pytest.approx(-(5 - s), abs=0.05)
        assert learner.act(s) == "right"
    assert learner.task_stack == ["L2 root()", "L1 go()"]
    assert learner.act(5) is None and learner.status.done and learner.status.success


def test_literal_and_collapsed_updates_learn_the_same():
    task = PredicateTask(goal=lambda s: s == 5, step_reward=-1.0, goal_reward=-1.0)
    runs = []
    for collapse in (True, False):
        learner = MAXQQ(_corridor_hierarchy(), Corridor(), task, start=lambda rng: int(rng.integers(5)),
                        budget=None, seed=3, episodes=50, collapse_repeats=collapse)
        learner.learn()
        runs.append(learner)
    collapsed, literal = runs
    assert collapsed.learning_steps == literal.learning_steps
    assert collapsed.backups < literal.backups
    for cell, value in literal.completion.items():
        assert collapsed.completion[cell] == pytest.approx(value)


@pytest.fixture(scope="module")
def taxi():
    domain = TaxiDomain()
    return domain, TaxiTask(domain), taxi_maxq_hierarchy(domain)


def _success_rate(domain, task, learner, episodes=30):
    wins = 0
    for e in range(episodes):
        rng = np.random.default_rng(10_000 + e)
        result = run_episode(domain, random_start(domain, rng), learner, task.is_goal, rng, 100,
                             backups=lambda: learner.backups)
        wins += result.success
    return wins / episodes


def test_budget_is_honoured(taxi):
    domain, task, hierarchy = taxi
    for budget in (1, 37, 1000, 5000):
        learner = MAXQQ(hierarchy, domain, task, lambda rng: random_start(domain, rng), budget, seed=budget)
        learner.act(domain.make_state((2, 2), "R", "B"))
        assert learner.backups == budget == learner.budget.spent
        assert learner.stats.trials >= 1


def test_learning_is_seeded(taxi):
    domain, task, hierarchy = taxi
    tables = []
    for _ in range(2):
        learner = MAXQQ(hierarchy, domain, task, lambda rng: random_start(domain, rng), 3000, seed=7)
        learner.learn()
        tables.append((learner.learning_steps, dict(learner.completion), dict(learner.values)))
    assert tables[0] == tables[1]


def test_enough_updates_solve_fickle_taxi_and_few_do_not(taxi):
    domain, task, hierarchy = taxi
    start = lambda rng: random_start(domain, rng)
    tiny = MAXQQ(hierarchy, domain, task, start, 1000, seed=1)
    trained = MAXQQ(hierarchy, domain, task, start, 128_000, seed=1)
    low, high = _success_rate(domain, task, tiny), _success_rate(domain, task, trained)
    assert low <= 0.2
    assert high >= 0.85
    assert trained.backups == 128_000
    # every learned table entry stays within the reward range of an episode
    assert all(-200 < v < 21 for v in trained.completion.values())
    # the greedy path is inspectable: Root, then Get or Put, then Navigate
    trained.act(domain.make_state((2, 2), "R", "B"))
    assert trained.task_stack == ["L3 root()", "L2 get()", "L1 navigate(R)"]
    trained.act(domain.make_state((2, 2), "taxi", "B"))
    assert trained.task_stack == ["L3 root()", "L2 put()", "L1 navigate(B)"]


def test_scenario_method(taxi):
    scenario = taxi_scenario()
    result = scenario.run("maxq", 2000, 0)
    assert result.backups <= 2000
    assert result.steps > 0
