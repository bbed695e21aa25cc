"""From a grounded reward function at a level to a planner acting in a Cleanup World.

Arumugam et al. (RSS 2017), dissertation 4.5: a goal grounded at level k is
solved by the AMDP rooted at level k: L2 goals by the full hierarchy
(rooms, then regions, then the grid), L1 goals (rooms and doorways) by the
hierarchy below a regions-level root, L0 goals by the grid planner alone.
The three planners of the response-time experiment are

- ``amdp``: that AMDP, with A* and the Manhattan heuristic at L0,
- ``nh``: the same AMDP without the heuristic,
- ``base``: flat BRTDP over the ground MDP, without a heuristic.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..planning.amdp import AMDPNode, OnlineAMDPSolver
from ..planning.domains.cleanup import (OFFSETS, X, Y, AgentSpec, CleanupConfig, CleanupDomain, CleanupLayout,
                                        DoorSpec, ObjectSpec, RoomSpec)
from ..planning.domains.cleanup_amdp import AGENT_TO_ROOM, ROOT, cleanup_hierarchy
from ..planning.domains.cleanup_scenarios import flat_steps_bound, goal_propositions
from ..planning.execution import PolicyActor, run_episode
from ..planning.mdp import Goal, PredicateTask, Problem, steps_heuristic
from ..planning.planners import AStar, BRTDP
from ..planning.planners.base import BackupBudget, as_budget
from .dataset import corpus_layout
from ..planning.task_spec import STEPS, parse_reward_function

PLANNERS = ("amdp", "nh", "base")
GAMMA = 0.99


def doubled(config: CleanupConfig) -> CleanupConfig:
    """The same world with every coordinate doubled: rooms twice as wide and tall, doors and objects
    at the corresponding cells (a door at a wall stays at that wall)."""
    return CleanupConfig(
        rooms=tuple(RoomSpec(r.name, r.colour, 2 * r.left, 2 * r.bottom, 2 * r.right, 2 * r.top) for r in config.rooms),
        doors=tuple(DoorSpec(d.name, 2 * d.x, 2 * d.y, d.locked) for d in config.doors),
        objects=tuple(ObjectSpec(o.name, 2 * o.x, 2 * o.y, o.shape, o.colour) for o in config.objects),
        agent=AgentSpec(2 * config.agent.x, 2 * config.agent.y, config.agent.direction, config.agent.name),
        move_noise=config.move_noise)


@dataclass
class PlanningWorld:
    """A layout with its domain and start state, and the goal tasks built for it (cached)."""

    layout: CleanupLayout
    domain: CleanupDomain = field(init=False)
    initial: Any = field(init=False)

    def __post_init__(self) -> None:
        self.domain = CleanupDomain(self.layout)
        self.initial = self.layout.initial_state()

    def task(self, reward: str):
        """The ground task for a grounded reward function, its (thing, region) pairs and a steps lower bound."""
        rf = parse_reward_function(reward)
        if len(rf.atoms) == 1 and rf.atoms[0].function in STEPS:
            agent = self.initial.object(self.layout.config.agent.name)
            dx, dy = OFFSETS[STEPS[rf.atoms[0].function]]
            target = (agent[X] + dx, agent[Y] + dy)
            name = agent.name
            task = PredicateTask(goal=lambda s: (s.object(name)[X], s.object(name)[Y]) == target,
                                 description=f"{name} at {target}")
            return task, None, lambda s: abs(s.object(name)[X] - target[0]) + abs(s.object(name)[Y] - target[1])
        pairs = [(a.args[0], a.args[1]) for a in rf.atoms]
        return Goal(goal_propositions(self.layout, pairs)), pairs, flat_steps_bound(self.layout, pairs)


def make_actor(world: PlanningWorld, planner: str, level: int, reward: str, seed: int = 0,
               budget: BackupBudget | int | None = None):
    """An actor (``act(state)`` -> primitive) that solves the grounded goal with ``planner``,
    spending at most ``budget`` backups (A* expansions count as backups)."""
    budget = as_budget(budget)
    if planner not in PLANNERS:
        raise ValueError(f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}")
    task, pairs, bound = world.task(reward)
    if planner == "base":
        return PolicyActor(BRTDP(budget, epsilon=0.5, seed=seed), Problem(world.domain, task, world.initial, GAMMA))
    heuristic = planner == "amdp"
    if level == 0 or pairs is None:
        problem = Problem(world.domain, task, world.initial, GAMMA,
                          heuristic=steps_heuristic(bound, GAMMA) if heuristic else None)
        return PolicyActor(AStar(budget, heuristic=bound if heuristic else None), problem)
    hierarchy = cleanup_hierarchy(world.layout, world.domain, task.propositions, world.initial, "astar", heuristic,
                                  GAMMA, seed=seed)
    if level == 1:
        top = hierarchy.nodes[ROOT]
        nodes = dict(hierarchy.nodes)
        nodes[ROOT] = AMDPNode(ROOT, 1, project=top.project, domain=hierarchy.nodes[AGENT_TO_ROOM].domain,
                               task=top.task, planner=top.planner, gamma=GAMMA)
        hierarchy = type(hierarchy)(nodes, hierarchy.root)
    return OnlineAMDPSolver(hierarchy, budget)


@dataclass
class Episode:
    """An executed plan: the subtasks pushed and actions taken, as text lines."""

    success: bool
    steps: int
    reason: str
    response_s: float
    lines: list[str]


def plan_episode(level: int, grounded: str, world: PlanningWorld | None = None, seed: int = 0,
                 max_steps: int = 200) -> Episode:
    """Plan and execute ``grounded`` with the AMDP rooted at ``level`` (in the corpus's layout by default)."""
    import time

    world = world or PlanningWorld(corpus_layout())
    actor = make_actor(world, "amdp", level, grounded, seed)
    task = world.task(grounded)[0]
    lines: list[str] = []
    if hasattr(actor, "on_push"):
        actor.on_push = lambda stack: lines.append("  " * (len(stack) - 1) + f"▸ {stack[-1]}")
    first: list[float] = []
    inner = actor.act

    def timed_act(state):
        t0 = time.perf_counter()
        action = inner(state)
        if not first:
            first.append(time.perf_counter() - t0)
        return action

    actor.act = timed_act
    result = run_episode(world.domain, world.initial, actor, task.is_goal, np.random.default_rng(seed), max_steps,
                         backups=lambda: 0, on_step=lambda t, s, a: lines.append(f"    t={t}: {a}"))
    return Episode(result.success, result.steps, result.reason, first[0] if first else 0.0, lines)
