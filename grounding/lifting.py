"""Lifted reward functions: object ids replaced by the attributes a person would name.

Arumugam et al. (RSS 2017) and dissertation 4.3: a classifier predicts a
*lifted* reward function (``agentInRegion roomIsGreen``), which transfers to
any world; the grounding module binds it to the object ids of the current
OO-MDP state (``agentInRegion agent0 room1``). The robot is the addressee,
so agent ids are dropped when lifting and bound back to the one agent.
Rooms lift to their colour (``roomIsGreen``), objects to their shape
(``blockIsChair``), doorways to the colours of the rooms they join
(``doorJoinsBlueRed``, colours in alphabetical order). A binding that
matches no object, or more than one, is reported, never guessed.
"""

from __future__ import annotations

from typing import Callable

from ..planning.domains.cleanup import AGENT, BLOCK, BOTTOM, COLOUR, DOOR, LEFT, RIGHT, ROOM, SHAPE, TOP, X, Y
from ..planning.oomdp import ObjectInstance, OOState
from ..planning.task_spec import Atom, RewardFunction, parse_reward_function


class BindingError(ValueError):
    """A lifted reward function that cannot be bound to the current state."""


class AmbiguousBinding(BindingError):
    """Several objects fit one description (two blue rooms)."""


class ImpossibleBinding(BindingError):
    """No object fits a description (no yellow room)."""


def _capitalised(word: str) -> str:
    return str(word)[:1].upper() + str(word)[1:]


def _door_rooms(state: OOState, door: ObjectInstance) -> list[ObjectInstance]:
    """The rooms whose walls (extents are walls-inclusive) hold the doorway."""
    return [r for r in state.objects_of_class(ROOM)
            if r[LEFT] <= door[X] <= r[RIGHT] and r[BOTTOM] <= door[Y] <= r[TOP]]


def describe(state: OOState, name: str) -> str | None:
    """The lifted token for object ``name``, or ``None`` for the agent (dropped when lifting)."""
    obj = state.object(name)
    if obj.cls == AGENT:
        return None
    if obj.cls == ROOM:
        return f"roomIs{_capitalised(obj[COLOUR])}"
    if obj.cls == BLOCK:
        return f"blockIs{_capitalised(obj[SHAPE])}"
    if obj.cls == DOOR:
        colours = sorted(_capitalised(r[COLOUR]) for r in _door_rooms(state, obj))
        return "doorJoins" + "".join(colours)
    raise BindingError(f"cannot describe {name!r}: objects of class {obj.cls!r} have no lifted form")


def lift(reward: str | RewardFunction, state: OOState) -> RewardFunction:
    """Replace every object id of a grounded reward function by its description in ``state``."""
    rf = parse_reward_function(reward) if isinstance(reward, str) else reward
    atoms = []
    for atom in rf.atoms:
        args = []
        for name in atom.args:
            if name not in state:
                raise ImpossibleBinding(f"{rf}: the world has no object {name!r} to lift")
            token = describe(state, name)
            if token is not None:
                args.append(token)
        atoms.append(Atom(atom.function, tuple(args)))
    return RewardFunction(tuple(atoms))


def _matcher(token: str) -> tuple[str, Callable[[OOState, ObjectInstance], bool]]:
    for prefix, cls in (("roomIs", ROOM), ("blockIs", BLOCK), ("doorJoins", DOOR)):
        if token.startswith(prefix):
            return cls, lambda state, obj, token=token: describe(state, obj.name) == token
    raise ImpossibleBinding(f"{token!r} is not a lifted description (roomIs<Colour>, blockIs<Shape>, doorJoins<Colours>)")


def bind(lifted: str | RewardFunction, state: OOState) -> RewardFunction:
    """The grounded reward function for ``lifted`` in ``state``.

    Each description must fit exactly one object: none raises
    :class:`ImpossibleBinding`, several :class:`AmbiguousBinding`; both name
    the description and the candidates. Atoms that speak of the agent
    (``agent...``) get the one agent of the state prepended.
    """
    rf = parse_reward_function(lifted, grounded=False) if isinstance(lifted, str) else lifted
    agents = state.objects_of_class(AGENT)
    atoms = []
    for atom in rf.atoms:
        args = []
        if atom.function.startswith("agent"):
            if len(agents) != 1:
                kind = ImpossibleBinding if not agents else AmbiguousBinding
                raise kind(f"{atom}: the world has {len(agents)} agents, expected one")
            args.append(agents[0].name)
        for token in atom.args:
            cls, fits = _matcher(token)
            matches = [o.name for o in state.objects_of_class(cls) if fits(state, o)]
            if not matches:
                known = ", ".join(sorted({describe(state, o.name) for o in state.objects_of_class(cls)})) or "none"
                raise ImpossibleBinding(f"{atom}: no {cls} is {token!r} in this world (there are: {known})")
            if len(matches) > 1:
                raise AmbiguousBinding(f"{atom}: {token!r} fits {len(matches)} objects ({', '.join(matches)}); "
                                       "say which one")
            args.append(matches[0])
        atoms.append(Atom(atom.function, tuple(args)))
    return RewardFunction(tuple(atoms))
