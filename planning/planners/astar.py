"""A* search (Hart, Nilsson and Raphael 1968) for deterministic subproblems.

Stochastic domains are determinised by their most likely outcome per
action; the step cost is the negated reward, which must be non-negative.
Each node expansion counts as one backup. The returned policy follows the
plan and searches again from any state off it, so it stays usable when
execution deviates.
"""

from __future__ import annotations

import heapq
import itertools
from typing import Callable

from ..mdp import Action, Problem, State
from .base import Planner, PlanningFailure, Policy, Timer, greedy_action


class AStar(Planner):
    """A* with a pluggable admissible cost-to-go ``heuristic(state)``.

    Without one, the problem's optimistic value bound gives
    ``h(s) = -U(s)``, admissible for non-negative step costs.
    """

    def __init__(self, budget=None, heuristic: Callable[[State], float] | None = None):
        super().__init__(budget)
        self.heuristic = heuristic

    def plan(self, problem: Problem) -> Policy:
        h = self.heuristic or (lambda s: -problem.upper(s))
        return PlanPolicy(self, problem, h)

    def search(self, problem: Problem, start: State, h: Callable[[State], float]) -> dict[State, Action] | None:
        """A plan from ``start`` as a state-to-action map; ``None`` if the budget ran out first."""
        with Timer(self.stats):
            self.stats.plans += 1
            tie = itertools.count()  # ties on f prefer deeper nodes, then insertion order
            frontier = [(h(start), 0.0, next(tie), start)]
            parent: dict[State, tuple[State, Action] | None] = {start: None}
            cost = {start: 0.0}
            closed = set()
            while frontier:
                _, neg_g, _, s = heapq.heappop(frontier)
                g = -neg_g
                if s in closed:
                    continue
                if problem.task.is_goal(s):
                    return self._unwind(parent, s)
                closed.add(s)
                if problem.is_terminal(s):
                    continue
                if self.budget.exhausted:
                    self.stats.budget_exhausted = True
                    return None
                self._spend(1)
                for a, outs in problem.outcomes(s):
                    _, nxt, r = max(outs, key=lambda o: o[0])
                    if r > 1e-12:
                        raise ValueError(f"A* needs non-negative step costs; action {a!r} has reward {r}")
                    g2 = g - r
                    if g2 < cost.get(nxt, float("inf")) - 1e-12:
                        cost[nxt] = g2
                        parent[nxt] = (s, a)
                        heapq.heappush(frontier, (g2 + h(nxt), -g2, next(tie), nxt))
        raise PlanningFailure(f"goal unreachable: A* closed all {len(closed)} states reachable from {start!r}")

    @staticmethod
    def _unwind(parent: dict, goal: State) -> dict[State, Action]:
        plan = {}
        s = goal
        while parent[s] is not None:
            prev, a = parent[s]
            plan[prev] = a
            s = prev
        return plan


class PlanPolicy(Policy):
    """Follows an A* plan; searches again from states off the plan.

    With the budget spent, it falls back to one-step greedy lookahead on the
    heuristic, so it always answers.
    """

    def __init__(self, planner: AStar, problem: Problem, h: Callable[[State], float]):
        self.planner = planner
        self.problem = problem
        self.h = h
        self.steps: dict[State, Action] = {}
        self._extend(problem.initial_state)

    def _extend(self, state: State) -> None:
        if self.problem.is_terminal(state):
            return
        plan = self.planner.search(self.problem, state, self.h)
        if plan is not None:
            self.steps.update(plan)

    def action(self, state: State) -> Action:
        if state not in self.steps:
            self._extend(state)
        if state in self.steps:
            return self.steps[state]
        return greedy_action(self.problem, state, lambda s: -self.h(s))[0]
