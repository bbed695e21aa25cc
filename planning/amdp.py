"""Abstract MDPs and their online top-down solver.

After Gopalan, desJardins, Littman, MacGlashan, Squire, Tellex, Winder and
Wong, "Planning with Abstract Markov Decision Processes" (ICAPS 2017), and
dissertation chapter 3. Each node of the hierarchy is a parameterised
subtask with its own abstract MDP: a state projection F from the ground
state, a domain whose actions are invocations of child nodes or primitive
actions, a task (reward and termination set) for each set of arguments, and
a planner. The solver runs Algorithm 1 one primitive step at a time: project
the state to the node's level, plan there, descend into the chosen child,
and when a subtask terminates (or the abstract state it was chosen in
changes) re-project and plan again; a child the parent chooses again
continues with its plan. Because every step re-projects, the solver
completes its task when the world changes under it.
"""

from __future__ import annotations

import copy

import time
from dataclasses import dataclass
from typing import Any, Callable, Hashable

from .mdp import Domain, Problem, State, Task
from .planners.base import BackupBudget, Planner, PlannerStats, PlanningFailure, Policy, as_budget


@dataclass(frozen=True)
class Invocation:
    """A grounded subtask, ``node(args)``: an abstract action of the level above."""

    def __deepcopy__(self, memo) -> "Invocation":
        """An invocation is a value: share it."""
        return self


    node: str
    args: tuple[Hashable, ...] = ()

    def __str__(self) -> str:
        return f"{self.node}({', '.join(map(str, self.args))})"


@dataclass
class AMDPNode:
    """One subtask of the hierarchy and the abstract MDP that solves it.

    ``project(args, s)`` maps a ground state to this node's abstract state
    (the composition of the projections below it, keeping only what the
    subtask with these arguments depends on); ``task(args, s)`` builds the
    reward and termination set for the arguments, given the abstract state
    the subtask starts in; ``heuristic(args, task)`` may return an optimistic
    value bound for the node's planner; ``planner(budget)`` makes a planner
    that spends from the shared budget.
    """

    name: str
    level: int
    project: Callable[[tuple, State], State]
    domain: Domain
    task: Callable[[tuple, State], Task]
    planner: Callable[[BackupBudget], Planner]
    heuristic: Callable[[tuple, Task], Callable[[State], float] | None] | None = None
    gamma: float = 0.99


@dataclass
class AMDPHierarchy:
    """Nodes by name and the root invocation; everything else is primitive."""

    nodes: dict[str, AMDPNode]
    root: Invocation

    def __post_init__(self) -> None:
        if self.root.node not in self.nodes:
            raise ValueError(f"the root {self.root} names no node of the hierarchy")

    def with_root(self, root: Invocation) -> "AMDPHierarchy":
        return AMDPHierarchy(self.nodes, root)


@dataclass
class Frame:
    """A subtask on the stack: what was invoked, its task, the planner and policy solving it, where it was chosen."""

    invocation: Invocation
    node: AMDPNode
    task: Task
    planner: Planner
    policy: Policy
    parent_state: State | None
    action: Any = None

    def __str__(self) -> str:
        return f"L{self.node.level} {self.invocation}"


@dataclass
class SolverStatus:
    done: bool = False
    success: bool = False
    reason: str = ""


class WithoutActions(Domain):
    """A domain with some actions ruled out in some states (children found infeasible there)."""

    def __init__(self, domain: Domain, excluded: dict):
        self.domain = domain
        self.excluded = excluded

    def actions(self, state: State):
        actions = self.domain.actions(state)
        ruled_out = self.excluded.get(state)
        return [a for a in actions if a not in ruled_out] if ruled_out else actions

    def transitions(self, state: State, action: Any):
        return self.domain.transitions(state, action)


