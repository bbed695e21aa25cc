"""Object-oriented MDP states and typed propositional functions.

After Diuk, Cohen and Littman, "An object-oriented representation for
efficient reinforcement learning" (ICML 2008), as used by BURLAP: a state is a
set of named objects, each of a class and with attribute values; relations
between objects are typed propositional functions that can be grounded to the
objects of a state.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator, Mapping


class ObjectInstance:
    """One immutable object of an OO-MDP state: a name, a class, attributes."""

    def __deepcopy__(self, memo) -> "ObjectInstance":
        """An object instance is immutable (``with_values`` makes a new one): share it."""
        return self


    __slots__ = ("name", "cls", "_values", "_key", "_hash")

    def __init__(self, name: str, cls: str, values: Mapping[str, Any] | None = None, **attrs: Any):
        merged = dict(values or {})
        merged.update(attrs)
        self.name = name
        self.cls = cls
        self._values = merged
        self._key = (name, cls, tuple(sorted(merged.items())))
        self._hash = hash(self._key)

    def __getitem__(self, attribute: str) -> Any:
        try:
            return self._values[attribute]
        except KeyError:
            raise KeyError(f"object {self.name!r} of class {self.cls!r} has no attribute {attribute!r}") from None

    def get(self, attribute: str, default: Any = None) -> Any:
        return self._values.get(attribute, default)

    @property
    def attributes(self) -> dict[str, Any]:
        """A copy of the attribute values."""
        return dict(self._values)

    def with_values(self, **changes: Any) -> "ObjectInstance":
        """A copy of this object with some attributes changed."""
        values = dict(self._values)
        values.update(changes)
        return ObjectInstance(self.name, self.cls, values)

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        return isinstance(other, ObjectInstance) and self._hash == other._hash and self._key == other._key

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        attrs = ", ".join(f"{k}={v!r}" for k, v in self._key[2])
        return f"{self.name}:{self.cls}({attrs})"


class OOState:
    """An immutable, hashable OO-MDP state: objects addressed by name."""

    def __deepcopy__(self, memo) -> "OOState":
        """A state is immutable (``replace`` makes a new one): share it."""
        return self


    __slots__ = ("_objects", "_key", "_hash")

    def __init__(self, objects: Iterable[ObjectInstance]):
        by_name: dict[str, ObjectInstance] = {}
        for obj in sorted(objects, key=lambda o: o.name):
            if obj.name in by_name:
                raise ValueError(f"two objects are named {obj.name!r}")
            by_name[obj.name] = obj
        self._objects = by_name
        self._key = tuple(by_name.values())
        self._hash = hash(self._key)

    def object(self, name: str) -> ObjectInstance:
        try:
            return self._objects[name]
        except KeyError:
            raise KeyError(f"the state has no object named {name!r}") from None

    def __contains__(self, name: str) -> bool:
        return name in self._objects

    def objects(self) -> Iterator[ObjectInstance]:
        return iter(self._objects.values())

    def objects_of_class(self, cls: str) -> list[ObjectInstance]:
        return [o for o in self._objects.values() if o.cls == cls]

    def replace(self, *objects: ObjectInstance) -> "OOState":
        """A copy of this state with the named objects replaced (or added)."""
        merged = dict(self._objects)
        added = False
        for obj in objects:
            added = added or obj.name not in merged
            merged[obj.name] = obj
        if added:
            return OOState(merged.values())
        state = OOState.__new__(OOState)  # same names, already in order: skip the sort
        state._objects = merged
        state._key = tuple(merged.values())
        state._hash = hash(state._key)
        return state

    def with_values(self, name: str, **changes: Any) -> "OOState":
        """A copy with attributes of one object changed."""
        return self.replace(self.object(name).with_values(**changes))

    def to_dict(self) -> dict:
        """The JSON form of DESIGN.md: ``{"objects": {name: {"class": c, attr: v}}}``."""
        return {"objects": {o.name: {"class": o.cls, **o.attributes} for o in self._objects.values()}}

    @classmethod
    def from_dict(cls, data: Mapping) -> "OOState":
        try:
            items = data["objects"].items()
        except (KeyError, AttributeError, TypeError):
            raise ValueError("a state must be a mapping {'objects': {name: {'class': ..., ...}}}") from None
        objects = []
        for name, spec in items:
            spec = dict(spec)
            if "class" not in spec:
                raise ValueError(f"object {name!r} has no 'class'")
            objects.append(ObjectInstance(name, spec.pop("class"), spec))
        return cls(objects)

    def __eq__(self, other: object) -> bool:
        # Tuple comparison checks identity first: unchanged objects (rooms, doors) are shared, so this is cheap.
        if self is other:
            return True
        return isinstance(other, OOState) and self._hash == other._hash and self._key == other._key

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return "OOState(" + "; ".join(map(repr, self._objects.values())) + ")"


@dataclass(frozen=True)
class PropositionalFunction:
    """A typed relation over objects, e.g. ``blockInRoom(block, room)``.

    ``test(state, *objects)`` decides it for one assignment of objects whose
    classes match ``parameter_classes``.
    """

    name: str
    parameter_classes: tuple[str, ...]
    test: Callable[..., bool]

    def holds(self, state: OOState, *names: str) -> bool:
        if len(names) != len(self.parameter_classes):
            raise ValueError(f"{self.name} takes {len(self.parameter_classes)} arguments, got {len(names)}")
        objects = [state.object(n) for n in names]
        for obj, cls in zip(objects, self.parameter_classes):
            if obj.cls != cls:
                raise ValueError(f"{self.name}: {obj.name!r} is a {obj.cls}, expected a {cls}")
        return bool(self.test(state, *objects))

    def groundings(self, state: OOState) -> list["GroundedProposition"]:
        """Every typed assignment of distinct objects of the state."""
        pools = [[o.name for o in state.objects_of_class(c)] for c in self.parameter_classes]
        return [
            GroundedProposition(self, args)
            for args in itertools.product(*pools)
            if len(set(args)) == len(args)
        ]

    def __call__(self, *names: str) -> "GroundedProposition":
        if len(names) != len(self.parameter_classes):
            raise ValueError(f"{self.name} takes {len(self.parameter_classes)} arguments, got {len(names)}")
        return GroundedProposition(self, tuple(names))


@dataclass(frozen=True)
class GroundedProposition:
    """A propositional function bound to object names: ``blockInRoom block0 room1``."""

    def __deepcopy__(self, memo) -> "GroundedProposition":
        """A grounded proposition is a value: share it."""
        return self


    function: PropositionalFunction
    arguments: tuple[str, ...]

    def holds(self, state: OOState) -> bool:
        return self.function.holds(state, *self.arguments)

    def __str__(self) -> str:
        return " ".join((self.function.name, *self.arguments))
