"""Cleanup World command patterns over four rooms and a chair (:mod:`...planning.domains.cleanup_4room`).

The patterns Gopalan et al. collected (RSS 2018, dissertation ch. 5): goal
``F B``; sequence ``F & B F C``; three-room sequence; via a room ``F & C F
B``; via one of two rooms ``F & | R C F B``; avoidance ``& F B G ! R``;
avoid until arrival ``U ! R B``; via and avoid; patrol between two rooms
``F & B F & C F & B F C``; the chair to a room ``F chair_in_blue``, and the
chair then the robot to another room ``F & chair_in_blue F C``, said in
either order ("go to the green room once the chair is in the blue room").
"""

from __future__ import annotations

from .phrasing import Phrasing

VIA = ("through", "via", "by way of", "passing through", "going through", "by going through", "across", "thru")
AVOID_CLAUSE = ("but avoid", "while avoiding", "without entering", "but stay out of", "and never enter",
                "but do not go into", "and keep away from", "without going through", "but don't enter",
                "and stay away from", "avoiding", "never going into", "and do not go in", "but not through")
AVOID_LEAD = ("avoid", "stay out of", "do not enter", "never enter", "keep away from", "don't go into",
              "steer clear of", "do not go through", "don't pass through")
UNTIL = ("stay out of {a} until you reach {g}", "do not enter {a} before you get to {g}",
         "avoid {a} until you are in {g}", "keep out of {a} until you have reached {g}",
         "don't go into {a} until you reach {g}", "only enter {a} after you have been to {g}",
         "wait to go into {a} until you have reached {g}")
EITHER = ("either {a} or {b}", "{a} or {b}", "one of {a} and {b}", "{a} or else {b}", "{a} or maybe {b}")


def goal_clause(say: Phrasing, colour: str) -> str:
    """"go to the red room", with the room now and then restated ("the red one")."""
    room = say.room(colour)
    core = say.pick((f"{say.go()} {room}", f"{say.go()} {room}", f"{say.go()} {room}", f"end up in {room}",
                     f"go into {room} and stay there", f"make sure you end up in {room}", f"your goal is {room}",
                     f"get yourself to {room}", f"{room} is where you should go", f"go inside {room}"))
    if say.chance(say.rates.room_named_twice):
        core = f"{core} {say.pick(('.', ',', ''))} {say.restated(colour)}"
    return core


def goal(say, colours, props):
    (g,) = colours
    return goal_clause(say, g), f"F {props[g]}"


def sequence(say, colours, props):
    a, b = colours
    ra, rb = say.room(a), say.room(b)
    core = say.pick((f"{say.go()} {ra} {say.then()} {rb}", f"{say.go()} {ra} {say.then()} {say.go()} {rb}",
                     f"first {say.go()} {ra} and then {say.go()} {rb}",
                     f"{say.go()} {rb} after you {say.go()} {ra}", f"visit {ra} and {rb} in that order",
                     f"{say.go()} {ra} first {say.then()} {rb}", f"before you {say.go()} {rb} {say.go()} {ra}"))
    return core, f"F & {props[a]} F {props[b]}"


def sequence3(say, colours, props):
    a, b, c = colours
    core = (f"{say.go()} {say.room(a)} {say.then()} {say.room(b)} "
            f"{say.pick(('and finally', 'then', 'and lastly', 'and then', ', finally', 'and end in'))} {say.room(c)}")
    return core, f"F & {props[a]} F & {props[b]} F {props[c]}"


def via(say, colours, props):
    goal_, via_ = colours
    rg, rv = say.room(goal_), say.room(via_)
    core = say.pick((f"{say.go()} {rg} {say.pick(VIA)} {rv}", f"{say.pick(VIA)} {rv}, {say.go()} {rg}",
                     f"pass through {rv} on your way to {rg}", f"{say.go()} {rg} but go through {rv} first",
                     f"go through {rv} to get to {rg}", f"{say.go()} {rg} by cutting through {rv}"))
    return core, f"F & {props[via_]} F {props[goal_]}"


def via_either(say, colours, props):
    goal_, a, b = colours
    either = say.pick(EITHER).format(a=say.room(a), b=say.room(b))
    core = say.pick((f"{say.go()} {say.room(goal_)} {say.pick(VIA)} {either}",
                     f"{say.pick(('go through', 'pass through', 'use'))} {either} to {say.go()} {say.room(goal_)}"))
    return core, f"F & | {props[a]} {props[b]} F {props[goal_]}"


