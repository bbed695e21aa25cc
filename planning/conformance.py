"""Conformance checks every planner must pass, as reusable test utilities.

In the spirit of Gymnasium's environment checker: ``check_planner(make)``
runs a planner factory through the contract of ``planners.base`` on a small
noisy grid world: it solves, counts backups and time, honours a budget and
reports running out of it, stays anytime, fails explicitly on an unreachable
goal, and is deterministic under a seed.

Hierarchical solvers (the online AMDP solver, MAXQ-Q) do not take a flat
:class:`Problem`: they take a hierarchy, and they plan while they act
(``act(state) -> action | None``). :func:`check_hierarchical_solver` holds
them to the same clauses on the same grid world, through a hierarchy built
for it (:func:`grid_amdp_hierarchy`, :func:`grid_maxq_hierarchy`), plus the
ones of an online solver: an inspectable task stack, root first, and a
status that says when and how the root task ended. One clause differs, and
says so: a learner (MAXQ-Q) cannot prove a goal unreachable, so with
``proves_infeasibility=False`` it must only never claim it reached it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from .amdp import AMDPHierarchy, AMDPNode, Invocation, SolverStatus
from .execution import PolicyActor, run_episode
from .maxq import MAXQHierarchy, MaxNode
from .mdp import Action, Domain, PredicateTask, Problem, State, steps_heuristic
from .planners import BRTDP, ValueIteration
from .planners.base import BackupBudget, Planner, PlannerStats, PlanningFailure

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
    assert not planner.stats.budget_exhausted, "reported an unlimited budget exhausted"

    budget = BackupBudget(7)
    small = make(budget)
    policy = small.plan(grid_problem(noise=noise))
    assert budget.spent <= 7 and small.stats.backups <= 7, f"overspent a budget of 7: {small.stats.backups}"
    assert policy.action((0, 0)) in MOVES, "an exhausted planner must still answer (anytime)"
    assert small.stats.budget_exhausted, "did not report that a budget of 7 ran out"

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


# --------------------------------------------------------------------------- hierarchical solvers

class HierarchicalSolver(Protocol):
    """An online solver of a hierarchy: it plans (or learns) within ``budget`` while it picks each primitive.

    ``task_stack`` names the current subtasks root first (``"L1 root()"``,
    ...); ``status`` says whether the root task ended and how.
    """

    budget: BackupBudget
    stats: PlannerStats
    status: SolverStatus

    @property
    def task_stack(self) -> list[str]: ...

    def act(self, state: State) -> Action | None: ...


@dataclass(frozen=True)
class GridCase:
    """The conformance grid world as a hierarchy sees it: ``n`` x ``n`` cells in square rooms of ``room`` cells a side.

    The agent starts at (0, 0); the goal is the far corner. ``start(rng)``
    draws the learning episodes' starts (any free cell but the goal).
    """

    n: int = 6
    noise: float = 0.2
    walls: frozenset = frozenset()
    room: int = 2
    gamma: float = 0.95

    @property
    def goal(self) -> tuple[int, int]:
        return (self.n - 1, self.n - 1)

    @property
    def domain(self) -> GridWorld:
        return GridWorld(self.n, self.noise, self.walls)

    @property
    def task(self) -> PredicateTask:
        goal = self.goal
        return PredicateTask(goal=lambda s: s == goal, description=f"reach {goal}")

    def room_of(self, cell: tuple[int, int]) -> tuple[int, int]:
        return (cell[0] // self.room, cell[1] // self.room)

    def rooms_next_to(self, room: tuple[int, int]) -> list[tuple[int, int]]:
        side = -(-self.n // self.room)
        return [(room[0] + dx, room[1] + dy) for dx, dy in MOVES.values()
                if 0 <= room[0] + dx < side and 0 <= room[1] + dy < side]

    def steps_to_room(self, cell: tuple[int, int], room: tuple[int, int]) -> int:
        """Fewest moves from ``cell`` into ``room``, walls ignored (a lower bound)."""
        low = (room[0] * self.room, room[1] * self.room)
        return sum(max(0, low[i] - cell[i], cell[i] - (low[i] + self.room - 1)) for i in (0, 1))

    def start(self, rng: np.random.Generator) -> tuple[int, int]:
        free = [(x, y) for x in range(self.n) for y in range(self.n) if (x, y) not in self.walls and (x, y) != self.goal]
        return free[int(rng.integers(len(free)))]


def grid_amdp_hierarchy(case: GridCase, seed: int = 0) -> AMDPHierarchy:
    """A two-level AMDP over the grid (ICAPS 2017, section 3): rooms above, cells below.

    L1 ``root()``: abstract state ``(room, at goal)``; actions ``go(room)`` to
    a neighbouring room and, in the goal's room, ``reach()``, each assumed to
    succeed; solved by value iteration. L0 ``go(room)`` ends in any cell of
    that room (and fails in a third room), ``reach()`` at the goal (failing
    outside its room), a failure costing ten steps; both on the ground grid
    with its noise, solved by BRTDP (seeded from ``seed``) with the
    walls-ignored distance as bound.
    """
    seeds = itertools.count(seed * 7919)
    goal_room = case.room_of(case.goal)

    class Rooms(Domain):
        def actions(self, state):
            room, done = state
            if done:
                return ()
            near = [Invocation("go", r) for r in case.rooms_next_to(room)]
            return near + [Invocation("reach")] if room == goal_room else near

        def transitions(self, state, action):
            room, _ = state
            return [(1.0, (room, True) if action.node == "reach" else (action.args, False))]

    def go_task(args, start):
        here = case.room_of(start)
        return PredicateTask(goal=lambda c: case.room_of(c) == args, failure=lambda c: case.room_of(c) not in (here, args),
                             failure_reward=-10.0, description=f"into room {args}")

    def reach_task(args, start):
        return PredicateTask(goal=lambda c: c == case.goal, failure=lambda c: case.room_of(c) != goal_room,
                             failure_reward=-10.0, description=f"reach {case.goal}")

    def go_bound(args, task):
        return steps_heuristic(lambda c: case.steps_to_room(c, args), case.gamma)

    def reach_bound(args, task):
        return steps_heuristic(lambda c: abs(case.goal[0] - c[0]) + abs(case.goal[1] - c[1]), case.gamma)

    def brtdp(budget):
        return BRTDP(budget, seed=next(seeds))

    grid = case.domain
    nodes = {
        "root": AMDPNode("root", 1, lambda args, c: (case.room_of(c), c == case.goal), Rooms(),
                         lambda args, s: PredicateTask(goal=lambda a: a[1], description="at the goal"),
                         ValueIteration, gamma=case.gamma),
        "go": AMDPNode("go", 0, lambda args, c: c, grid, go_task, brtdp, heuristic=go_bound, gamma=case.gamma),
        "reach": AMDPNode("reach", 0, lambda args, c: c, grid, reach_task, brtdp, heuristic=reach_bound,
                          gamma=case.gamma),
    }
    return AMDPHierarchy(nodes, Invocation("root"))


def grid_maxq_hierarchy(case: GridCase) -> MAXQHierarchy:
    """The MAXQ graph of the same rooms (Dietterich 2000, section 3): ``root`` chooses ``navigate(room)``
    into a neighbouring room or, in the goal's room, ``navigate(goal)``; each navigates by the four moves.
    No state abstraction: every table cell is a grid cell."""
    goal_room = case.room_of(case.goal)
    moves = tuple(Invocation(m) for m in MOVES)

    def children(args, cell):
        room = case.room_of(cell)
        near = [Invocation("navigate", r) for r in case.rooms_next_to(room)]
        return near + [Invocation("navigate", ("goal",))] if room == goal_room else near

    def arrived(args, cell):
        return cell == case.goal if args == ("goal",) else case.room_of(cell) == args

    nodes = {m: MaxNode(m, 0, action=lambda args, a=m: a) for m in MOVES}
    nodes["navigate"] = MaxNode("navigate", 1, terminal=arrived, children=lambda args, c: moves)
    nodes["root"] = MaxNode("root", 2, terminal=lambda args, c: c == case.goal, children=children)
    return MAXQHierarchy(nodes, Invocation("root"))


def check_hierarchical_solver(make: Callable[[GridCase, BackupBudget, int], HierarchicalSolver],
                              proves_infeasibility: bool = True) -> None:
    """Assert the planner contract for an online hierarchical solver; raises AssertionError naming the clause.

    ``make(case, budget, seed)`` builds the solver for the grid ``case``,
    spending from ``budget``. The clauses: it reaches the goal, counting
    every backup it spends and its wall time; its task stack is root first,
    one level down per entry; it says the root task succeeded; a budget of 7
    is honoured, reported exhausted, and still answered; the same seed gives
    the same actions; an unreachable goal ends the root task in failure
    (``proves_infeasibility``) or, for a learner, is at least never reported
    reached.
    """
    case = GridCase()
    budget = BackupBudget(None)
    solver = make(case, budget, 0)
    stacks: list[list[str]] = []
    result = _run(case, solver, on_step=lambda t, s, a: stacks.append(list(solver.task_stack)))
    assert result.success, f"did not reach the goal: {result.reason}"
    assert solver.stats.backups > 0, "counted no backups"
    assert solver.stats.backups == budget.spent, f"counted {solver.stats.backups} backups, spent {budget.spent}"
    assert solver.stats.wall_s > 0.0, "measured no wall time"
    assert not solver.stats.budget_exhausted, "reported an unlimited budget exhausted"
    assert stacks and all(stack and stack[0] == stacks[0][0] for stack in stacks), "the stack lost its root"
    assert all(_levels(stack) == sorted(set(_levels(stack)), reverse=True) for stack in stacks), \
        f"a task stack is not root first, one level down per entry: {max(stacks, key=len)}"
    assert solver.act(case.goal) is None and solver.status.done and solver.status.success, \
        f"did not report the root task done at the goal: {solver.status}"

    budget = BackupBudget(7)
    small = make(case, budget, 0)
    assert small.act((0, 0)) in MOVES, "an exhausted solver must still answer (anytime)"
    assert budget.spent <= 7 and small.stats.backups <= 7, f"overspent a budget of 7: {small.stats.backups}"
    assert small.stats.budget_exhausted, "did not report that a budget of 7 ran out"

    first, again = (_run(case, make(case, BackupBudget(None), 3)).actions for _ in range(2))
    assert first == again, "the same seed must give the same actions"

    walled = GridCase(walls=frozenset({(4, 5), (5, 4), (4, 4)}))
    budget = BackupBudget(20_000)
    stuck = make(walled, budget, 0)
    result = _run(walled, stuck)
    assert not result.success and not stuck.status.success, "reached an unreachable goal"
    assert budget.spent <= 20_000, f"overspent a budget of 20,000: {budget.spent}"
    if proves_infeasibility:
        assert stuck.status.done, f"an unreachable goal must end the root task in failure ({result.reason})"


def _run(case: GridCase, solver: HierarchicalSolver, on_step=None):
    """One episode of ``solver`` from (0, 0), at most 200 steps, the world's noise drawn from seed 0."""
    return run_episode(case.domain, (0, 0), solver, case.task.is_goal, np.random.default_rng(0), 200,
                       backups=lambda: solver.stats.backups, on_step=on_step)


def _levels(stack: list[str]) -> list[int]:
    """The levels of a task stack's entries (each reads ``"L<level> <subtask>"``)."""
    return [int(entry.split()[0][1:]) for entry in stack]
