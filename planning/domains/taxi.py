"""Fickle Taxi (Dietterich, "Hierarchical reinforcement learning with the MAXQ
value function decomposition", JAIR 2000, sections 3.1 and 7.1).

A taxi moves on Dietterich's 5x5 map, the map of Gymnasium's ``Taxi-v4``,
picks a passenger up at one of four coloured locations and puts them down at
their destination. Coordinates are Dietterich's: ``x`` grows east, ``y``
grows north, so Gymnasium's ``(row, col)`` is ``(4 - y, x)``; the locations
are R(0,4), G(4,4), Y(0,0) and B(3,0).

- *Noise*: a move goes in the intended direction with probability
  ``1 - noise`` and to each perpendicular side with ``noise / 2`` (0.2 in
  the paper); a move into a wall or the border leaves the taxi where it is.
- *Fickleness*: after a pickup, on the taxi's first move away (the first
  step that changes its cell) the passenger changes destination with
  probability ``fickle`` (0.3 in the paper), uniformly to one of the other
  locations. The passenger's ``just_picked_up`` flag records that the move
  is still to come, so the model stays Markov.
- *Putdown*: in Dietterich's domain only a putdown at the destination is
  legal; ``putdown_anywhere=True`` gives Gymnasium's rule, under which a
  putdown at any other coloured location leaves the passenger there.

Rewards (:class:`TaxiTask`): -1 a step, +20 for the putdown that delivers
(terminal), -10 for a pickup or putdown that does nothing. These are also
Gymnasium's numbers, so Gymnasium's Taxi is ``TaxiDomain(0, 0,
putdown_anywhere=True)`` with the default task.

States are :class:`OOState` objects (a taxi, a passenger, four locations),
interned: each of the few hundred distinct states is built once, so planners
and learners hash and compare them by identity, and the transition lists are
computed once per state and action.

Everything named in this domain (classes, attributes, actions,
propositional functions) is defined here once. Its AMDP hierarchy is in
:mod:`.taxi_amdp`, its MAXQ graph in :mod:`.taxi_maxq`, its picture in
:mod:`.taxi_drawing`, and :mod:`.taxi_scenario` wires them into ``--domain taxi``.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from ..mdp import Domain, steps_heuristic
from ..oomdp import ObjectInstance, OOState, PropositionalFunction

# Object classes and attributes.
TAXI, PASSENGER, LOCATION = "taxi", "passenger", "location"
X, Y, COLOUR = "x", "y", "colour"
AT, DESTINATION, JUST_PICKED_UP = "at", "destination", "just_picked_up"
IN_TAXI = "taxi"  # the passenger's ``at`` while riding
TAXI_NAME, PASSENGER_NAME = "taxi", "passenger"

# Primitive actions.
NORTH, SOUTH, EAST, WEST, PICKUP, PUTDOWN = "north", "south", "east", "west", "pickup", "putdown"
MOVES = (NORTH, SOUTH, EAST, WEST)
ACTIONS = (NORTH, SOUTH, EAST, WEST, PICKUP, PUTDOWN)
OFFSETS = {NORTH: (0, 1), SOUTH: (0, -1), EAST: (1, 0), WEST: (-1, 0)}
PERPENDICULAR = {NORTH: (WEST, EAST), SOUTH: (EAST, WEST), EAST: (NORTH, SOUTH), WEST: (SOUTH, NORTH)}

# The map of Dietterich (2000), figure 1, exactly as Gymnasium's Taxi-v4 writes it:
# a ``|`` between two cells of a row is a wall, ``:`` is open.
MAP = (
    "+---------+",
    "|R: | : :G|",
    "| : | : : |",
    "| : : : : |",
    "| | : | : |",
    "|Y| : |B: |",
    "+---------+",
)
WIDTH = HEIGHT = 5

# name, colour, x, y; the order is Gymnasium's location index.
LOCATIONS = (("R", "red", 0, 4), ("G", "green", 4, 4), ("Y", "yellow", 0, 0), ("B", "blue", 3, 0))
LOCATION_NAMES = tuple(name for name, _, _, _ in LOCATIONS)
LOCATION_CELLS = tuple((x, y) for _, _, x, y in LOCATIONS)
#: The passenger index of :meth:`TaxiDomain.key` meaning "in the taxi" (the others index :data:`LOCATIONS`).
RIDING = len(LOCATIONS)


def open_east(x: int, y: int) -> bool:
    """Whether the taxi may move east from cell (x, y) (Gymnasium's ``desc[1+row, 2*col+2] == ':'``)."""
    return x + 1 < WIDTH and MAP[1 + (HEIGHT - 1 - y)][2 * x + 2] == ":"


def move(x: int, y: int, direction: str) -> tuple[int, int]:
    """The cell a move from (x, y) reaches without noise: blocked moves stay put."""
    if direction == NORTH:
        return (x, y + 1) if y + 1 < HEIGHT else (x, y)
    if direction == SOUTH:
        return (x, y - 1) if y > 0 else (x, y)
    if direction == EAST:
        return (x + 1, y) if open_east(x, y) else (x, y)
    return (x - 1, y) if x > 0 and open_east(x - 1, y) else (x, y)


def manhattan(a: tuple[int, int], b: tuple[int, int]) -> int:
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


def _taxi_at(state: OOState, taxi: ObjectInstance, location: ObjectInstance) -> bool:
    return taxi[X] == location[X] and taxi[Y] == location[Y]


TAXI_AT = PropositionalFunction("taxiAt", (TAXI, LOCATION), _taxi_at)
PASSENGER_AT = PropositionalFunction("passengerAt", (PASSENGER, LOCATION), lambda s, p, l: p[AT] == l.name)
PASSENGER_IN_TAXI = PropositionalFunction("passengerInTaxi", (PASSENGER,), lambda s, p: p[AT] == IN_TAXI)
PASSENGER_DELIVERED = PropositionalFunction("passengerDelivered", (PASSENGER,), lambda s, p: p[AT] == p[DESTINATION])
PROPOSITIONAL_FUNCTIONS = (TAXI_AT, PASSENGER_AT, PASSENGER_IN_TAXI, PASSENGER_DELIVERED)

Key = tuple  # (x, y, passenger index 0-4, destination index 0-3, just_picked_up)


class TaxiDomain(Domain):
    """Fickle Taxi dynamics over interned OO-MDP states.

    ``key(state)`` gives the compact tuple ``(x, y, passenger, destination,
    just_picked_up)`` (passenger and destination as location indices, 4 for
    "in the taxi"); ``state(*key)`` the interned state for it. The flag is
    only ever set when ``fickle > 0``.
    """

    propositional_functions = PROPOSITIONAL_FUNCTIONS

    def __init__(self, noise: float = 0.2, fickle: float = 0.3, putdown_anywhere: bool = False):
        if not 0.0 <= noise <= 1.0 or not 0.0 <= fickle <= 1.0:
            raise ValueError(f"noise and fickle must be probabilities, got {noise} and {fickle}")
        self.noise = noise
        self.fickle = fickle
        self.putdown_anywhere = putdown_anywhere
        self._locations = tuple(ObjectInstance(n, LOCATION, {COLOUR: c, X: x, Y: y}) for n, c, x, y in LOCATIONS)
        self._location_index = {cell: i for i, cell in enumerate(LOCATION_CELLS)}
        self._states: dict[Key, OOState] = {}
        self._keys: dict[OOState, Key] = {}
        self._outcomes: dict[tuple[Key, str], list[tuple[float, OOState]]] = {}
        self._samplers: dict[tuple[Key, str], tuple[tuple[float, ...], tuple[OOState, ...]]] = {}

    # --- states -----------------------------------------------------------------------------------------------

    def state(self, x: int, y: int, passenger: int, destination: int, just_picked_up: bool = False) -> OOState:
        """The interned state for a key (see the class docstring)."""
        key = (x, y, passenger, destination, bool(just_picked_up))
        s = self._states.get(key)
        if s is None:
            if not (0 <= x < WIDTH and 0 <= y < HEIGHT and 0 <= passenger <= RIDING and 0 <= destination < RIDING):
                raise ValueError(f"no Taxi state has key {key!r}")
            if just_picked_up and passenger != RIDING:
                raise ValueError("only a passenger in the taxi can have just been picked up")
            where = IN_TAXI if passenger == RIDING else LOCATION_NAMES[passenger]
            s = OOState((
                ObjectInstance(TAXI_NAME, TAXI, {X: x, Y: y}),
                ObjectInstance(PASSENGER_NAME, PASSENGER, {AT: where, DESTINATION: LOCATION_NAMES[destination],
                                                            JUST_PICKED_UP: bool(just_picked_up)}),
                *self._locations,
            ))
            self._states[key] = s
            self._keys[s] = key
        return s

    def make_state(self, taxi: tuple[int, int], passenger: str, destination: str, just_picked_up: bool = False) -> OOState:
        """A state by names: ``passenger`` is a location name or :data:`IN_TAXI`."""
        p = RIDING if passenger == IN_TAXI else LOCATION_NAMES.index(passenger)
        return self.state(taxi[0], taxi[1], p, LOCATION_NAMES.index(destination), just_picked_up)

    def key(self, state: OOState) -> Key:
        """The compact key of a state (states built elsewhere are read and interned)."""
        key = self._keys.get(state)
        if key is None:
            taxi, passenger = state.object(TAXI_NAME), state.object(PASSENGER_NAME)
            where = passenger[AT]
            p = RIDING if where == IN_TAXI else LOCATION_NAMES.index(where)
            key = (taxi[X], taxi[Y], p, LOCATION_NAMES.index(passenger[DESTINATION]), bool(passenger.get(JUST_PICKED_UP, False)))
            self._keys[self.state(*key)] = key
        return key

    def location_at(self, x: int, y: int) -> int | None:
        """The index of the coloured location at (x, y), if any."""
        return self._location_index.get((x, y))

    # --- dynamics -----------------------------------------------------------------------------------------------

    def actions(self, state: OOState) -> Sequence[str]:
        return ACTIONS

    def transitions(self, state: OOState, action: str) -> list[tuple[float, OOState]]:
        key = self.key(state)
        out = self._outcomes.get((key, action))
        if out is None:
            out = [(p, self.state(*k)) for p, k in self._key_outcomes(key, action)]
            self._outcomes[(key, action)] = out
        return out

    def sample(self, state: OOState, action: str, rng: np.random.Generator) -> OOState:
        key = self.key(state)
        sampler = self._samplers.get((key, action))
        if sampler is None:
            outs = self.transitions(state, action)
            sampler = (tuple(np.cumsum([p for p, _ in outs]).tolist()), tuple(s for _, s in outs))
            self._samplers[(key, action)] = sampler
        cumulative, states = sampler
        if len(states) == 1:
            return states[0]
        u = rng.random()
        for c, s in zip(cumulative, states):
            if u < c:
                return s
        return states[-1]

    def _key_outcomes(self, key: Key, action: str) -> list[tuple[float, Key]]:
        x, y, p, d, flag = key
        if action == PICKUP:
            if p < RIDING and LOCATION_CELLS[p] == (x, y):
                return [(1.0, (x, y, RIDING, d, self.fickle > 0.0))]
            return [(1.0, key)]
        if action == PUTDOWN:
            here = self._location_index.get((x, y))
            if p == RIDING and here is not None and (here == d or self.putdown_anywhere):
                return [(1.0, (x, y, here, d, False))]
            return [(1.0, key)]
        if action not in OFFSETS:
            raise ValueError(f"Taxi has no action {action!r}; it has {', '.join(ACTIONS)}")
        left, right = PERPENDICULAR[action]
        merged: dict[Key, float] = {}
        for prob, direction in ((1.0 - self.noise, action), (self.noise / 2, left), (self.noise / 2, right)):
            if prob <= 0.0:
                continue
            nx, ny = move(x, y, direction)
            if flag and (nx, ny) != (x, y):
                others = [i for i in range(RIDING) if i != d]
                outcomes = [(prob * (1.0 - self.fickle), (nx, ny, p, d, False))]
                outcomes += [(prob * self.fickle / len(others), (nx, ny, p, i, False)) for i in others]
            else:
                outcomes = [(prob, (nx, ny, p, d, flag))]
            for q, k in outcomes:
                if q > 0.0:
                    merged[k] = merged.get(k, 0.0) + q
        return [(q, k) for k, q in merged.items()]

    # --- counts and heuristics ----------------------------------------------------------------------------------

    @property
    def state_count(self) -> int:
        """Distinct states, computed: 25 cells x (4 x 4 passenger-at-location states + 4 riding, twice with fickleness)."""
        riding = len(LOCATIONS) * (2 if self.fickle > 0.0 else 1)
        return WIDTH * HEIGHT * (len(LOCATIONS) * len(LOCATIONS) + riding)

    def steps_lower_bound(self, state: OOState) -> int:
        """A lower bound on the primitive steps to deliver the passenger (walls and noise ignored).

        With fickleness, the destination may still change to the closest
        other location, or back to the pickup location (two moves away at
        least), so the bound takes the best case.
        """
        x, y, p, d, flag = self.key(state)
        if p == d:
            return 0
        if p == RIDING:
            return self._ride_bound((x, y), d, flag) + 1
        source = LOCATION_CELLS[p]
        return manhattan((x, y), source) + 1 + self._ride_bound(source, d, self.fickle > 0.0) + 1

    def _ride_bound(self, cell: tuple[int, int], d: int, may_change: bool) -> int:
        """Fewest moves from ``cell`` to the destination, or to any location it may change to."""
        if not may_change:
            return manhattan(cell, LOCATION_CELLS[d])
        return min(manhattan(cell, c) if c != cell else 2 for c in LOCATION_CELLS)

    def all_states(self) -> list[OOState]:
        """Every state of the domain (for tests and the Gymnasium comparison)."""
        states = []
        for x in range(WIDTH):
            for y in range(HEIGHT):
                for d in range(RIDING):
                    for p in range(RIDING + 1):
                        states.append(self.state(x, y, p, d))
                        if p == RIDING and self.fickle > 0.0:
                            states.append(self.state(x, y, p, d, True))
        return states


class TaxiTask:
    """Dietterich's rewards over a :class:`TaxiDomain`: -1 a step, ``goal_reward`` for
    the delivering putdown (terminal), ``illegal_reward`` for a pickup or
    putdown that changes nothing."""

    def __init__(self, domain: TaxiDomain, step_reward: float = -1.0, goal_reward: float = 20.0,
                 illegal_reward: float = -10.0):
        self.domain = domain
        self.step_reward = step_reward
        self.goal_reward = goal_reward
        self.illegal_reward = illegal_reward

    def is_goal(self, state: OOState) -> bool:
        key = self.domain.key(state)
        return key[2] == key[3]

    is_terminal = is_goal

    def reward(self, state: OOState, action: str, next_state: OOState) -> float:
        if action == PICKUP or action == PUTDOWN:
            before, after = self.domain.key(state), self.domain.key(next_state)
            if before == after:
                return self.illegal_reward
            if after[2] == after[3]:
                return self.goal_reward
        return self.step_reward

    def value_bounds(self, gamma: float) -> tuple[float, float]:
        horizon = 1.0 / (1.0 - gamma) if gamma < 1.0 else 1e4
        worst = min(self.step_reward, self.illegal_reward, 0.0)
        return worst * horizon + min(0.0, self.goal_reward), max(self.goal_reward, 0.0)

    def heuristic(self, gamma: float) -> Callable[[OOState], float]:
        """An optimistic value bound from :meth:`TaxiDomain.steps_lower_bound`."""
        return steps_heuristic(self.domain.steps_lower_bound, gamma, self.step_reward, self.goal_reward)

    def __str__(self) -> str:
        return "deliver the passenger"


def random_start(domain: TaxiDomain, rng: np.random.Generator) -> OOState:
    """Gymnasium's start distribution: taxi anywhere, passenger at a location, another location as destination."""
    cell = int(rng.integers(WIDTH * HEIGHT))
    p = int(rng.integers(len(LOCATIONS)))
    d = int(rng.integers(len(LOCATIONS) - 1))
    d = d + 1 if d >= p else d
    return domain.state(cell % WIDTH, cell // WIDTH, p, d)


def describe(domain: TaxiDomain, state: OOState) -> str:
    """One line for a state: the taxi's cell, where the passenger is, and their destination."""
    x, y, p, d, flag = domain.key(state)
    where = "in the taxi" + (" (just picked up)" if flag else "") if p == RIDING else f"at {LOCATION_NAMES[p]}"
    return f"taxi at ({x}, {y}), passenger {where}, destination {LOCATION_NAMES[d]}"
