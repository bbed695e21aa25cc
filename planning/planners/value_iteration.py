"""Value iteration over the states reachable from the start (Bellman 1957).

A state met later that was not reachable from the start (the world changed
under the plan) is solved the same way when the policy is asked about it.

The reachable states are enumerated once into sparse matrices, so a sweep is
one sparse product and one segmented max in numpy; each sweep counts one
backup per non-terminal state.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

from ..mdp import Problem
from .base import Planner, PlanningFailure, Policy, Timer, ValuePolicy


class ValueIteration(Planner):
    """Synchronous value iteration to a max residual of ``epsilon``."""

    def __init__(self, budget=None, epsilon: float = 1e-6, max_states: int = 2_000_000, max_sweeps: int = 100_000):
        super().__init__(budget)
        self.epsilon = epsilon
        self.max_states = max_states
        self.max_sweeps = max_sweeps

    def plan(self, problem: Problem) -> Policy:
        table: dict = {}

        def solve_from(start) -> None:
            with Timer(self.stats):
                self.stats.plans += 1
                states, index = self._reachable(problem.with_initial_state(start))
                if not any(problem.task.is_goal(s) for s in states):
                    raise PlanningFailure(
                        f"goal unreachable: none of the {len(states)} states reachable from {start!r} satisfies {problem.task}"
                    )
                table.update(zip(states, self._solve(problem, states, index).tolist()))

        solve_from(problem.initial_state)
        return ValuePolicy(problem, lambda s: table[s] if s in table else problem.upper(s),
                           refine=solve_from, needs_planning=lambda s: s not in table)

    def _reachable(self, problem: Problem) -> tuple[list, dict]:
        states = [problem.initial_state]
        index = {problem.initial_state: 0}
        frontier = 0
        while frontier < len(states):
            s = states[frontier]
            frontier += 1
            if problem.is_terminal(s):
                continue
            for _, outs in problem.outcomes(s):
                for _, nxt, _ in outs:
                    if nxt not in index:
                        if len(states) >= self.max_states:
                            raise PlanningFailure(
                                f"more than {self.max_states} reachable states: too many for value iteration, use BRTDP"
                            )
                        index[nxt] = len(states)
                        states.append(nxt)
        return states, index

    def _solve(self, problem: Problem, states: list, index: dict) -> np.ndarray:
        n = len(states)
        rows, cols, probs, rewards, owner = [], [], [], [], []
        dead = []
        k = 0
        for i, s in enumerate(states):
            if problem.is_terminal(s):
                continue
            outcomes = problem.outcomes(s)
            if not outcomes:
                dead.append(i)
                continue
            for _, outs in outcomes:
                expected_r = 0.0
                for p, nxt, r in outs:
                    rows.append(k)
                    cols.append(index[nxt])
                    probs.append(p)
                    expected_r += p * r
                rewards.append(expected_r)
                owner.append(i)
                k += 1
        values = np.array([problem.upper(s) if not problem.is_terminal(s) else 0.0 for s in states])
        values[dead] = problem.v_min
        if k == 0:
            return values
        transition = sparse.csr_matrix((probs, (rows, cols)), shape=(k, n))
        rewards = np.asarray(rewards)
        owner = np.asarray(owner)
        starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
        updated = owner[starts]
        for _ in range(self.max_sweeps):
            if self.budget.remaining < len(updated):
                self.stats.budget_exhausted = True  # a sweep backs up every state or none
                break
            q = rewards + problem.gamma * (transition @ values)
            new = np.maximum.reduceat(q, starts)
            self._spend(len(updated))
            residual = np.max(np.abs(new - values[updated]))
            values[updated] = new
            if residual < self.epsilon:
                break
        return values