class OnlineAMDPSolver:
    """Algorithm 1 of ICAPS 2017, stepped: ``act(ground_state)`` returns the next primitive.

    ``task_stack`` is the current chain of subtasks from the root down,
    inspectable at every step; ``stats`` sums the planners' backups and wall
    time (and reports ``budget_exhausted`` once the shared budget ran out for
    any of them); ``status`` says whether the root task ended and how. When a child's
    planner proves its subtask infeasible, the parent rules that action out in
    its current abstract state and plans again (the failure climbs the stack
    until some level has an alternative, or reaches the root). Ruled-out
    actions stay ruled out for the solver's life, for every later invocation
    of the same subtask, so the abstract planners route around them instead
    of oscillating (a doorway an object blocks, say).
    """

    def __init__(self, hierarchy: AMDPHierarchy, budget: BackupBudget | int | None = None,
                 max_descent: int = 256):
        self.hierarchy = hierarchy
        self.budget = as_budget(budget)
        self.max_descent = max_descent
        self.stack: list[Frame] = []
        self.status = SolverStatus()
        self.stats = PlannerStats()
        self._spent_before = self.budget.spent  # the budget may be shared: count only our planners' backups
        self._ruled_out: dict[Invocation, dict[State, set]] = {}
        self._suspended: list[Frame] = []
        self.on_push: Callable[[list[Frame]], None] | None = None

    def __deepcopy__(self, memo) -> "OnlineAMDPSolver":
        """An independent solver: its stack frames, ruled-out actions, budget and statistics are copied; the
        hierarchy and each frame's node, task, planner and (final) policy, which planning never changes, are shared."""
        shared = {id(self.hierarchy): self.hierarchy, **{id(n): n for n in self.hierarchy.nodes.values()}}
        for frame in self.stack + self._suspended:
            for part in (frame.node, frame.task, frame.planner, frame.policy):
                shared[id(part)] = part
        memo.update(shared)
        twin = object.__new__(OnlineAMDPSolver)
        memo[id(self)] = twin
        for key, value in vars(self).items():
            setattr(twin, key, copy.deepcopy(value, memo))
        return twin

    @property
    def task_stack(self) -> list[str]:
        return [str(f) for f in self.stack]

    def act(self, ground_state: State) -> Any:
        """The primitive action for ``ground_state``, or ``None`` once the root task has ended."""
        if self.status.done:
            return None
        t0 = time.perf_counter()
        try:
            return self._act(ground_state)
        except PlanningFailure as failure:
            self.status = SolverStatus(done=True, success=False, reason=f"{self._where()}: {failure}")
            self.stack.clear()
            return None
        finally:
            self.stats.wall_s += time.perf_counter() - t0
            self.stats.backups = self.budget.spent - self._spent_before
            self.stats.budget_exhausted = (self.stats.budget_exhausted or self.budget.exhausted
                                           or any(f.planner.stats.budget_exhausted for f in self.stack))

    @property
    def backups(self) -> int:
        return self.stats.backups

    def _where(self) -> str:
        return " > ".join(self.task_stack) or str(self.hierarchy.root)

    def _act(self, ground_state: State) -> Any:
        self._suspended = []
        self._prune(ground_state)
        if self.status.done:
            return None
        if not self.stack:
            root = self._frame(self.hierarchy.root, ground_state, None)
            if root is None:
                return None
        for _ in range(self.max_descent):
            top = self.stack[-1]
            abstract = top.node.project(top.invocation.args, ground_state)
            try:
                action = top.policy.action(abstract)
            except PlanningFailure as failure:
                self._abandon(len(self.stack) - 1, ground_state, str(failure))
                continue
            top.action = action
            if not isinstance(action, Invocation) or action.node not in self.hierarchy.nodes:
                return action
            if self._resume(action, ground_state, abstract):
                continue
            try:
                child = self._frame(action, ground_state, abstract)
            except PlanningFailure as failure:
                self._rule_out(len(self.stack) - 1, abstract, action, ground_state, f"{action}: {failure}")
                continue
            if child is None:
                return None
        raise PlanningFailure(f"no primitive action after {self.max_descent} descents and re-plans")

    def _resume(self, invocation: Invocation, ground_state: State, parent_state: State) -> bool:
        """Keep the subtask a re-planning parent chose again, with its policy, if it has not ended.

        Re-invoking the same subtask with the same arguments continues it; its
        planner's work is reused instead of being thrown away.
        """
        if not self._suspended or self._suspended[0].invocation != invocation:
            self._suspended = []
            return False
        frame = self._suspended.pop(0)
        if frame.task.is_terminal(frame.node.project(frame.invocation.args, ground_state)):
            self._suspended = []
            return False
        frame.parent_state = parent_state
        self.stack.append(frame)
        return True

    def _abandon(self, index: int, ground_state: State, reason: str) -> None:
        """The subtask at ``index`` cannot be completed: its parent rules it out, or the root fails."""
        if index == 0:
            raise PlanningFailure(reason)
        frame = self.stack[index]
        self._rule_out(index - 1, frame.parent_state, frame.invocation, ground_state, f"{frame.invocation}: {reason}")

    def _rule_out(self, index: int, abstract: State, invocation: Invocation, ground_state: State, reason: str) -> None:
        """Forbid ``invocation`` in ``abstract`` for the frame at ``index`` and plan that frame again."""
        del self.stack[index + 1:]
        frame = self.stack[index]
        self._ruled_out.setdefault(frame.invocation, {}).setdefault(abstract, set()).add(invocation)
        current = frame.node.project(frame.invocation.args, ground_state)
        try:
            frame.planner, frame.policy = self._plan(frame.node, frame.invocation, frame.task, current)
        except PlanningFailure as failure:
            self._abandon(index, ground_state, f"{reason}; then {failure}")

    def _plan(self, node: AMDPNode, invocation: Invocation, task: Task, start: State) -> tuple[Planner, Policy]:
        heuristic = node.heuristic(invocation.args, task) if node.heuristic else None
        excluded = self._ruled_out.get(invocation)
        domain = WithoutActions(node.domain, excluded) if excluded else node.domain
        planner = node.planner(self.budget)
        self.stats.plans += 1
        try:
            policy = planner.plan(Problem(domain, task, start, node.gamma, heuristic=heuristic))
        finally:
            self.stats.budget_exhausted = self.stats.budget_exhausted or planner.stats.budget_exhausted
        return planner, policy

    def _frame(self, invocation: Invocation, ground_state: State, parent_state: State | None) -> Frame | None:
        node = self.hierarchy.nodes[invocation.node]
        start = node.project(invocation.args, ground_state)
        task = node.task(invocation.args, start)
        if task.is_terminal(start):
            if parent_state is None:
                self.status = SolverStatus(done=True, success=task.is_goal(start),
                                           reason="the goal already holds" if task.is_goal(start) else "the task failed at once")
                return None
            raise PlanningFailure(f"subtask {invocation} ended as soon as it began: "
                                  "the parent's abstract model disagrees with its termination set")
        frame = Frame(invocation, node, task, *self._plan(node, invocation, task, start), parent_state)
        self.stack.append(frame)
        if self.on_push is not None:
            self.on_push(self.stack)
        return frame

    def _prune(self, ground_state: State) -> None:
        """Pop every subtask that terminated or whose parent's abstract state changed."""
        for i, frame in enumerate(self.stack):
            abstract = frame.node.project(frame.invocation.args, ground_state)
            if frame.task.is_terminal(abstract):
                if i == 0:
                    success = frame.task.is_goal(abstract)
                    self.status = SolverStatus(done=True, success=success,
                                               reason="goal reached" if success else "the root task failed")
                del self.stack[i:]
                return
            if i + 1 < len(self.stack) and self.stack[i + 1].parent_state != abstract:
                self._suspended = self.stack[i + 1:]
                del self.stack[i + 1:]
                return
