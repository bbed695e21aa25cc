"""Route commands in the RSS 2017 Cleanup World: a path simulated on its map, told as steps and turns.

A third of the real RSS 2017 commands give only a route ("go down three
steps, left four, then up two"), naming no room: their formula is wherever
the route ends. These commands are generated in the world the crowd
watched (``cleanup-rss2017`` of :mod:`...planning.domains.cleanup_scenarios`:
the wide red room below, green top-left, blue top-right, doors at (6, 4) and
(2, 4), the chair at (3, 2), the robot at (6, 6) facing south). For a
formula, a seeded breadth-first search over (robot, chair) cells finds a
plan that makes it true (walking into the chair pushes it, as in Cleanup
World), now and then by way of a random cell; the plan's moves are grouped
into legs and each leg told in the crowd's ways: counted ("go down three
steps", "three spaces south"), one move at a time ("go left go left"),
to a wall ("until you hit the wall"), or as turns from the robot's heading
("turn right, go forward four"), in screen words or compass words at the
measured share. With ``named``, legs that enter a room or push the chair
name them ("push the chair up into the purple room").

Two slips of the crowd are imitated at assumed rates (not measurable from
the words alone): a count off by one (:data:`MISCOUNT`) and left and right
told from the robot's side when it faces south (:data:`MIRRORED`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from ...planning.domains.cleanup import CleanupLayout
from ...planning.domains.cleanup_scenarios import TASKS
from .phrasing import Phrasing

MISCOUNT, MIRRORED = 0.1, 0.1
_CONFIG = TASKS["cleanup-rss2017"].config
WORLD = CleanupLayout(_CONFIG)
ROOM_COLOUR = {cell: WORLD.rooms[region].colour for cell, region in WORLD.region_at.items() if region in WORLD.rooms}
START = ((_CONFIG.agent.x, _CONFIG.agent.y), (_CONFIG.objects[0].x, _CONFIG.objects[0].y))
MOVES = {"N": (0, 1), "S": (0, -1), "E": (1, 0), "W": (-1, 0)}
SCREEN = {"N": "up", "S": "down", "E": "right", "W": "left"}
COMPASS = {"N": "north", "S": "south", "E": "east", "W": "west"}
_MIRROR = {"E": "W", "W": "E", "N": "N", "S": "S"}
_TURN = {("S", "W"): "right", ("S", "E"): "left", ("N", "E"): "right", ("N", "W"): "left", ("E", "S"): "right",
         ("E", "N"): "left", ("W", "N"): "right", ("W", "S"): "left"}
NUMBERS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
UNITS = (("steps", 5), ("spaces", 3), ("times", 3), ("squares", 1), ("paces", 0.5), ("units", 0.3), ("", 3))

State = tuple[tuple[int, int], tuple[int, int]]


def _step(state: State, move: str, push: bool) -> State | None:
    (ax, ay), chair = state
    dx, dy = MOVES[move]
    target = (ax + dx, ay + dy)
    if target not in WORLD.region_at:
        return None
    if target != chair:
        return target, chair
    beyond = (chair[0] + dx, chair[1] + dy)
    return (target, beyond) if push and beyond in WORLD.region_at else None


def plan(say: Phrasing, state: State, done, push: bool) -> list[str] | None:
    """A shortest list of moves from ``state`` to one where ``done(state)``, ties broken by the seeded rng."""
    previous: dict[State, tuple[State, str] | None] = {state: None}
    queue = deque([state])
    while queue:
        current = queue.popleft()
        if done(current):
            moves = []
            while previous[current] is not None:
                current, move = previous[current][0], previous[current][1]
                moves.append(move)
            return moves[::-1]
        for move in say.rng.permutation(list(MOVES)):
            nxt = _step(current, str(move), push)
            if nxt is not None and nxt not in previous:
                previous[nxt] = (current, str(move))
                queue.append(nxt)
    return None


def run(state: State, moves: list[str]) -> list[State]:
    """Every state the moves pass through, ``state`` first."""
    states = [state]
    for move in moves:
        states.append(_step(states[-1], move, True))
    return states


def route_for(say: Phrasing, chair_room: str | None, robot_room: str | None) -> list[str] | None:
    """Moves from the start that bring the chair to ``chair_room`` (if given) and then the robot to ``robot_room``
    (if given), the chair left where it is otherwise; sometimes by way of a random cell first. None: no plan."""
    moves: list[str] = []
    if say.chance(0.15):
        detour = say.pick([c for c in WORLD.region_at if c != START[1]])
        moves += plan(say, START, lambda s: s[0] == detour, push=False) or []
    if chair_room is not None:
        leg = plan(say, run(START, moves)[-1], lambda s: ROOM_COLOUR.get(s[1]) == chair_room, push=True)
        if leg is None:
            return None
        moves += leg
    if robot_room is not None:
        state = run(START, moves)[-1]
        if say.chance(0.5):  # just inside the room, or somewhere in it
            done = lambda s: ROOM_COLOUR.get(s[0]) == robot_room  # noqa: E731
        else:
            target = say.pick([c for c, colour in ROOM_COLOUR.items() if colour == robot_room and c != state[1]])
            done = lambda s: s[0] == target  # noqa: E731
        leg = plan(say, state, done, push=False)
        if leg is None:
            return None
        moves += leg
    return moves


@dataclass(frozen=True)
class Leg:
    move: str
    count: int
    pushing: bool
    entered: str | None   # the colour of the room the leg ends in, when it is not the one it started in
    at_wall: bool


def legs_of(moves: list[str], states: list[State]) -> list[Leg]:
    legs, i = [], 0
    while i < len(moves):
        j = i
        while j < len(moves) and moves[j] == moves[i]:
            j += 1
        start, end = states[i], states[j]
        entered = ROOM_COLOUR.get(end[0]) if ROOM_COLOUR.get(end[0]) != ROOM_COLOUR.get(start[0]) else None
        legs.append(Leg(moves[i], j - i, start[1] != end[1], entered, _step(end, moves[i], False) is None))
        i = j
    return legs


def _count(say: Phrasing, n: int) -> str:
    """``n`` moves as the crowd counts them: "three steps", "one space", "once", "four", or not at all (at the
    measured share of direction words told without a count)."""
    if not say.chance(say.rates.counted_directions):
        return say.weighted((("", 4), ("a bit", 0.3), ("a little", 0.3), ("some more", 0.2)))
    if say.chance(MISCOUNT):
        n = max(1, n + say.pick((-1, 1)))
    unit = say.weighted(UNITS)
    if n == 1:
        return say.pick(("once", "one time")) if unit == "times" else f"one {unit[:-1]}".strip()
    if n == 2 and unit == "times" and say.chance(0.5):
        return "twice"
    return f"{NUMBERS[min(n, 10)]} {unit}".strip()


def summarised(say: Phrasing, legs: list[Leg], style: str) -> list[Leg]:
    """The legs a person tells: the shortest inner ones left out until the direction words said (one per leg, one
    per move when moves are told one at a time) fit a budget drawn around the measured mean per route command."""
    budget = 1 + int(say.rng.poisson(max(say.rates.directions_per_route - 1, 0)))
    told = list(legs)
    def said(leg: Leg) -> int:
        return leg.count if style == "units" and leg.count <= 5 else 1
    while len(told) > 2 and sum(map(said, told)) > budget:
        told.remove(min(told[1:-1], key=lambda leg: (leg.count, leg.pushing)))
    return told


def tell(say: Phrasing, legs: list[Leg], named: bool) -> str:
    """The legs as one command in a seeded style (see the module docstring)."""
    words = SCREEN if say.chance(say.rates.screen_directions) else COMPASS
    mirrored = say.chance(MIRRORED)
    style = say.weighted((("counted", 6), ("units", 1.5), ("bare", 2), ("turns", 30 * say.rates.turns)))
    heading, clauses = "S", []
    for leg in summarised(say, legs, style):
        move = _MIRROR[leg.move] if mirrored else leg.move
        direction, n = words[move], leg.count
        if style == "turns" and move != heading and (heading, move) in _TURN:
            clause = f"turn {_TURN[(heading, move)]} {say.pick(('and go forward', 'go forward', 'go', 'move'))}"
            clause += f" {_count(say, n)}" if n > 1 or say.chance(0.5) else ""
        elif leg.at_wall and say.chance(0.3):
            clause = say.pick((f"go {direction} until you hit the wall", f"go all the way {direction}",
                               f"move {direction} as far as you can", f"go {direction} till the wall",
                               f"go {direction} to the wall"))
        elif style == "units" and n <= 5:
            clause = " ".join([f"{say.pick(('go', 'move'))} {direction}"] * n)
        elif style == "bare":
            clause = " ".join([direction] * n) if n <= 4 and say.chance(0.5) else f"{direction} {_count(say, n)}"
        else:
            clause = say.pick((f"{say.pick(('go', 'move'))} {direction} {_count(say, n)}",
                               f"{_count(say, n)} {direction}", f"go {_count(say, n)} {direction}",
                               f"take {_count(say, n)} {direction}", f"{say.pick(('go', 'move'))} {direction} {_count(say, n)}"))
        heading = move
        if leg.pushing and (named or say.chance(0.3)):
            chair = say.chair() if named else "it"
            clause = say.pick((f"{clause} pushing {chair}", f"push {chair} {direction}", f"{clause} with {chair}"))
        if leg.entered and named and say.chance(0.6):
            clause += f" {say.pick(('into', 'to', 'in'))} {say.room(leg.entered)}"
        elif leg.entered and say.chance(0.5):
            door = say.door(other=leg.entered == "green")  # the green room's door is the second one on the way
            clause = say.pick((f"{clause} {say.through()} {door}", f"{clause} into the next room",
                               f"go to {door} {say.then()} {clause}", f"{clause} and {say.through()} {door}",
                               f"{clause} and out {say.through()} {door}", f"exit {say.through()} {door} {clause}"))
        clauses.append(" ".join(clause.split()))
    return _join(say, clauses)


def _join(say: Phrasing, clauses: list[str]) -> str:
    out = clauses[0]
    together = say.chance(0.4)  # many route commands run their steps together with no connective
    for clause in clauses[1:]:
        out += f" {clause}" if together else f" {say.then()} {clause}"
    return out


def route_command(say: Phrasing, chair_room: str | None, robot_room: str | None, named: bool) -> str | None:
    """A route command for the goal, or None when the map has no plan for it."""
    moves = route_for(say, chair_room, robot_room)
    if not moves:
        return None
    return tell(say, legs_of(moves, run(START, moves)), named)
