"""MAXQ-Q learning (Dietterich, "Hierarchical reinforcement learning with the
MAXQ value function decomposition", JAIR 13, 2000).

A MAXQ hierarchy is a tree of subtasks (max nodes). A composite subtask
``i`` chooses among its children ``a``; its action values decompose as
``Q(i, s, a) = V(a, s) + C(i, s, a)``, where ``V(a, s)`` is the expected
reward of running ``a`` to its end (for a primitive, its expected one-step
reward) and ``C(i, s, a)`` the completion function, the expected reward of
finishing ``i`` after ``a`` (section 4). :class:`MAXQQ` learns ``V`` of the
primitives and ``C`` of the composite subtasks by MAXQ-Q (section 4.5,
table 4): it executes the hierarchy with an exploration policy, and when a
child ends it updates ``C(i, s, a)`` for every state ``s`` the child
visited (all-states updating), with ``gamma ** N`` for the ``N`` steps from
``s`` to the child's end.

State abstraction (section 5) is given per node as functions of the
observation: ``abstraction(args, obs, child)`` names the table cell of
``C(i, s, a)`` (max node irrelevance and result distribution irrelevance
drop what the completion does not depend on), ``value_abstraction(args,
obs)`` the cell of a primitive's ``V`` (leaf irrelevance). Children whose
termination predicate holds are not executable.

The learner is budgeted like a planner: every update of a ``V`` or ``C``
entry is one backup in its :class:`PlannerStats`, and it learns on its own
simulator (the domain's ``sample``, its own seeded generator) episode after
episode until the :class:`BackupBudget` is spent. Then it acts
hierarchically greedily (section 6.2, "hierarchical greedy execution"):
each step it re-evaluates the hierarchy from the root and takes the
primitive at the end of the greedy path, so it reacts at once when the world
changes under a subtask (the fickle passenger).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Hashable, Sequence

import numpy as np

from .amdp import Invocation, SolverStatus
from .mdp import Action, Domain, State, Task
from .planners.base import BackupBudget, PlannerStats, as_budget


def _never(args: tuple, obs: Any) -> bool:
    return False


def _no_children(args: tuple, obs: Any) -> Sequence[Invocation]:
    return ()


@dataclass
class MaxNode:
    """One subtask of a MAXQ hierarchy.

    A node with ``action`` set is primitive: ``action(args)`` is the ground
    action it executes, and ``value_abstraction(args, obs)`` the cell of its
    ``V`` table. A composite node has ``terminal(args, obs)``,
    ``children(args, obs)`` (its child invocations, parameters bound from the
    observation, as ``Navigate(t)`` with ``t/source`` in Dietterich's
    figure 3), ``abstraction(args, obs, child)`` for the cells of its ``C``
    table, and optionally a ``pseudo_reward(args, obs)`` paid on reaching
    its terminal states (section 4.3; learned in a separate ``C~`` table).
    ``exploration_decay`` is the per-decision factor of the node's epsilon.
    """

    name: str
    level: int
    action: Callable[[tuple], Action] | None = None
    terminal: Callable[[tuple, Any], bool] = _never
    children: Callable[[tuple, Any], Sequence[Invocation]] = _no_children
    abstraction: Callable[[tuple, Any, Invocation], Hashable] | None = None
    value_abstraction: Callable[[tuple, Any], Hashable] | None = None
    pseudo_reward: Callable[[tuple, Any], float] | None = None
    exploration_decay: float = 0.99
    primitive: bool = field(init=False)

    def __post_init__(self) -> None:
        self.primitive = self.action is not None


@dataclass
class MAXQHierarchy:
    """Max nodes by name, the root invocation, and ``observe(state)``: the
    compact observation every node function reads (default: the state)."""

    nodes: dict[str, MaxNode]
    root: Invocation
    observe: Callable[[State], Any] = field(default=lambda s: s)

    def __post_init__(self) -> None:
        if self.root.node not in self.nodes:
            raise ValueError(f"the root {self.root} names no node of the hierarchy")


class _BudgetSpent(Exception):
    """The update budget ran out mid-episode."""


class _EpisodeOver(Exception):
    """The learning episode hit its step limit."""


class MAXQQ:
    """A MAXQ-Q learner that acts like a budgeted online planner (``act``, ``backups``).

    Parameters follow Dietterich's Taxi experiments (section 7): learning
    rate ``alpha = 0.25``, undiscounted (``gamma = 1``), every table entry
    starting at ``initial_value = 0.123``. Exploration is epsilon-greedy per
    node, ``epsilon = max(epsilon_min, epsilon0 * decay ** decisions)`` with
    each node's ``exploration_decay``. With no budget limit it learns
    ``episodes`` episodes (default 1000); ``max_episode_steps`` cuts a
    learning episode short.

    All-states updating moves ``C(i, s, a)`` for every state the child
    visited; under state abstraction many of them share one table cell.
    Undiscounted, they share the target too, so with ``collapse_repeats``
    the ``k`` updates of one cell are made as the single equivalent update
    (step ``1 - (1 - alpha) ** k``) and counted as one backup; the learning
    is the same, only the count differs from a literal reading of table 4
    (``collapse_repeats=False``).
    """

    def __init__(
        self,
        hierarchy: MAXQHierarchy,
        domain: Domain,
        task: Task,
        start: Callable[[np.random.Generator], State],
        budget: BackupBudget | int | None = None,
        seed: int | Sequence[int] = 0,
        alpha: float = 0.25,
        gamma: float = 1.0,
        initial_value: float = 0.123,
        epsilon0: float = 1.0,
        epsilon_min: float = 0.01,
        episodes: int | None = None,
        max_episode_steps: int = 1000,
        collapse_repeats: bool = True,
    ):
        self.hierarchy = hierarchy
        self.domain = domain
        self.task = task
        self.start = start
        self.budget = as_budget(budget)
        self.rng = np.random.default_rng(seed)
        self.alpha = alpha
        self.gamma = gamma
        self.initial_value = initial_value
        self.epsilon0 = epsilon0
        self.epsilon_min = epsilon_min
        self.episodes = episodes if episodes is not None else (1000 if self.budget.limit is None else None)
        self.max_episode_steps = max_episode_steps
        self.collapse_repeats = collapse_repeats
        self.stats = PlannerStats()
        self.status = SolverStatus()
        self.values: dict[tuple, float] = {}       # V(primitive, cell)
        self.completion: dict[tuple, float] = {}   # C(i, cell, a)
        self.exploring: dict[tuple, float] = {}    # C~(i, cell, a), only for nodes with a pseudo-reward
        self.decisions: dict[str, int] = {}
        self.learned = False
        self.learning_steps = 0
        self._path: list[Invocation] = []
        self._steps = 0

    # --- the actor interface --------------------------------------------------------------------------------------

    @property
    def backups(self) -> int:
        return self.stats.backups

    @property
    def task_stack(self) -> list[str]:
        """The greedy path of the last decision, root first (``"L3 root()"``, ..., down to the primitive's parent)."""
        nodes = self.hierarchy.nodes
        return [f"L{nodes[inv.node].level} {inv}" for inv in self._path]

    def act(self, state: State) -> Action | None:
        """Learn first (once, within the budget), then the hierarchically greedy primitive for ``state``."""
        t0 = time.perf_counter()
        try:
            if not self.learned:
                self.learn()
            obs = self.hierarchy.observe(state)
            root = self.hierarchy.root
            if self._terminal(root, obs):
                success = self.task.is_goal(state)
                self.status = SolverStatus(True, success, "goal reached" if success else "the root task ended")
                self._path = []
                return None
            path, inv = [], root
            while not self.hierarchy.nodes[inv.node].primitive:
                path.append(inv)
                inv = self._greedy(inv, obs, self.completion)
                if inv is None:
                    self.status = SolverStatus(True, False, f"no child of {path[-1]} is executable")
                    return None
            self._path = path
            return self.hierarchy.nodes[inv.node].action(inv.args)
        finally:
            self.stats.wall_s += time.perf_counter() - t0

    # --- learning -------------------------------------------------------------------------------------------------

    def learn(self) -> None:
        """Run learning episodes from ``start(rng)`` until the budget (or the episode count) is spent.

        ``stats.budget_exhausted`` then says whether the budget, not the
        episode count, ended the learning.
        """
        self.learned = True
        episodes = 0
        while not self.budget.exhausted and (self.episodes is None or episodes < self.episodes):
            state = self.start(self.rng)
            self._steps = 0
            episodes += 1
            try:
                self._maxq_q(self.hierarchy.root, state, [])
            except _BudgetSpent:
                break
            except _EpisodeOver:
                continue  # the step limit ends this learning episode; the next one starts
            finally:
                self.learning_steps += self._steps
        self.stats.trials += episodes
        self.stats.plans += 1
        self.stats.budget_exhausted = self.stats.budget_exhausted or self.budget.exhausted

    def _maxq_q(self, inv: Invocation, state: State, ancestors: list[Invocation]) -> tuple[list, State]:
        """Table 4 of Dietterich (2000): run ``inv`` from ``state``; return the observations it visited
        (most recent first) and the state it ended in."""
        node = self.hierarchy.nodes[inv.node]
        observe = self.hierarchy.observe
        obs = observe(state)
        if node.primitive:
            action = node.action(inv.args)
            nxt = self.domain.sample(state, action, self.rng)
            r = self.task.reward(state, action, nxt)
            key = (inv, node.value_abstraction(inv.args, obs) if node.value_abstraction else obs)
            self._update(self.values, key, r)
            self._steps += 1
            if self._steps >= self.max_episode_steps:
                raise _EpisodeOver
            return [obs], nxt
        stack = ancestors + [inv]
        seq: list = []
        gamma = self.gamma
        while not any(self._terminal(j, obs) for j in stack):
            child = self._explore(inv, node, obs)
            child_seq, state = self._maxq_q(child, state, stack)
            nxt = observe(state)
            if self._terminal(inv, nxt):
                target_c = 0.0
                target_x = node.pseudo_reward(inv.args, nxt) if node.pseudo_reward else 0.0
            else:
                best = self._greedy(inv, nxt, self.exploring if node.pseudo_reward else self.completion)
                if best is None:
                    target_c = target_x = 0.0
                else:
                    v = self._value(best, nxt)
                    target_c = self._c(self.completion, inv, node, nxt, best) + v
                    target_x = self._c(self.exploring, inv, node, nxt, best) + v if node.pseudo_reward else target_c
            cells = [(inv, node.abstraction(inv.args, s, child) if node.abstraction else s, child) for s in child_seq]
            if self.collapse_repeats and gamma == 1.0:
                # undiscounted, every visited state has the same target: k updates of one cell are one
                # update with step 1 - (1 - alpha) ** k
                repeats: dict[tuple, int] = {}
                for cell in cells:
                    repeats[cell] = repeats.get(cell, 0) + 1
                for cell, k in repeats.items():
                    self._update(self.completion, cell, target_c, k)
                    if node.pseudo_reward:
                        self._blend(self.exploring, cell, target_x, k)
            else:
                discount = gamma
                for cell in cells:
                    self._update(self.completion, cell, discount * target_c)
                    if node.pseudo_reward:
                        self._blend(self.exploring, cell, discount * target_x)
                    discount *= gamma
            child_seq.extend(seq)
            seq = child_seq
            obs = nxt
        return seq, state

    def _update(self, table: dict, cell: tuple, target: float, repeats: int = 1) -> None:
        """One backup: move a table entry towards ``target`` (``repeats`` times at once)."""
        if self.budget.exhausted:
            raise _BudgetSpent
        self.budget.spend(1)
        self.stats.backups += 1
        self._blend(table, cell, target, repeats)

    def _blend(self, table: dict, cell: tuple, target: float, repeats: int = 1) -> None:
        keep = (1.0 - self.alpha) ** repeats
        table[cell] = keep * table.get(cell, self.initial_value) + (1.0 - keep) * target

    # --- values and choices ---------------------------------------------------------------------------------------

    def _terminal(self, inv: Invocation, obs: Any) -> bool:
        node = self.hierarchy.nodes[inv.node]
        return not node.primitive and node.terminal(inv.args, obs)

    def _executable(self, inv: Invocation, node: MaxNode, obs: Any) -> list[Invocation]:
        return [c for c in node.children(inv.args, obs) if not self._terminal(c, obs)]

    def _c(self, table: dict, inv: Invocation, node: MaxNode, obs: Any, child: Invocation) -> float:
        cell = (inv, node.abstraction(inv.args, obs, child) if node.abstraction else obs, child)
        return table.get(cell, self.initial_value)

    def _value(self, inv: Invocation, obs: Any) -> float:
        """``V(inv, obs)`` by EvaluateMaxNode: a primitive's table entry, or the best ``C + V`` below."""
        node = self.hierarchy.nodes[inv.node]
        if node.primitive:
            key = (inv, node.value_abstraction(inv.args, obs) if node.value_abstraction else obs)
            return self.values.get(key, self.initial_value)
        best = -np.inf
        for child in self._executable(inv, node, obs):
            q = self._c(self.completion, inv, node, obs, child) + self._value(child, obs)
            if q > best:
                best = q
        return 0.0 if best == -np.inf else best

    def _greedy(self, inv: Invocation, obs: Any, table: dict) -> Invocation | None:
        node = self.hierarchy.nodes[inv.node]
        best, best_q = None, -np.inf
        for child in self._executable(inv, node, obs):
            q = self._c(table, inv, node, obs, child) + self._value(child, obs)
            if q > best_q + 1e-12:
                best, best_q = child, q
        return best

    def _explore(self, inv: Invocation, node: MaxNode, obs: Any) -> Invocation:
        n = self.decisions.get(node.name, 0)
        self.decisions[node.name] = n + 1
        epsilon = max(self.epsilon_min, self.epsilon0 * node.exploration_decay ** n)
        if self.rng.random() < epsilon:
            options = self._executable(inv, node, obs)
            if not options:
                raise RuntimeError(f"no child of {inv} is executable in {obs!r}")
            return options[int(self.rng.integers(len(options)))]
        choice = self._greedy(inv, obs, self.exploring if node.pseudo_reward else self.completion)
        if choice is None:
            raise RuntimeError(f"no child of {inv} is executable in {obs!r}")
        return choice
