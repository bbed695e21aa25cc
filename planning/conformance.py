"""Conformance checks every planner must pass, as reusable test utilities.

In the spirit of Gymnasium's environment checker: ``check_planner(make)``
runs a planner factory through the contract of ``planners.base`` on a small
noisy grid world: it solves, counts backups and time, honours a budget,
stays anytime, fails explicitly on an unreachable goal, and is
deterministic under a seed.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .execution import PolicyActor, run_episode
from .mdp import Domain, PredicateTask, Problem, steps_heuristic
from .planners.base import BackupBudget, Planner, PlanningFailure

MOVES = {"north": (0, 1), "south": (0, -1), "east": (1, 0), "west": (-1, 0)}


class GridWorld(Domain):
    """An ``n`` x ``n`` grid; a move goes astray to a random other direction with probability ``noise``."""

    def __init__(self, n: int = 6, noise: float = 0.2, walls: frozenset = frozenset()):
        self.n, self.noise, self.walls = n, noise, walls

    def actions(self, state):
        return tuple(MOVES)

    def _move(self, state, name):
        dx, dy = MOVES[name]
        nxt = (state[0] + dx, state[1] + dy)
        inside = 0 <= nxt[0] < self.n and 0 <= nxt[1] < self.n
        return nxt if inside and nxt not in self.walls else state

    def transitions(self, state, action):
        outcomes: dict = {}
        for name in MOVES:
            p = 1.0 - self.noise if name == action else self.noise / 3.0
            if p > 0:
                nxt = self._move(state, name)
                outcomes[nxt] = outcomes.get(nxt, 0.0) + p
        return [(p, s) for s, p in outcomes.items()]


def grid_problem(n: int = 6, noise: float = 0.2, goal=None, walls: frozenset = frozenset()) -> Problem:
    goal = goal if goal is not None else (n - 1, n - 1)
    task = PredicateTask(goal=lambda s: s == goal, description=f"reach {goal}")
    heuristic = steps_heuristic(lambda s: abs(goal[0] - s[0]) + abs(goal[1] - s[1]), 0.95)
    return Problem(GridWorld(n, noise, walls), task, (0, 0), 0.95, heuristic=heuristic)


def check_planner(make: Callable[[BackupBudget | None], Planner], deterministic_only: bool = False) -> None:
    """Assert the planner contract; raises AssertionError naming the broken clause."""
    noise = 0.0 if deterministic_only else 0.2
    problem = grid_problem(noise=noise)
    planner = make(None)
    actor = PolicyActor(planner, problem)
    result = run_episode(problem.domain, problem.initial_state, actor, problem.task.is_goal,
                         np.random.default_rng(0), 200, backups=lambda: actor.backups)
    assert result.success, f"did not reach the goal: {result.reason}"
    assert planner.stats.backups > 0, "counted no backups"
    assert planner.stats.wall_s > 0.0, "measured no wall time"

    budget = BackupBudget(7)
    small = make(budget)
    policy = small.plan(grid_problem(noise=noise))
    assert budget.spent <= 7 and small.stats.backups <= 7, f"overspent a budget of 7: {small.stats.backups}"
    assert policy.action((0, 0)) in MOVES, "an exhausted planner must still answer (anytime)"

    walled = frozenset({(4, 5), (5, 4), (4, 4)})
    unreachable = grid_problem(noise=noise, walls=walled)
    assert _fails(lambda: make(BackupBudget(200_000)).plan(unreachable).action((0, 0))), \
        "an unreachable goal must end in PlanningFailure within the budget"

    first = [make(None).plan(grid_problem(noise=noise)).action((x, y)) for x in range(3) for y in range(3)]
    again = [make(None).plan(grid_problem(noise=noise)).action((x, y)) for x in range(3) for y in range(3)]
    assert first == again, "the same seed must give the same policy"


def _fails(plan: Callable[[], object]) -> bool:
    """Whether planning ends in an explicit PlanningFailure."""
    try:
        plan()
    except PlanningFailure:
        return True
    return False
