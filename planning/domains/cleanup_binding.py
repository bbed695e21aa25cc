"""Lifted goals: object ids replaced by the attributes a person would name, and the one binder back.

Arumugam et al. (RSS 2017) and dissertation 4.3: a classifier predicts a
*lifted* reward function (``agentInRegion roomIsGreen``), which transfers to
any world; the grounding module binds it to the object ids of the current
OO-MDP state (``agentInRegion agent0 room1``). The robot is the addressee,
so agent ids are dropped when lifting and bound back to the one agent.
Rooms lift to their colour (``roomIsGreen``), objects to their shape
(``blockIsChair``), doorways to the colours of the rooms they join
(``doorJoinsBlueRed``, colours in alphabetical order). A binding that
matches no object, or more than one, is reported, never guessed.

Binding is done here once, for every user: :func:`bind` keeps the corpus's
function names (to compare a prediction with a gold label), :func:`bind_goal`
turns a :class:`GoalSpec` into the Cleanup domain's propositions for the
planner. Each argument may be an object id of the state or a lifted
description, and atoms about the agent may name it or not.
"""

from __future__ import annotations

import dataclasses

from typing import Sequence

from .cleanup import (AGENT, BLOCK, BOTTOM, COLOUR, DOOR, LEFT, PROPOSITIONAL_FUNCTIONS, RIGHT, ROOM,
                                        SHAPE, TOP, X, Y)
from ..oomdp import GroundedProposition, ObjectInstance, OOState, PropositionalFunction
from ..task_spec import (AGENT_IN_REGION, BLOCK_IN_REGION, STEPS, Atom, GoalSpec, RewardFunction,
                                  parse_reward_function)


class BindingError(ValueError):
    """A goal (lifted or grounded) that cannot be bound to the current state."""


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


REGION = (ROOM, DOOR)
SIGNATURES: dict[str, tuple[tuple[str, ...], ...]] = {
    **{name: tuple((cls,) for cls in pf.parameter_classes) for name, pf in PROPOSITIONAL_FUNCTIONS.items()},
    AGENT_IN_REGION: ((AGENT,), REGION), BLOCK_IN_REGION: ((BLOCK,), REGION),
    **{step: () for step in STEPS},
}
"""Goal function -> the classes each argument may have: the Cleanup domain's propositional functions,
the corpus's L1/L2 ``In Region`` (a room or a doorway) and the level-0 steps, which take none."""
_BY_CLASSES: dict[tuple[str, ...], PropositionalFunction] = {
    pf.parameter_classes: pf for pf in PROPOSITIONAL_FUNCTIONS.values()}
_DESCRIPTIONS = (("roomIs", ROOM), ("blockIs", BLOCK), ("doorJoins", DOOR))
_FORMS = "roomIs<Colour>, blockIs<Shape>, doorJoins<Colours>"


def _either(classes: Sequence[str]) -> str:
    return " or ".join(classes)


def _resolve(atom: Atom, token: str, classes: Sequence[str], state: OOState) -> ObjectInstance:
    """The one object of ``classes`` that ``token`` names: its id, or a lifted description it alone fits."""
    if token in state:
        obj = state.object(token)
        if obj.cls not in classes:
            raise ImpossibleBinding(f"{atom}: {token!r} is a {obj.cls}, expected a {_either(classes)}")
        return obj
    cls = next((c for prefix, c in _DESCRIPTIONS if token.startswith(prefix)), None)
    if cls is None:
        raise ImpossibleBinding(f"{atom}: {token!r} is not an object of this world and not a lifted description "
                                f"({_FORMS})")
    if cls not in classes:
        raise ImpossibleBinding(f"{atom}: {token!r} describes a {cls}, expected a {_either(classes)}")
    candidates = state.objects_of_class(cls)
    matches = [o for o in candidates if describe(state, o.name) == token]
    if not matches:
        known = ", ".join(sorted({describe(state, o.name) for o in candidates})) or "none"
        raise ImpossibleBinding(f"{atom}: no {cls} is {token!r} in this world (there are: {known})")
    if len(matches) > 1:
        raise AmbiguousBinding(f"{atom}: {token!r} fits {len(matches)} objects "
                               f"({', '.join(o.name for o in matches)}); say which one")
    return matches[0]


