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
changes) re-project and plan again. Because every step re-projects, the
solver completes its task when the world changes under it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Hashable

from .mdp import Domain, Problem, State, Task
from .planners.base import BackupBudget, Planner, PlannerStats, PlanningFailure, Policy, as_budget


@dataclass(frozen=True)
class Invocation:
    """A grounded subtask, ``node(args)``: an abstract action of the level above."""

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
    """A subtask on the stack: what was invoked, its task and policy, where it was chosen."""

    invocation: Invocation
    node: AMDPNode
    task: Task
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


class OnlineAMDPSolver:
    """Algorithm 1 of ICAPS 2017, stepped: ``act(ground_state)`` returns the next primitive.

    ``task_stack`` is the current chain of subtasks from the root down,
    inspectable at every step; ``stats`` sums the planners' backups and wall
    time; ``status`` says whether the root task ended and how.
    """

    def __init__(self, hierarchy: AMDPHierarchy, budget: BackupBudget | int | None = None,
                 max_descent: int = 64):
        self.hierarchy = hierarchy
        self.budget = as_budget(budget)
        self.max_descent = max_descent
        self.stack: list[Frame] = []
        self.status = SolverStatus()
        self.stats = PlannerStats()
        self._planners: list[Planner] = []
        self.on_push: Callable[[list[Frame]], None] | None = None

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
            self.stats.backups = sum(p.stats.backups for p in self._planners)

    @property
    def backups(self) -> int:
        return self.stats.backups

    def _where(self) -> str:
        return " > ".join(self.task_stack) or str(self.hierarchy.root)

    def _act(self, ground_state: State) -> Any:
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
            action = top.policy.action(abstract)
            top.action = action
            if not isinstance(action, Invocation):
                return action
            child = self._frame(action, ground_state, abstract)
            if child is None:
                return None
        raise RuntimeError(f"the hierarchy descended {self.max_descent} times without reaching a primitive: {self._where()}")

    def _frame(self, invocation: Invocation, ground_state: State, parent_state: State | None) -> Frame | None:
        node = self.hierarchy.nodes[invocation.node]
        start = node.project(invocation.args, ground_state)
        task = node.task(invocation.args, start)
        if task.is_terminal(start):
            if parent_state is None:
                self.status = SolverStatus(done=True, success=task.is_goal(start),
                                           reason="the goal already holds" if task.is_goal(start) else "the task failed at once")
                return None
            raise RuntimeError(
                f"subtask {invocation} ended as soon as it began under {self._where()}: "
                "its parent's abstract model disagrees with its termination set"
            )
        heuristic = node.heuristic(invocation.args, task) if node.heuristic else None
        problem = Problem(node.domain, task, start, node.gamma, heuristic=heuristic)
        planner = node.planner(self.budget)
        self._planners.append(planner)
        frame = Frame(invocation, node, task, planner.plan(problem), parent_state)
        self.stack.append(frame)
        self.stats.plans += 1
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
                del self.stack[i + 1:]
                return
