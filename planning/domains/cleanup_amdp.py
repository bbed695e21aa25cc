"""The three-level AMDP hierarchy of Cleanup World (ICAPS 2017, dissertation 3.3.2).

- L2, rooms: the agent's and each goal object's room (or doorway);
  actions ``agentToRoom(r)``, ``blockToRoom(b, r)`` into adjacent rooms.
- L1, regions: rooms and doorways; ``agentToRegion(g)`` and
  ``blockToRegion(b, g)`` into an adjacent region, the latter only with the
  agent beside the object's region.
- L0, the grid: each L1 action is solved over the ground domain, restricted
  to the regions it starts and ends in (leaving them, or moving another
  object to another region, is failure: it would change the abstract state
  the parent chose the action in), by A* or BRTDP with a Manhattan
  heuristic.

Each subtask abstracts away the objects it does not concern (AMDP state
abstraction): ``blockToRoom(b, r)`` at L1 sees only the agent and ``b``.
"""

from __future__ import annotations

from typing import Callable, Sequence

from ..amdp import AMDPHierarchy, AMDPNode, Invocation
from ..mdp import Domain, PredicateTask, steps_heuristic
from ..oomdp import GroundedProposition, ObjectInstance, OOState
from ..planners import AStar, BRTDP, ValueIteration
from ..planners.base import BackupBudget
from .cleanup import (AGENT, AGENT_IN_DOOR, AGENT_IN_ROOM, BLOCK, BLOCK_IN_DOOR, BLOCK_IN_ROOM, X, Y,
                      CleanupDomain, CleanupLayout)

REGION = "region"
AGENT_TO_ROOM, BLOCK_TO_ROOM = "agentToRoom", "blockToRoom"
AGENT_TO_REGION, BLOCK_TO_REGION = "agentToRegion", "blockToRegion"
GRID_STEP = "gridStep"
"""The level-0 leaf of a step goal (``goNorth``): one cell in a heading, run by the robot's grid-step skill."""
ROOT = "root"


def abstract_state(layout: CleanupLayout, ground: OOState, agent: str, blocks: Sequence[str]) -> OOState:
    """Project the ground state to the regions of the agent and the named objects (F1; F2 keeps the same form)."""
    cells = layout.region_at
    a = ground.object(agent)
    objects = [ObjectInstance(agent, AGENT, {REGION: cells[(a[X], a[Y])]})]
    for name in blocks:
        b = ground.object(name)
        objects.append(ObjectInstance(name, BLOCK, {REGION: cells[(b[X], b[Y])]}))
    return OOState(objects)


def _unlocked_adjacency(layout: CleanupLayout, ground: OOState) -> dict[str, tuple[str, ...]]:
    locked = {d.name for d in layout.config.doors if ground.object(d.name)["locked"]}
    return {g: tuple(n for n in ns if n not in locked) for g, ns in layout.adjacent.items() if g not in locked}


class RoomsDomain(Domain):
    """L2: the agent and objects move between rooms joined by an unlocked door."""

    def __init__(self, layout: CleanupLayout, adjacency: dict[str, tuple[str, ...]]):
        rooms = set(layout.rooms)
        self.next_rooms = {g: tuple(sorted({r for d in adjacency[g] for r in adjacency.get(d, ()) if r != g} if g in rooms
                                           else [r for r in adjacency[g]]))
                           for g in adjacency}

    def actions(self, state: OOState) -> list[Invocation]:
        acts = []
        for obj in state.objects():
            for room in self.next_rooms[obj[REGION]]:
                acts.append(Invocation(AGENT_TO_ROOM, (room,)) if obj.cls == AGENT else Invocation(BLOCK_TO_ROOM, (obj.name, room)))
        return acts

    def transitions(self, state: OOState, action: Invocation):
        if action.node == AGENT_TO_ROOM:
            agent = state.objects_of_class(AGENT)[0]
            return [(1.0, state.replace(agent.with_values(region=action.args[0])))]
        block, room = action.args
        agent = state.objects_of_class(AGENT)[0]
        return [(1.0, state.replace(state.object(block).with_values(region=room), agent.with_values(region=room)))]


class RegionsDomain(Domain):
    """L1: the agent steps between adjacent regions; it pushes an object into a
    region adjacent to the object's when it stands in or beside the object's region."""

    def __init__(self, adjacency: dict[str, tuple[str, ...]]):
        self.adjacency = adjacency

    def actions(self, state: OOState) -> list[Invocation]:
        agent = state.objects_of_class(AGENT)[0]
        here = agent[REGION]
        acts = [Invocation(AGENT_TO_REGION, (g,)) for g in self.adjacency[here]]
        for block in state.objects_of_class(BLOCK):
            there = block[REGION]
            if here == there or here in self.adjacency[there]:
                acts.extend(Invocation(BLOCK_TO_REGION, (block.name, g)) for g in self.adjacency[there])
        return acts

    def transitions(self, state: OOState, action: Invocation):
        agent = state.objects_of_class(AGENT)[0]
        if action.node == AGENT_TO_REGION:
            return [(1.0, state.replace(agent.with_values(region=action.args[0])))]
        block = state.object(action.args[0])
        return [(1.0, state.replace(block.with_values(region=action.args[1]), agent.with_values(region=block[REGION])))]


def _region_goal(entity: str, region: str) -> Callable[[OOState], bool]:
    return lambda s: s.object(entity)[REGION] == region


