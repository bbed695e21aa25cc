"""Cleanup World: rooms, doorways, pushable objects and an agent with a heading.

After MacGlashan et al., "Grounding English commands to reward functions"
(RSS 2015) and Gopalan et al. (ICAPS 2017), dissertation 3.3: a grid of
rectangular rooms whose walls are their boundary cells (extents are
walls-inclusive), joined by one-cell doorways in shared walls that may be
locked. The agent moves north, south, east or west, turning to face its
move; moving into an object pushes it one cell when the cell beyond is free, and
``pull`` steps back from the object the agent faces, dragging it along
(BURLAP's Cleanup World has the same pull, so an object pushed against a
wall can be recovered). Moves are stochastic: with probability
``move_noise`` the agent slips to one of the two perpendicular directions
instead; pulling is deterministic.

Everything named in this domain (classes, attributes, actions,
propositional functions) is defined here once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

from ..mdp import Domain
from ..oomdp import ObjectInstance, OOState, PropositionalFunction

# Object classes and attributes.
AGENT, BLOCK, ROOM, DOOR = "agent", "block", "room", "door"
X, Y, DIRECTION, SHAPE, COLOUR, LOCKED = "x", "y", "direction", "shape", "colour", "locked"
LEFT, BOTTOM, RIGHT, TOP = "left", "bottom", "right", "top"

# Primitive actions and headings.
NORTH, SOUTH, EAST, WEST, PULL = "north", "south", "east", "west", "pull"
HEADINGS = (NORTH, SOUTH, EAST, WEST)
ACTIONS = (*HEADINGS, PULL)
OFFSETS = {NORTH: (0, 1), SOUTH: (0, -1), EAST: (1, 0), WEST: (-1, 0)}
PERPENDICULAR = {NORTH: (EAST, WEST), SOUTH: (EAST, WEST), EAST: (NORTH, SOUTH), WEST: (NORTH, SOUTH)}

COLOURS = ("red", "green", "blue", "yellow", "orange", "purple", "grey", "white")


class ConfigurationError(ValueError):
    """A Cleanup configuration that cannot be built; the message names the element."""


@dataclass(frozen=True)
class RoomSpec:
    """A room: its colour and walls-inclusive extents."""

    name: str
    colour: str
    left: int
    bottom: int
    right: int
    top: int

    def interior(self) -> list[tuple[int, int]]:
        return [(x, y) for x in range(self.left + 1, self.right) for y in range(self.bottom + 1, self.top)]

    def on_wall(self, x: int, y: int) -> bool:
        inside = self.left <= x <= self.right and self.bottom <= y <= self.top
        return inside and (x in (self.left, self.right) or y in (self.bottom, self.top))


@dataclass(frozen=True)
class DoorSpec:
    """A one-cell doorway in a wall between two rooms."""

    name: str
    x: int
    y: int
    locked: bool = False


@dataclass(frozen=True)
class ObjectSpec:
    """A pushable object (block, chair, basket, ...)."""

    name: str
    x: int
    y: int
    shape: str = "block"
    colour: str = "red"


@dataclass(frozen=True)
class AgentSpec:
    x: int
    y: int
    direction: str = SOUTH
    name: str = "agent0"


@dataclass(frozen=True)
class CleanupConfig:
    """A whole Cleanup World as data: rooms, doors, objects, the agent, the noise."""

    rooms: tuple[RoomSpec, ...]
    doors: tuple[DoorSpec, ...]
    objects: tuple[ObjectSpec, ...]
    agent: AgentSpec
    move_noise: float = 0.1

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "CleanupConfig":
        """Build from plain data (a parsed YAML or TOML scenario file)."""

        def build(kind, items, section):
            out = []
            for i, item in enumerate(items):
                try:
                    out.append(kind(**item))
                except TypeError as err:
                    raise ConfigurationError(f"{section}[{i}] ({item!r}): {err}") from None
            return tuple(out)

        try:
            return cls(
                rooms=build(RoomSpec, data["rooms"], "rooms"),
                doors=build(DoorSpec, data.get("doors", ()), "doors"),
                objects=build(ObjectSpec, data.get("objects", ()), "objects"),
                agent=build(AgentSpec, [data["agent"]], "agent")[0],
                move_noise=float(data.get("move_noise", 0.1)),
            )
        except KeyError as err:
            raise ConfigurationError(f"a Cleanup configuration needs {err.args[0]!r}") from None


@dataclass
class CleanupLayout:
    """The validated geometry of a configuration: free cells and their regions.

    A region is a room (its interior) or a doorway. Validation refuses
    overlapping rooms, doors that are not in a wall between two rooms, and
    objects or agents outside every room, naming the offending element.
    """

    config: CleanupConfig
    region_at: dict[tuple[int, int], str] = field(init=False)
    door_at: dict[tuple[int, int], str] = field(init=False)
    adjacent: dict[str, tuple[str, ...]] = field(init=False)
    region_cells: dict[str, list[tuple[int, int]]] = field(init=False)

    def __post_init__(self) -> None:
        cfg = self.config
        if not 0.0 <= cfg.move_noise < 1.0:
            raise ConfigurationError(f"move_noise must be in [0, 1), got {cfg.move_noise}")
        names = [r.name for r in cfg.rooms] + [d.name for d in cfg.doors] + [o.name for o in cfg.objects] + [cfg.agent.name]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ConfigurationError(f"names used twice: {', '.join(duplicates)}")
        if not cfg.rooms:
            raise ConfigurationError("a Cleanup World needs at least one room")
        self.region_at, self.region_cells = {}, {}
        for room in cfg.rooms:
            if room.right - room.left < 2 or room.top - room.bottom < 2:
                raise ConfigurationError(f"room {room.name!r} has no interior: extents {room.left}..{room.right} x {room.bottom}..{room.top}")
            if room.colour not in COLOURS:
                raise ConfigurationError(f"room {room.name!r} has unknown colour {room.colour!r}; known: {', '.join(COLOURS)}")
            for cell in room.interior():
                if cell in self.region_at:
                    raise ConfigurationError(f"rooms {self.region_at[cell]!r} and {room.name!r} overlap at {cell}")
                self.region_at[cell] = room.name
            self.region_cells[room.name] = room.interior()
        self.door_at = {}
        neighbours: dict[str, set[str]] = {r.name: set() for r in cfg.rooms}
        for door in cfg.doors:
            joined = self._rooms_joined(door)
            if joined is None:
                raise ConfigurationError(f"door {door.name!r} at ({door.x}, {door.y}) is not in a wall between two rooms")
            if (door.x, door.y) in self.door_at:
                raise ConfigurationError(f"doors {self.door_at[(door.x, door.y)]!r} and {door.name!r} share cell ({door.x}, {door.y})")
            self.door_at[(door.x, door.y)] = door.name
            self.region_at[(door.x, door.y)] = door.name
            self.region_cells[door.name] = [(door.x, door.y)]
            neighbours[door.name] = set(joined)
            for room in joined:
                neighbours[room].add(door.name)
        self.adjacent = {k: tuple(sorted(v)) for k, v in neighbours.items()}
        occupied: dict[tuple[int, int], str] = {}
        for thing in (cfg.agent, *cfg.objects):
            cell = (thing.x, thing.y)
            if cell not in self.region_at:
                raise ConfigurationError(f"{'agent' if thing is cfg.agent else 'object'} {thing.name!r} at {cell} is outside every room")
            if cell in self.door_at and self.door(self.door_at[cell]).locked:
                raise ConfigurationError(f"{thing.name!r} at {cell} stands in locked door {self.door_at[cell]!r}")
            if cell in occupied:
                raise ConfigurationError(f"{occupied[cell]!r} and {thing.name!r} both stand at {cell}")
            occupied[cell] = thing.name
        if cfg.agent.direction not in HEADINGS:
            raise ConfigurationError(f"agent direction {cfg.agent.direction!r} is not one of {', '.join(HEADINGS)}")

    def _rooms_joined(self, door: DoorSpec) -> tuple[str, str] | None:
        if not any(r.on_wall(door.x, door.y) for r in self.config.rooms):
            return None
        for (dx, dy) in ((1, 0), (0, 1)):
            a = self.region_at.get((door.x - dx, door.y - dy))
            b = self.region_at.get((door.x + dx, door.y + dy))
            if a and b and a != b and a in self.rooms and b in self.rooms:
                return (a, b)
        return None

    @property
    def rooms(self) -> dict[str, RoomSpec]:
        return {r.name: r for r in self.config.rooms}

    def door(self, name: str) -> DoorSpec:
        return next(d for d in self.config.doors if d.name == name)

    @property
    def free_cells(self) -> int:
        """Cells an agent or object can occupy: room interiors and unlocked doorways."""
        locked = sum(1 for d in self.config.doors if d.locked)
        return len(self.region_at) - locked

    def state_count(self) -> int:
        """Agent cell x heading x distinct cells for every object (computed, not enumerated)."""
        n, k = self.free_cells, len(self.config.objects)
        return len(HEADINGS) * n * math.perm(n - 1, k)

    def manhattan_to_region(self, region: str) -> dict[tuple[int, int], int]:
        """For every free cell, the Manhattan distance to the nearest cell of ``region``."""
        targets = self.region_cells[region]
        return {c: min(abs(c[0] - t[0]) + abs(c[1] - t[1]) for t in targets) for c in self.region_at}

    def initial_state(self) -> OOState:
        cfg = self.config
        agent = ObjectInstance(cfg.agent.name, AGENT, {X: cfg.agent.x, Y: cfg.agent.y, DIRECTION: cfg.agent.direction})
        objects = [ObjectInstance(o.name, BLOCK, {X: o.x, Y: o.y, SHAPE: o.shape, COLOUR: o.colour}) for o in cfg.objects]
        rooms = [ObjectInstance(r.name, ROOM, {COLOUR: r.colour, LEFT: r.left, BOTTOM: r.bottom, RIGHT: r.right, TOP: r.top})
                 for r in cfg.rooms]
        doors = [ObjectInstance(d.name, DOOR, {X: d.x, Y: d.y, LOCKED: d.locked}) for d in cfg.doors]
        return OOState([agent, *objects, *rooms, *doors])


def region_of(layout: CleanupLayout, obj: ObjectInstance) -> str | None:
    """The room or doorway an agent or object stands in."""
    return layout.region_at.get((obj[X], obj[Y]))


class CleanupDomain(Domain):
    """The stochastic grid dynamics of a Cleanup World layout."""

    def __init__(self, layout: CleanupLayout):
        self.layout = layout
        self.noise = layout.config.move_noise
        self.agent_name = layout.config.agent.name

    def actions(self, state: OOState) -> Sequence[str]:
        return ACTIONS

    def _passable(self, state: OOState, cell: tuple[int, int]) -> bool:
        if cell not in self.layout.region_at:
            return False
        door = self.layout.door_at.get(cell)
        return door is None or not state.object(door)[LOCKED]

    def move(self, state: OOState, direction: str) -> OOState:
        """The deterministic result of moving (and pushing) in ``direction``."""
        agent = state.object(self.agent_name)
        dx, dy = OFFSETS[direction]
        ax, ay = agent[X], agent[Y]
        target = (ax + dx, ay + dy)
        if not self._passable(state, target):
            return state if agent[DIRECTION] == direction else state.replace(agent.with_values(direction=direction))
        blocks = {(b[X], b[Y]): b for b in state.objects_of_class(BLOCK)}
        pushed = blocks.get(target)
        if pushed is None:
            return state.replace(agent.with_values(x=target[0], y=target[1], direction=direction))
        beyond = (target[0] + dx, target[1] + dy)
        if not self._passable(state, beyond) or beyond in blocks:
            return state if agent[DIRECTION] == direction else state.replace(agent.with_values(direction=direction))
        return state.replace(agent.with_values(x=target[0], y=target[1], direction=direction),
                             pushed.with_values(x=beyond[0], y=beyond[1]))

    def pull(self, state: OOState) -> OOState:
        """Step back from the object the agent faces, dragging it into the agent's cell."""
        agent = state.object(self.agent_name)
        dx, dy = OFFSETS[agent[DIRECTION]]
        ax, ay = agent[X], agent[Y]
        front, back = (ax + dx, ay + dy), (ax - dx, ay - dy)
        blocks = {(b[X], b[Y]): b for b in state.objects_of_class(BLOCK)}
        pulled = blocks.get(front)
        if pulled is None or back in blocks or not self._passable(state, back):
            return state
        return state.replace(agent.with_values(x=back[0], y=back[1]), pulled.with_values(x=ax, y=ay))

    def transitions(self, state: OOState, action: str) -> list[tuple[float, OOState]]:
        if action == PULL:
            return [(1.0, self.pull(state))]
        if self.noise == 0.0:
            return [(1.0, self.move(state, action))]
        outcomes: dict[OOState, float] = {}
        slip = self.noise / 2.0
        for direction, p in ((action, 1.0 - self.noise), (PERPENDICULAR[action][0], slip), (PERPENDICULAR[action][1], slip)):
            nxt = self.move(state, direction)
            outcomes[nxt] = outcomes.get(nxt, 0.0) + p
        return [(p, s) for s, p in outcomes.items()]


def _in_room(state: OOState, thing: ObjectInstance, room: ObjectInstance) -> bool:
    return room[LEFT] < thing[X] < room[RIGHT] and room[BOTTOM] < thing[Y] < room[TOP]


def _in_door(state: OOState, thing: ObjectInstance, door: ObjectInstance) -> bool:
    return thing[X] == door[X] and thing[Y] == door[Y]


AGENT_IN_ROOM = PropositionalFunction("agentInRoom", (AGENT, ROOM), _in_room)
BLOCK_IN_ROOM = PropositionalFunction("blockInRoom", (BLOCK, ROOM), _in_room)
AGENT_IN_DOOR = PropositionalFunction("agentInDoor", (AGENT, DOOR), _in_door)
BLOCK_IN_DOOR = PropositionalFunction("blockInDoor", (BLOCK, DOOR), _in_door)
PROPOSITIONAL_FUNCTIONS = {pf.name: pf for pf in (AGENT_IN_ROOM, BLOCK_IN_ROOM, AGENT_IN_DOOR, BLOCK_IN_DOOR)}