def avoid(say, colours, props):
    goal_, avoid_ = colours
    rg, ra = say.room(goal_), say.room(avoid_)
    core = say.pick((f"{say.go()} {rg} {say.pick(AVOID_CLAUSE)} {ra}", f"{say.pick(AVOID_LEAD)} {ra} and {say.go()} {rg}",
                     f"{say.pick(AVOID_LEAD)} {ra} while you {say.go()} {rg}",
                     f"{say.go()} {rg} {say.then()} {say.pick(AVOID_LEAD)} {ra}",
                     f"{say.go()} {rg}, {ra} is off limits"))
    return core, f"& F {props[goal_]} G ! {props[avoid_]}"


def avoid_until(say, colours, props):
    goal_, avoid_ = colours
    return say.pick(UNTIL).format(a=say.room(avoid_), g=say.room(goal_)), f"U ! {props[avoid_]} {props[goal_]}"


def via_avoid(say, colours, props):
    goal_, via_, avoid_ = colours
    core = (f"{say.go()} {say.room(goal_)} {say.pick(VIA)} {say.room(via_)} "
            f"{say.pick(AVOID_CLAUSE)} {say.room(avoid_)}")
    return core, f"& F & {props[via_]} F {props[goal_]} G ! {props[avoid_]}"


def patrol(say, colours, props):
    a, b = colours
    ra, rb = say.room(a), say.room(b)
    core = say.pick((f"go back and forth between {ra} and {rb} twice", f"patrol between {ra} and {rb} two times",
                     f"{say.go()} {ra} and {rb}, then do it again", f"visit {ra} then {rb} and repeat that once",
                     f"go from {ra} to {rb} and back to {ra} and then to {rb} again"))
    pa, pb = props[a], props[b]
    return core, f"F & {pa} F & {pb} F & {pa} F {pb}"


def chair_clause(say: Phrasing, colour: str, verb_first: bool = False) -> str:
    """The chair brought to the ``colour`` room: "push the chair back into the pink room", "get the seat, ...";
    ``verb_first`` for a clause after "once you" or "after you"."""
    room, chair = say.room(colour), say.chair()
    verbs = (f"{say.push()} {chair} {say.into()} {room}", f"{say.push()} {chair} {say.into()} {room}",
             f"put {chair} in {room}", f"{say.fetch()} {chair} and {say.push()} it {say.into()} {room}",
             f"{say.fetch()} {chair} {say.then()} {say.push()} it {say.into()} {room}",
             f"{say.push()} {chair} back {say.pick(('to', 'into', 'in'))} {room}")
    if verb_first:
        return say.pick(verbs)
    return say.pick(verbs + (f"{chair} belongs in {room}, {say.push()} it there",
                             f"make sure {chair} ends up in {room}", f"{chair} needs to go {say.into()} {room}"))


def chair(say, colours, props):
    (g,) = colours
    return chair_clause(say, g), f"F {props['chair'][g]}"


def chair_then(say, colours, props):
    g, then = colours
    room = say.room(then)
    if say.chance(0.7):
        chair_part = chair_clause(say, g)
        core = say.pick((f"{chair_part} {say.then()} {say.go()} {room}", f"{chair_part} {say.then()} {room}",
                         f"{chair_part} {say.then()} {say.go()} {room}"))
    else:
        chair_part = chair_clause(say, g, verb_first=True)
        core = say.pick((f"{say.go()} {room} after you {chair_part}", f"{say.go()} {room} once you {chair_part}",
                         f"{say.go()} {room} but first {chair_part}", f"first {chair_part} {say.then()} {say.go()} {room}"))
    return core, f"F & {props['chair'][g]} F {props[then]}"


CLEANUP_PATTERNS = (
    ("goal", 1, 3, goal),
    ("sequence", 2, 2, sequence),
    ("sequence3", 3, 1, sequence3),
    ("via", 2, 2, via),
    ("via-either", 3, 1, via_either),
    ("avoid", 2, 3, avoid),
    ("avoid-until", 2, 1, avoid_until),
    ("via-avoid", 3, 1, via_avoid),
    ("patrol", 2, 1, patrol),
    ("chair", 1, 2, chair),
    ("chair-then", 2, 1, chair_then),
)
"""(pattern, colours it needs, relative frequency, builder)."""
