"""The three-level AMDP hierarchy of Taxi (ICAPS 2017 section 5, dissertation 3.3.1).

- L2, root: the passenger's location (a coloured location or in the taxi)
  and destination; actions ``get()`` and ``put()``.
- L1, ``get()`` and ``put()``: which location the taxi is at (or none) and
  where the passenger is; actions ``nav(l)`` for each location, and the
  primitives ``pickup`` and ``putdown``. ``get`` ends with the passenger in
  the taxi, ``put`` with the passenger delivered.
- L0, ``nav(l)``: the taxi's cell on the ground grid, with the ground move
  noise; goal: the taxi at ``l``; primitives ``north``, ``south``, ``east``,
  ``west``; solved by BRTDP or A*, both with the Manhattan distance to ``l``
  as the optimistic bound (:func:`steps_heuristic`).

The abstract models of L2 and L1 are deterministic, as the abstraction is:
``nav(l)`` ends with the taxi at ``l``, ``get`` with the passenger aboard.
The fickle passenger's change of destination is *not* modelled there; it is
left to re-projection. It happens in the ground model, on the first move of
``nav(destination)``; the online solver re-projects every step, sees the
root's abstract state (its destination) change, drops ``put`` and its
``nav``, and plans ``put`` again for the new destination. Modelling it in
``put``'s abstract model would need the ground "just picked up" flag at L1
and would not change the L1 policy: the fickle move cannot be avoided or
steered, so the best plan is always to head for the current destination.
"""

from __future__ import annotations

import itertools
from typing import Callable, Hashable, Sequence

from ..amdp import AMDPHierarchy, AMDPNode, Invocation
from ..mdp import Domain, PredicateTask, steps_heuristic
from ..oomdp import ObjectInstance, OOState
from ..planners import AStar, BRTDP, ValueIteration
from ..planners.base import BackupBudget
from .taxi import (AT, DESTINATION, IN_TAXI, LOCATION_CELLS, LOCATION_NAMES, MOVES, PASSENGER,
                   PASSENGER_NAME, PERPENDICULAR, PICKUP, PUTDOWN, RIDING, TAXI, TAXI_NAME, X, Y, TaxiDomain,
                   manhattan, move)

ROOT, GET, PUT, NAV = "root", "get", "put", "nav"
NOWHERE = "none"  # the L1 taxi's ``at`` between coloured locations
_NOWHERE = len(LOCATION_NAMES)


class _Interner:
    """Abstract states built once per key, so their hashes and equality are cheap."""

    def __init__(self, build: Callable[..., OOState]):
        self._build = build
        self._states: dict[tuple, OOState] = {}
        self.key: dict[OOState, tuple] = {}

    def __call__(self, *key) -> OOState:
        s = self._states.get(key)
        if s is None:
            s = self._states[key] = self._build(*key)
            self.key[s] = key
        return s


def _passenger(p: int, d: int) -> ObjectInstance:
    return ObjectInstance(PASSENGER_NAME, PASSENGER, {AT: IN_TAXI if p == RIDING else LOCATION_NAMES[p],
                                                       DESTINATION: LOCATION_NAMES[d]})


class RootDomain(Domain):
    """L2: ``get()`` brings a waiting passenger aboard, ``put()`` delivers a riding one."""

    def __init__(self):
        self.state = _Interner(lambda p, d: OOState((_passenger(p, d),)))
        self.get, self.put = Invocation(GET), Invocation(PUT)

    def actions(self, state: OOState) -> Sequence[Invocation]:
        p, d = self.state.key[state]
        if p == RIDING:
            return (self.put,)
        return () if p == d else (self.get,)

    def transitions(self, state: OOState, action: Invocation):
        p, d = self.state.key[state]
        return [(1.0, self.state(RIDING if action == self.get else d, d))]


class LocationsDomain(Domain):
    """L1: ``nav(l)`` takes the taxi to location ``l``; ``pickup`` and ``putdown`` act there.

    Only the actions that change the abstract state apply: ``pickup`` where
    the passenger waits, ``putdown`` at the destination (at any location
    under Gymnasium's rule).
    """

    def __init__(self, putdown_anywhere: bool = False):
        self.putdown_anywhere = putdown_anywhere
        self.state = _Interner(lambda t, p, d: OOState((
            ObjectInstance(TAXI_NAME, TAXI, {AT: NOWHERE if t == _NOWHERE else LOCATION_NAMES[t]}), _passenger(p, d))))
        self.navs = tuple(Invocation(NAV, (name,)) for name in LOCATION_NAMES)
        self._actions: dict[tuple, tuple] = {}

    def actions(self, state: OOState) -> Sequence[Hashable]:
        key = self.state.key[state]
        acts = self._actions.get(key)
        if acts is None:
            t, p, d = key
            acts = [nav for i, nav in enumerate(self.navs) if i != t]
            if p < RIDING and p != d and t == p:
                acts.append(PICKUP)
            if p == RIDING and t != _NOWHERE and (t == d or self.putdown_anywhere):
                acts.append(PUTDOWN)
            acts = self._actions[key] = tuple(acts)
        return acts

    def transitions(self, state: OOState, action: Hashable):
        t, p, d = self.state.key[state]
        if action == PICKUP:
            return [(1.0, self.state(t, RIDING, d))]
        if action == PUTDOWN:
            return [(1.0, self.state(t, t, d))]
        return [(1.0, self.state(LOCATION_NAMES.index(action.args[0]), p, d))]


