"""Commands for the three-room Cleanup World of the RSS 2017 corpus, its goals drawn at the corpus's shares.

The world the RSS 2017 crowd watched (Arumugam et al.; ``cleanup-rss2017``
of :mod:`...planning.domains.cleanup_scenarios`) has a red, a green and a
blue room and one chair (yellow), which starts in the red room; the robot
starts in the blue room. Its goals with an LTL reading are the robot in a
room ``F R``, the chair in a room ``F chair_in_blue`` and both, the chair
first ``F & chair_in_blue F C`` (``datasets/cleanup-rss2017-ltl``). As Pan
et al. (ICRA 2023) draw synthetic formulas from a prior over the formulas
the domain asks for, :data:`FORMULA_PRIOR` holds the goal counts the derived
corpus's README states (no command is looked at), and :data:`OTHER_GOALS`,
the other goals of the same shapes, shares :data:`OTHER_SHARE` so that a
model is not blind to them.

Each command names its goal in one of three ways: a route only, no room
named (:mod:`.rss2017_routes`, at the measured ``route_only`` share); a
route whose legs name the rooms they enter and the chair they push (a third
of the rest); or the templates of :mod:`.cleanup_4room_patterns` with the
waypoints of this map said too ("go to the pink room, get the chair and
push it back into the purple room": the chair is fetched from the red room
and the robot came from the blue one).
"""

from __future__ import annotations

from functools import partial

from .cleanup_4room_patterns import chair_clause, goal_clause
from .generation import Pattern
from .phrasing import Phrasing
from .rss2017_routes import route_command

START_ROOM, CHAIR_ROOM = "blue", "red"
FORMULA_PRIOR = ((None, "red", 567), (None, "green", 331), ("blue", None, 559), ("green", None, 294),
                 ("blue", "green", 560), ("green", "blue", 296))
"""(chair's room, robot's room, commands): the goal counts of ``datasets/cleanup-rss2017-ltl/README.md``."""
OTHER_GOALS = ((None, "blue"), ("red", None), ("blue", "red"), ("green", "red"))
OTHER_SHARE = 0.05


def _formula(chair: str | None, robot: str | None, props) -> str:
    if chair is None:
        return f"F {props[robot]}"
    if robot is None:
        return f"F {props['chair'][chair]}"
    return f"F & {props['chair'][chair]} F {props[robot]}"


def _to_chair(say: Phrasing) -> str:
    """Words that bring the robot to the chair first ("go to the pink room", "leave the purple room")."""
    return say.pick((f"{say.go()} {say.room(CHAIR_ROOM)}", f"go {say.through()} {say.door()} into {say.room(CHAIR_ROOM)}",
                     f"leave {say.room(START_ROOM)}", f"go down to {say.room(CHAIR_ROOM)}",
                     f"{say.go()} {say.room(CHAIR_ROOM)} where {say.chair()} is",
                     f"go out of {say.room(START_ROOM)} and into {say.room(CHAIR_ROOM)}",
                     f"go {say.through()} {say.door()}", f"exit {say.room(START_ROOM)}",
                     f"{say.go()} {say.door()} {say.then()} into {say.room(CHAIR_ROOM)}",
                     f"{say.go()} {say.door()} {say.then()} {say.fetch()} {say.chair()}"))


def _robot_words(say: Phrasing, robot: str) -> str:
    if robot == START_ROOM and say.chance(0.3):  # the room it came from, said without its colour
        return f"{say.pick(('return to', 'go back to', 'come back to', 'head back to'))} " + say.pick((
            "the room you started in", "where you started", "the starting room", "your original room",
            "the first room", "the room you came from"))
    core = goal_clause(say, robot)
    if robot == "green" and say.chance(0.3):  # the green room is reached through the red one
        return f"{say.go()} {say.room(CHAIR_ROOM)} {say.then()} {say.room(robot)}"
    if say.chance(0.2):
        return say.pick((f"leave {say.room(START_ROOM)} and {core}", f"from {say.room(START_ROOM)} {core}",
                         f"go {say.through()} {say.door(other=robot == 'green')} {say.then()} {core}"))
    return core


_CHAIR_SHARE = sum(n for c, _, n in FORMULA_PRIOR if c) / sum(n for *_, n in FORMULA_PRIOR)
_OUT = ("up", "through the door", "out of the room", "back", "up through the door", "to the other room",
        "into the next room", "up and through the door", "out", "into the other room")


def _roomless_chair(say: Phrasing) -> str:
    """The chair moved and no room named ("get the chair and push it up"): the crowd leaves the room unsaid."""
    chair = say.chair()
    core = say.pick((f"{say.push()} {chair}", f"{say.fetch()} {chair}", f"{say.push()} {chair} {say.pick(_OUT)}",
                     f"{say.fetch()} {chair} and {say.push()} it {say.pick(_OUT)}",
                     f"{say.fetch()} {chair} {say.then()} {say.push()} it {say.pick(_OUT)}"))
    prefix = say.weighted((("", 4), ("go down", 1), (f"go to {say.door()}", 1), ("go to the other room", 0.5)))
    return f"{prefix} {say.then()} {core}" if prefix else core


def _chair_words(say: Phrasing, chair: str) -> str:
    """The chair's goal; its room left unsaid at the measured share of commands naming the object but no room."""
    if say.chance(say.rates.object_without_room / _CHAIR_SHARE):
        return _roomless_chair(say)
    core = chair_clause(say, chair)
    return f"{_to_chair(say)} {say.then()} {core}" if say.chance(0.5) else core


def _template(say: Phrasing, chair: str | None, robot: str | None) -> str:
    if chair is None:
        return _robot_words(say, robot)
    if robot is None:
        return _chair_words(say, chair)
    chair_part, robot_part = _chair_words(say, chair), _robot_words(say, robot)
    if say.chance(0.8):
        return f"{chair_part} {say.then()} {robot_part}"
    return f"{robot_part} {say.pick(('after you', 'but first', 'once you'))} {chair_clause(say, chair, verb_first=True)}"


def goal_command(chair: str | None, robot: str | None, say: Phrasing, colours, props) -> tuple[str, str]:
    """A command for the goal (chair's room, robot's room) in one of the three ways, and its formula."""
    routable = chair not in (None, CHAIR_ROOM) or (chair is None and robot != START_ROOM)
    route_only = say.rates.route_only
    draw = say.rng.random()
    command = None
    if routable and draw < route_only + (1 - route_only) / 3:
        command = route_command(say, chair, robot, named=draw >= route_only)
    return command or _template(say, chair, robot), _formula(chair, robot, props)


def _name(chair: str | None, robot: str | None) -> str:
    return "-then-".join(p for p in (chair and f"chair-{chair}", robot and f"robot-{robot}") if p)


def _patterns() -> tuple[Pattern, ...]:
    total = sum(n for *_, n in FORMULA_PRIOR)
    known = [(_name(c, r), 0, n / total * (1 - OTHER_SHARE), partial(goal_command, c, r)) for c, r, n in FORMULA_PRIOR]
    other = [(_name(c, r), 0, OTHER_SHARE / len(OTHER_GOALS), partial(goal_command, c, r)) for c, r in OTHER_GOALS]
    return tuple(known + other)


RSS2017_PATTERNS = _patterns()
"""(pattern, colours it needs, relative frequency, builder), one pattern per goal."""