def _bind_atom(atom: Atom, state: OOState) -> tuple[ObjectInstance, ...]:
    """The objects an atom's arguments name, the agent supplied when the atom leaves it out."""
    signature = SIGNATURES.get(atom.function)
    if signature is None:
        raise BindingError(f"{atom}: unknown function {atom.function!r} (known: {', '.join(SIGNATURES)})")
    tokens = atom.args
    if signature[:1] == ((AGENT,),) and len(tokens) == len(signature) - 1:
        agents = state.objects_of_class(AGENT)
        if len(agents) != 1:
            kind = ImpossibleBinding if not agents else AmbiguousBinding
            raise kind(f"{atom}: the world has {len(agents)} agents ({', '.join(a.name for a in agents) or 'none'}), "
                       "expected one: name it")
        tokens = (agents[0].name, *tokens)
    if len(tokens) != len(signature):
        wanted = ", ".join(_either(classes) for classes in signature) or "nothing"
        raise BindingError(f"{atom}: {atom.function} takes {len(signature)} arguments ({wanted}), "
                           f"got {len(atom.args)}")
    return tuple(_resolve(atom, token, classes, state) for token, classes in zip(tokens, signature))


def _rf(goal: str | RewardFunction) -> RewardFunction:
    return parse_reward_function(goal, grounded=False) if isinstance(goal, str) else goal


def bind(lifted: str | RewardFunction, state: OOState) -> RewardFunction:
    """The grounded reward function for ``lifted`` in ``state``, in the same function names.

    Each description must fit exactly one object: none raises
    :class:`ImpossibleBinding`, several :class:`AmbiguousBinding`; both name
    the description and the candidates. Atoms about the agent get the one
    agent of the state when they do not name it.
    """
    rf = _rf(lifted)
    return RewardFunction(tuple(Atom(a.function, tuple(o.name for o in _bind_atom(a, state))) for a in rf.atoms))


def bind_goal(spec: GoalSpec, state: OOState) -> tuple[GroundedProposition, ...]:
    """The Cleanup domain's propositions (:data:`PROPOSITIONAL_FUNCTIONS`) that ``spec``'s goal names in ``state``.

    ``agentInRegion X`` and ``blockInRegion b X`` (the corpus's L1/L2 form)
    become ``...InRoom`` or ``...InDoor`` by the class of the object X names.
    A step goal (``goNorth``, :attr:`GoalSpec.step`) binds to no proposition:
    ``()``, the planner moves one cell. A spec already bound (:func:`bound`)
    gives its propositions back, resolving nothing again. Errors are :class:`BindingError`
    subclasses naming the atom, the token, the class and the candidates.
    """
    if spec.propositions is not None:
        return spec.propositions
    if spec.step is not None:
        return ()
    props = []
    for atom in spec.goal.atoms:
        if atom.function in STEPS:
            raise BindingError(f"{spec}: the step {atom.function!r} is a goal of its own, not a conjunct")
        objects = _bind_atom(atom, state)
        props.append(_BY_CLASSES[tuple(o.cls for o in objects)](*(o.name for o in objects)))
    return tuple(props)


def bound(spec: GoalSpec, state: OOState) -> GoalSpec:
    """``spec`` with its goal bound to the objects of ``state`` (:attr:`GoalSpec.propositions`): the one binding
    of a goal, made where it is given; raises :class:`BindingError` there, before anything runs."""
    return spec if spec.propositions is not None else dataclasses.replace(spec, propositions=bind_goal(spec, state))