class GridDomain(Domain):
    """L0: the taxi alone on the ground grid, with the ground walls and move noise."""

    def __init__(self, noise: float):
        self.noise = noise
        self.state = _Interner(lambda x, y: OOState((ObjectInstance(TAXI_NAME, TAXI, {X: x, Y: y}),)))
        self._outcomes: dict[tuple, list] = {}

    def actions(self, state: OOState) -> Sequence[str]:
        return MOVES

    def transitions(self, state: OOState, action: str):
        key = (self.state.key[state], action)
        out = self._outcomes.get(key)
        if out is None:
            (x, y), _ = key
            left, right = PERPENDICULAR[action]
            merged: dict[tuple, float] = {}
            for prob, direction in ((1.0 - self.noise, action), (self.noise / 2, left), (self.noise / 2, right)):
                if prob > 0.0:
                    cell = move(x, y, direction)
                    merged[cell] = merged.get(cell, 0.0) + prob
            out = self._outcomes[key] = [(q, self.state(*cell)) for cell, q in merged.items()]
        return out


class NavTask:
    """Reach one cell: -1 a step, 0 for the step that arrives (the :class:`Goal` scheme)."""

    def __init__(self, grid: GridDomain, name: str, cell: tuple[int, int]):
        self.grid, self.name, self.cell = grid, name, cell
        self.step_reward, self.goal_reward = -1.0, 0.0

    def is_goal(self, state: OOState) -> bool:
        return self.grid.state.key[state] == self.cell

    is_terminal = is_goal

    def reward(self, state: OOState, action: str, next_state: OOState) -> float:
        return 0.0 if self.grid.state.key[next_state] == self.cell else -1.0

    def value_bounds(self, gamma: float) -> tuple[float, float]:
        return (-1.0 / (1.0 - gamma) if gamma < 1.0 else -1e4), 0.0

    def steps(self, state: OOState) -> int:
        return manhattan(self.grid.state.key[state], self.cell)

    def __str__(self) -> str:
        return f"taxi at {self.name}"


def taxi_hierarchy(
    domain: TaxiDomain,
    nav_planner: str = "brtdp",
    gamma: float = 0.99,
    brtdp_epsilon: float = 0.5,
    seed: int = 0,
    grid: GridDomain | None = None,
) -> AMDPHierarchy:
    """The Taxi AMDP over ``domain``; ``nav_planner`` is ``"brtdp"`` or ``"astar"``.

    ``grid`` may share one L0 domain (and its transition cache) between
    hierarchies built for the same ground domain. ``brtdp_epsilon`` is the
    bound gap at which a ``nav`` stops planning: half a step's cost picks
    the same moves as 0.01 on fickle Taxi at about 60% of the backups
    (716 against 1190 an episode on average).
    """
    if nav_planner not in ("brtdp", "astar"):
        raise ValueError(f"nav_planner must be 'brtdp' or 'astar', got {nav_planner!r}")
    key = domain.key
    root_domain, locations = RootDomain(), LocationsDomain(domain.putdown_anywhere)
    grid = grid if grid is not None else GridDomain(domain.noise)
    if grid.noise != domain.noise:
        raise ValueError("the L0 grid's noise differs from the ground domain's")
    at_location = {cell: i for i, cell in enumerate(LOCATION_CELLS)}
    seeds = itertools.count(seed * 7919)

    def project_root(args, s):
        k = key(s)
        return root_domain.state(k[2], k[3])

    def project_locations(args, s):
        k = key(s)
        return locations.state(at_location.get((k[0], k[1]), _NOWHERE), k[2], k[3])

    def project_grid(args, s):
        k = key(s)
        return grid.state(k[0], k[1])

    def root_key(s):
        return root_domain.state.key[s]

    def l1_key(s):
        return locations.state.key[s]

    def exact(budget: BackupBudget):
        return ValueIteration(budget)

    def nav(budget: BackupBudget):
        if nav_planner == "astar":
            return AStar(budget)
        return BRTDP(budget, epsilon=brtdp_epsilon, seed=next(seeds))

    def delivered(s):
        p, d = root_key(s)
        return p == d

    root = AMDPNode(
        ROOT, 2, project=project_root, domain=root_domain,
        task=lambda args, s: PredicateTask(goal=delivered, description="passenger delivered"),
        planner=exact, gamma=gamma,
    )

    def get_task(args, s):
        return PredicateTask(goal=lambda t: l1_key(t)[1] == RIDING, description="passenger in the taxi")

    def put_task(args, s):
        def done(t):
            _, p, d = l1_key(t)
            return p == d

        def dropped_elsewhere(t):
            _, p, d = l1_key(t)
            return p != RIDING and p != d

        return PredicateTask(goal=done, failure=dropped_elsewhere, description="passenger delivered")

    get = AMDPNode(GET, 1, project=project_locations, domain=locations, task=get_task, planner=exact, gamma=gamma)
    put = AMDPNode(PUT, 1, project=project_locations, domain=locations, task=put_task, planner=exact, gamma=gamma)

    def nav_task(args, s):
        name = args[0]
        return NavTask(grid, name, LOCATION_CELLS[LOCATION_NAMES.index(name)])

    def nav_heuristic(args, task):
        return steps_heuristic(task.steps, gamma)

    navigate = AMDPNode(NAV, 0, project=project_grid, domain=grid, task=nav_task, planner=nav,
                        heuristic=nav_heuristic, gamma=gamma)
    return AMDPHierarchy({ROOT: root, GET: get, PUT: put, NAV: navigate}, Invocation(ROOT))
