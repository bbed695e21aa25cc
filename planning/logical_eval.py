"""The Cleanup World ontology of logical goal conditions, and their execution on OO-MDP states.

The constants of the semantic parser's logical forms (Williams et al., ICRA
2018; dissertation 6.2), over the classes of the corpus schema
(:mod:`.domains.cleanup_json`):

- unary predicates ``<e,t>``: the classes ``room``, ``door``, ``block``; a
  block's ``shape`` (``chair``, ``basket``, ``box``) and ``colour`` (``red``,
  ``green``, ``blue``, ``yellow``, and ``large`` / ``small`` where the corpus
  keeps a block's size in its colour); a room's colour;
- relations ``<e,<e,t>>``, ``(R x y)`` read "x R y": ``in`` (x stands inside
  room y's walls, or on door y's cell), ``near`` (x and y on 4-adjacent
  cells), ``left_of`` / ``right_of`` (x on the cell just west / east of y,
  as the grid is drawn: the corpus's "right of the chair" is east of it
  whichever way the agent faces);
- ``and`` ``<t,<t,t>>``; the entity ``agent``; object names as entities;
- ``the`` ``<<e,t>,e>`` (the one object satisfying a predicate) and
  ``argmax`` / ``argmin`` ``<<e,t>,e>`` by size (a room's interior area; a
  ``large`` block 2, a ``small`` one 0, others 1).

A goal condition is a term of type ``t``. Its references (``the``,
``argmax``, ``argmin``) are resolved in the start state
(:func:`resolve`), so "move the chair to the largest room" keeps meaning the
room that was largest when the command was given; the resolved form is then
checked on any later state (:func:`holds`) in microseconds, from a
:class:`StateModel` built once per state.
"""

from __future__ import annotations

import re

from .domains.cleanup import AGENT, BLOCK, BOTTOM, COLOUR, DOOR, LEFT, RIGHT, ROOM, SHAPE, TOP, X, Y
from .logical_form import E, ET, LogicError, Term, Type, const, free_vars
from .oomdp import OOState

CLASSES = (ROOM, DOOR, BLOCK)
SHAPES = ("chair", "basket", "box")
COLOURS = ("red", "green", "blue", "yellow")
SIZES = ("large", "small")
UNARY = CLASSES + SHAPES + COLOURS + SIZES
RELATIONS = ("in", "near", "left_of", "right_of")
SUPERLATIVES = ("argmax", "argmin")
THE, AND, AGENT_ENTITY = "the", "and", "agent"
SIGNATURE: dict[str, Type] = {
    **{p: ET for p in UNARY}, **{r: (E, ET) for r in RELATIONS},
    AND: ("t", ("t", "t")), THE: (ET, E), **{s: (ET, E) for s in SUPERLATIVES}, AGENT_ENTITY: E,
}
_OBJECT_NAME = re.compile(r"[A-Za-z_]+\d+")


_SORT = {**{c: "class" for c in CLASSES}, **{s: "shape" for s in SHAPES},
         **{c: "colour" for c in COLOURS + SIZES}}
_IMPLIES_BLOCK = frozenset(SHAPES + SIZES + ("yellow",))


def coherent(term: Term) -> bool:
    """Whether no variable of ``term`` is asked to satisfy two unary predicates an object of the ontology
    cannot both satisfy (two classes, two shapes, two colours, a block's attribute on a room or door, a
    colour on a door), one implied by another (a shape is a block) or the same predicate twice: the sortal
    constraints that keep the parser's chart free of empty or redundant conjunctions (the ontology's types,
    as in Artzi and Zettlemoyer 2013)."""
    seen: dict[int, set[str]] = {}
    stack = [term]
    while stack:
        t = stack.pop()
        tag = t[0]
        if tag == "a":
            f, x = t[1], t[2]
            if f[0] == "c" and x[0] == "v" and f[1] in _SORT:
                preds = seen.setdefault(x[1], set())
                if f[1] in preds:
                    return False
                preds.add(f[1])
                continue
            stack.append(f)
            stack.append(x)
        elif tag == "l":
            stack.append(t[3])
    for preds in seen.values():
        if len(preds) > 1:
            sorts = [_SORT[p] for p in preds]
            if len(sorts) != len(set(sorts)):
                return False
            cls = next((p for p in preds if _SORT[p] == "class"), None)
            if cls is None and any(p in _IMPLIES_BLOCK for p in preds):
                cls = BLOCK
            if cls == DOOR or (cls == ROOM and any(p in _IMPLIES_BLOCK for p in preds)):
                return False
            if BLOCK in preds and any(p in SHAPES for p in preds):
                return False
    return True


def signature(name: str) -> Type:
    """The type of a constant of the Cleanup ontology; an object name (``room1``) is an entity."""
    if name in SIGNATURE:
        return SIGNATURE[name]
    if _OBJECT_NAME.fullmatch(name):
        return E
    raise LogicError(f"{name!r} is no constant of the Cleanup ontology (known: {', '.join(SIGNATURE)})")


