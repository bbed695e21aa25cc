"""The planner contract: ``plan(problem) -> Policy``, with counted backups.

Every planner counts its Bellman backups (one backup is the update of one
state's value from all its actions' outcomes; for A*, one node expansion) and
its wall time in a :class:`PlannerStats`, and honours a :class:`BackupBudget`
that several planners may share (the AMDP solver shares one across the
hierarchy). Planners are anytime: when the budget runs out they return the
best policy they have.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable

from ..mdp import Action, Problem, State


class PlanningFailure(RuntimeError):
    """The planner proved that no policy reaches the goal."""


@dataclass
class PlannerStats:
    """What a planner spent: backups, wall time, trials (for trial-based planners).

    ``budget_exhausted`` reports that the backup budget ran out while the
    planner planned, so it may have stopped short of its own convergence
    test and answers with the best policy it had (anytime).
    """

    backups: int = 0
    wall_s: float = 0.0
    trials: int = 0
    plans: int = 0
    budget_exhausted: bool = False

    def add(self, other: "PlannerStats") -> None:
        self.backups += other.backups
        self.wall_s += other.wall_s
        self.trials += other.trials
        self.plans += other.plans
        self.budget_exhausted = self.budget_exhausted or other.budget_exhausted


class BackupBudget:
    """A limit on Bellman backups, shareable between planners (``None``: no limit)."""

    def __init__(self, limit: int | None = None):
        self.limit = limit
        self.spent = 0

    @property
    def remaining(self) -> float:
        return math.inf if self.limit is None else max(self.limit - self.spent, 0)

    @property
    def exhausted(self) -> bool:
        return self.limit is not None and self.spent >= self.limit

    def spend(self, n: int = 1) -> None:
        self.spent += n


def as_budget(budget: BackupBudget | int | None) -> BackupBudget:
    return budget if isinstance(budget, BackupBudget) else BackupBudget(budget)


class Policy(ABC):
    """Maps states to actions; may plan further when it meets a new state."""

    @abstractmethod
    def action(self, state: State) -> Action:
        """The action to take in ``state``."""


class Planner(ABC):
    """Base of all planners: one method, ``plan(problem) -> Policy``."""

    def __init__(self, budget: BackupBudget | int | None = None):
        self.budget = as_budget(budget)
        self.stats = PlannerStats()

    @abstractmethod
    def plan(self, problem: Problem) -> Policy:
        """Plan from ``problem.initial_state``; return the best policy within the budget."""

    def _spend(self, n: int = 1) -> None:
        self.budget.spend(n)
        self.stats.backups += n
        if self.budget.exhausted:
            self.stats.budget_exhausted = True


class Timer:
    """Adds the wall time of a ``with`` block to a stats object."""

    def __init__(self, stats: PlannerStats):
        self.stats = stats

    def __enter__(self) -> "Timer":
        self._t0 = time.perf_counter()
        return self

    def __exit__(self, *exc) -> None:
        self.stats.wall_s += time.perf_counter() - self._t0


def greedy_action(problem: Problem, state: State, value: Callable[[State], float]) -> tuple[Action, float]:
    """The action maximising ``Q(s, a) = sum p (r + gamma V(s'))`` and its Q value.

    Ties keep the first action in the domain's order, so policies are
    deterministic.
    """
    gamma = problem.gamma
    best_a, best_q = None, -math.inf
    for a, outs in problem.outcomes(state):
        q = 0.0
        for p, nxt, r in outs:
            q += p * (r + gamma * value(nxt))
        if q > best_q + 1e-12:
            best_a, best_q = a, q
    if best_a is None:
        raise PlanningFailure(f"no action applies in state {state!r}")
    return best_a, best_q


class ValuePolicy(Policy):
    """Greedy with respect to a value table.

    ``refine(state)``, when given, is called first for states the planner
    has not yet solved well enough (``needs_planning(state)``), so the policy
    keeps planning online as execution leaves the explored region.
    """

    def __init__(
        self,
        problem: Problem,
        value: Callable[[State], float],
        refine: Callable[[State], None] | None = None,
        needs_planning: Callable[[State], bool] | None = None,
    ):
        self.problem = problem
        self.value = value
        self._refine = refine
        self._needs_planning = needs_planning

    def action(self, state: State) -> Action:
        if self._refine is not None and self._needs_planning(state):
            self._refine(state)
        return greedy_action(self.problem, state, self.value)[0]
