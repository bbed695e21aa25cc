"""Real-time dynamic programming (Barto, Bradtke and Singh, AIJ 1995).

Trials from the start act greedily on a value table initialised with the
problem's optimistic heuristic, backing up every state they visit and
sampling successors from the model. Planning stops after ``patience``
consecutive trials whose largest residual is under ``epsilon``, or when the
budget runs out.
"""

from __future__ import annotations

import math

import numpy as np

from ..mdp import Problem, State
from .base import Planner, PlanningFailure, Policy, Timer, ValuePolicy


class RTDP(Planner):
    """Trial-based asynchronous value iteration, anytime and budgeted."""

    def __init__(self, budget=None, epsilon: float = 1e-3, patience: int = 10, max_depth: int = 1000,
                 max_trials: int = 100_000, seed: int = 0):
        super().__init__(budget)
        self.epsilon = epsilon
        self.patience = patience
        self.max_depth = max_depth
        self.max_trials = max_trials
        self.rng = np.random.default_rng(seed)

    def plan(self, problem: Problem) -> Policy:
        values: dict[State, float] = {}
        solved: set[State] = set()

        goal_seen = []

        def v(s: State) -> float:
            x = values.get(s)
            if x is None:
                x = values[s] = problem.upper(s)
                if not goal_seen and problem.task.is_goal(s):
                    goal_seen.append(s)
            return x

        def backup(s: State):
            gamma = problem.gamma
            best_q, best_outs = -math.inf, None
            for _, outs in problem.outcomes(s):
                q = 0.0
                for p, nxt, r in outs:
                    q += p * (r + gamma * v(nxt))
                if q > best_q + 1e-12:
                    best_q, best_outs = q, outs
            self._spend(1)
            if best_outs is None:
                best_q = problem.v_min
            residual = abs(best_q - v(s))
            values[s] = best_q
            return best_outs, residual

        def solve_from(start: State) -> None:
            with Timer(self.stats):
                self.stats.plans += 1
                calm = trials = 0
                while calm < self.patience and not self.budget.exhausted and trials < self.max_trials:
                    residual = self._trial(problem, start, backup)
                    trials += 1
                    calm = calm + 1 if residual < self.epsilon else 0
                self.stats.trials += trials
                if calm >= self.patience:
                    solved.add(start)
            if not goal_seen and start in solved:
                raise PlanningFailure(f"goal unreachable from {start!r}: the values converged without meeting a goal state")

        def needs_planning(s: State) -> bool:
            return s not in values and not problem.is_terminal(s) and not self.budget.exhausted

        solve_from(problem.initial_state)
        return ValuePolicy(problem, v, refine=solve_from, needs_planning=needs_planning)

    def _trial(self, problem: Problem, start: State, backup) -> float:
        state, worst = start, 0.0
        for _ in range(self.max_depth):
            if problem.is_terminal(state) or self.budget.exhausted:
                break
            outs, residual = backup(state)
            worst = max(worst, residual)
            if outs is None:
                break
            state = outs[0][1] if len(outs) == 1 else outs[self._draw([p for p, _, _ in outs])][1]
        return worst

    def _draw(self, probs: list[float]) -> int:
        x, acc = self.rng.random(), 0.0
        for i, p in enumerate(probs):
            acc += p
            if x < acc:
                return i
        return len(probs) - 1