class StateModel:
    """One OO-MDP state as a first-order model: its entities, predicate extensions, cells, rooms and sizes."""

    __slots__ = ("entities", "sets", "cell", "rooms", "size", "agent")

    def __init__(self, state: OOState):
        self.entities = tuple(o.name for o in state.objects())
        sets: dict[str, set[str]] = {p: set() for p in UNARY}
        self.cell: dict[str, tuple[int, int]] = {}
        self.rooms: dict[str, tuple[int, int, int, int]] = {}
        self.size: dict[str, float] = {}
        self.agent = None
        for o in state.objects():
            if o.cls == AGENT:
                self.agent = o.name
                self.cell[o.name] = (o[X], o[Y])
                self.size[o.name] = 1.0
            elif o.cls == BLOCK:
                sets[BLOCK].add(o.name)
                for value in (o[SHAPE], o[COLOUR]):
                    if value in sets:
                        sets[value].add(o.name)
                self.cell[o.name] = (o[X], o[Y])
                self.size[o.name] = {"large": 2.0, "small": 0.0}.get(o[COLOUR], 1.0)
            elif o.cls == ROOM:
                sets[ROOM].add(o.name)
                if o[COLOUR] in sets:
                    sets[o[COLOUR]].add(o.name)
                self.rooms[o.name] = (o[LEFT], o[BOTTOM], o[RIGHT], o[TOP])
                self.size[o.name] = float((o[RIGHT] - o[LEFT] - 1) * (o[TOP] - o[BOTTOM] - 1))
            elif o.cls == DOOR:
                sets[DOOR].add(o.name)
                self.cell[o.name] = (o[X], o[Y])
                self.size[o.name] = 1.0
        self.sets = {p: frozenset(s) for p, s in sets.items()}

    def relation(self, name: str, x: str | None, y: str | None) -> bool:
        if x is None or y is None or x not in self.cell:
            return False
        cx, cy = self.cell[x]
        if name == "in":
            if y in self.rooms:
                left, bottom, right, top = self.rooms[y]
                return left < cx < right and bottom < cy < top
            return y in self.sets[DOOR] and self.cell[y] == (cx, cy)
        if y not in self.cell or x == y:
            return False
        dx, dy = cx - self.cell[y][0], cy - self.cell[y][1]
        if name == "near":
            return abs(dx) + abs(dy) == 1
        if name == "left_of":
            return dx == -1 and dy == 0
        return dx == 1 and dy == 0  # right_of

    def unique(self, members: frozenset[str]) -> str | None:
        return next(iter(members)) if len(members) == 1 else None

    def extreme(self, members: frozenset[str], largest: bool) -> str | None:
        """The one member of greatest (least) size; None when there is none or a tie."""
        if not members:
            return None
        sizes = sorted(((self.size[m], m) for m in members), reverse=largest)
        if len(sizes) > 1 and sizes[0][0] == sizes[1][0]:
            return None
        return sizes[0][1]


def evaluate(term: Term, model: StateModel, env: dict[int, str] | None = None):
    """The value of ``term`` in ``model``: a bool (``t``), an entity name or None (``e``), a frozenset (``<e,t>``)."""
    env = env if env is not None else {}
    tag = term[0]
    if tag == "a":
        f = term[1]
        if f[0] == "a" and f[1][0] == "c":
            head = f[1][1]
            if head == AND:
                return bool(evaluate(f[2], model, env)) and bool(evaluate(term[2], model, env))
            return model.relation(head, evaluate(f[2], model, env), evaluate(term[2], model, env))
        if f[0] == "c":
            head = f[1]
            if head == THE:
                return model.unique(evaluate(term[2], model, env))
            if head in SUPERLATIVES:
                return model.extreme(evaluate(term[2], model, env), head == "argmax")
            if head in model.sets:
                return evaluate(term[2], model, env) in model.sets[head]
        value = evaluate(f, model, env)
        if isinstance(value, frozenset):
            return evaluate(term[2], model, env) in value
        raise LogicError(f"cannot apply {value!r}")
    if tag == "l":
        i, body = term[1], term[3]
        out = []
        for x in model.entities:
            env[i] = x
            if evaluate(body, model, env):
                out.append(x)
        env.pop(i, None)
        return frozenset(out)
    if tag == "v":
        return env[term[1]]
    name = term[1]
    if name == AGENT_ENTITY:
        return model.agent
    if name in model.sets:
        return model.sets[name]
    return name if name in model.entities else None


_REFERENCES = (THE, *SUPERLATIVES)


def resolve(term: Term, model: StateModel) -> Term | None:
    """``term`` with every closed reference (``the``, ``argmax``, ``argmin``; and ``agent``) replaced by the
    object it names in ``model`` (the start state); None when one names no object, or several."""
    tag = term[0]
    if tag == "c":
        return const(model.agent) if term[1] == AGENT_ENTITY and model.agent else term
    if tag == "v":
        return term
    if tag == "l":
        body = resolve(term[3], model)
        return None if body is None else ("l", term[1], term[2], body)
    if term[1][0] == "c" and term[1][1] in _REFERENCES and not free_vars(term):
        inner = resolve(term[2], model)
        if inner is None:
            return None
        name = evaluate(("a", term[1], inner), model)
        return None if name is None else const(name)
    f, x = resolve(term[1], model), resolve(term[2], model)
    return None if f is None or x is None else ("a", f, x)


def holds(term: Term, model: StateModel) -> bool:
    """Whether the (resolved) goal condition ``term`` is true in ``model``."""
    return bool(evaluate(term, model))


def validates(term: Term, pairs: list[tuple[StateModel, StateModel]]) -> bool:
    """Williams et al.'s weak supervision: references resolved in each start state, the condition false there
    and true in its end state, for every pair."""
    for pre, post in pairs:
        resolved = resolve(term, pre)
        if resolved is None or holds(resolved, pre) or not holds(resolved, post):
            return False
    return True