def _goal_conditions(goal: Sequence[GroundedProposition], layout: CleanupLayout) -> list[tuple[str, str]]:
    """Ground goal propositions as (entity, region) pairs."""
    pairs = []
    for prop in goal:
        if prop.function not in (AGENT_IN_ROOM, BLOCK_IN_ROOM, AGENT_IN_DOOR, BLOCK_IN_DOOR):
            raise ValueError(f"the Cleanup AMDP cannot plan for {prop}: only agentInRoom, blockInRoom, agentInDoor, blockInDoor")
        entity, region = prop.arguments
        if region not in layout.region_cells:
            raise ValueError(f"goal {prop} names no room or door of the layout")
        pairs.append((entity, region))
    return pairs


def cleanup_hierarchy(
    layout: CleanupLayout,
    domain: CleanupDomain,
    goal: Sequence[GroundedProposition],
    initial: OOState,
    leaf_planner: str = "brtdp",
    heuristic: bool = True,
    gamma: float = 0.99,
    brtdp_epsilon: float = 0.5,
    brtdp_trials: int = 10,
    seed: int = 0,
) -> AMDPHierarchy:
    """The AMDP for a conjunctive ground goal over ``layout``.

    ``leaf_planner`` is ``"brtdp"`` or ``"astar"``; ``heuristic=False`` gives
    the NH variant (L0 planned without the Manhattan heuristic). L0 BRTDP runs
    at most ``brtdp_trials`` trials from each state it plans from (online use).
    """
    agent = layout.config.agent.name
    pairs = _goal_conditions(goal, layout)
    goal_blocks = sorted({e for e, _ in pairs if e != agent})
    adjacency = _unlocked_adjacency(layout, initial)
    rooms_domain, regions_domain = RoomsDomain(layout, adjacency), RegionsDomain(adjacency)
    distance = {g: layout.manhattan_to_region(g) for g in layout.region_cells}

    def exact(budget: BackupBudget):
        return ValueIteration(budget)

    root = AMDPNode(
        ROOT, 2,
        project=lambda args, s: abstract_state(layout, s, agent, goal_blocks),
        domain=rooms_domain,
        task=lambda args, s: PredicateTask(goal=lambda t: all(t.object(e)[REGION] == g for e, g in pairs),
                                           description=" & ".join(map(str, goal))),
        planner=exact, gamma=gamma,
    )
    agent_to_room = AMDPNode(
        AGENT_TO_ROOM, 1,
        project=lambda args, s: abstract_state(layout, s, agent, ()),
        domain=regions_domain,
        task=lambda args, s: PredicateTask(goal=_region_goal(agent, args[0]), description=f"{agent} in {args[0]}"),
        planner=exact, gamma=gamma,
    )
    block_to_room = AMDPNode(
        BLOCK_TO_ROOM, 1,
        project=lambda args, s: abstract_state(layout, s, agent, (args[0],)),
        domain=regions_domain,
        task=lambda args, s: PredicateTask(goal=_region_goal(args[0], args[1]), description=f"{args[0]} in {args[1]}"),
        planner=exact, gamma=gamma,
    )

    def region(s: OOState, name: str) -> str | None:
        obj = s.object(name)
        return layout.region_at.get((obj[X], obj[Y]))

    blocks = [o.name for o in layout.config.objects]

    def regions(s: OOState, names) -> tuple:
        return tuple(region(s, n) for n in names)

    def agent_to_region_task(args, s):
        target, start = args[0], region(s, agent)
        allowed, still = {start, target}, regions(s, blocks)
        return PredicateTask(goal=lambda t: region(t, agent) == target and regions(t, blocks) == still,
                             failure=lambda t: region(t, agent) not in allowed or regions(t, blocks) != still,
                             description=f"{agent} to {target}")

    def block_to_region_task(args, s):
        block, target = args
        block_allowed = {region(s, block), target}
        agent_allowed = block_allowed | {region(s, agent)}
        others = [b for b in blocks if b != block]
        still = regions(s, others)
        return PredicateTask(goal=lambda t: region(t, block) == target and regions(t, others) == still,
                             failure=lambda t: (region(t, block) not in block_allowed or region(t, agent) not in agent_allowed
                                                or regions(t, others) != still),
                             description=f"{block} to {target}")

    def agent_steps(args):
        d = distance[args[0]]
        return lambda s: d[(s.object(agent)[X], s.object(agent)[Y])]

    def block_steps(args):
        block, target = args
        d = distance[target]

        def steps(s):
            a, b = s.object(agent), s.object(block)
            return d[(b[X], b[Y])] + max(0, abs(a[X] - b[X]) + abs(a[Y] - b[Y]) - 1)
        return steps

    def leaf(steps_for):
        def heuristic_for(args, task):
            return steps_heuristic(steps_for(args), gamma) if heuristic else None

        def planner(budget: BackupBudget):
            if leaf_planner == "astar":
                return AStar(budget)
            return BRTDP(budget, epsilon=brtdp_epsilon, max_trials=brtdp_trials, seed=seed)
        return heuristic_for, planner

    agent_h, agent_planner = leaf(agent_steps)
    block_h, block_planner = leaf(block_steps)
    agent_to_region = AMDPNode(AGENT_TO_REGION, 0, project=lambda args, s: s, domain=domain,
                               task=agent_to_region_task, planner=agent_planner, heuristic=agent_h, gamma=gamma)
    block_to_region = AMDPNode(BLOCK_TO_REGION, 0, project=lambda args, s: s, domain=domain,
                               task=block_to_region_task, planner=block_planner, heuristic=block_h, gamma=gamma)
    nodes = {n.name: n for n in (root, agent_to_room, block_to_room, agent_to_region, block_to_region)}
    return AMDPHierarchy(nodes, Invocation(ROOT))
