"""Cleanup World states in the JSON schema of the ICRA 2018 corpus, to the Cleanup domain's states and layout.

The schema (``datasets/cleanup-icra2018/README.md``; Williams et al., ICRA
2018, as exported from BURLAP) is ``{"objects": {name: {"class": c, ...}}}``
with an ``agent`` (``x``, ``y``, ``direction``), ``room``\\ s and ``door``\\ s
by walls-inclusive extents (``left``, ``bottom``, ``right``, ``top``; a door
is one cell) and ``block``\\ s (``x``, ``y``, ``shape``, ``colour``). This
module checks one such state, naming the object and key that is wrong, and
gives the :class:`~.cleanup.CleanupConfig` (for planning on the grid) and
the :class:`~..oomdp.OOState` of :meth:`~.cleanup.CleanupLayout.initial_state`
(doors at their cell) that the logical forms of :mod:`..logical_eval` are
evaluated on.
"""

from __future__ import annotations

from typing import Any, Mapping

from ..oomdp import OOState
from .cleanup import (AGENT, BLOCK, BOTTOM, COLOUR, DIRECTION, DOOR, HEADINGS, LEFT, RIGHT, ROOM, SHAPE, TOP, X, Y,
                      AgentSpec, CleanupConfig, CleanupLayout, DoorSpec, ObjectSpec, RoomSpec)

REQUIRED = {AGENT: (X, Y, DIRECTION), ROOM: (LEFT, BOTTOM, RIGHT, TOP, COLOUR), DOOR: (LEFT, BOTTOM, RIGHT, TOP),
            BLOCK: (X, Y, SHAPE, COLOUR)}
"""Class -> the keys each object of it must have."""
_INTEGER = {X, Y, LEFT, BOTTOM, RIGHT, TOP}


class StateFormatError(ValueError):
    """A state that is not in the schema; the message names the object and the key."""


def _check(data: Any) -> Mapping[str, Mapping[str, Any]]:
    if not isinstance(data, Mapping) or not isinstance(data.get("objects"), Mapping):
        raise StateFormatError("key 'objects': a state is {\"objects\": {name: {\"class\": ..., ...}}}")
    objects = data["objects"]
    for name, spec in objects.items():
        if not isinstance(spec, Mapping):
            raise StateFormatError(f"object {name!r}: not a mapping of attributes")
        cls = spec.get("class")
        if cls not in REQUIRED:
            raise StateFormatError(f"object {name!r}, key 'class': {cls!r} is not one of {', '.join(REQUIRED)}")
        for key in REQUIRED[cls]:
            if key not in spec:
                raise StateFormatError(f"object {name!r} ({cls}), key {key!r}: missing")
            value = spec[key]
            if key in _INTEGER and (isinstance(value, bool) or not isinstance(value, int)):
                raise StateFormatError(f"object {name!r} ({cls}), key {key!r}: {value!r} is not an integer")
        if cls == AGENT and spec[DIRECTION] not in HEADINGS:
            raise StateFormatError(f"object {name!r} (agent), key 'direction': {spec[DIRECTION]!r} is not one of "
                                   f"{', '.join(HEADINGS)}")
        if cls == DOOR and (spec[LEFT] != spec[RIGHT] or spec[TOP] != spec[BOTTOM]):
            raise StateFormatError(f"object {name!r} (door), key 'left'/'right'/'top'/'bottom': a door is one cell")
    agents = [n for n, s in objects.items() if s["class"] == AGENT]
    if len(agents) != 1:
        raise StateFormatError(f"key 'objects': a state has one agent, this one has {len(agents)}")
    return objects


def config_from_json(data: Any, move_noise: float = 0.0) -> CleanupConfig:
    """The Cleanup configuration of a state in the corpus schema; :class:`StateFormatError` names a bad key."""
    objects = _check(data)
    rooms, doors, blocks, agent = [], [], [], None
    for name, s in objects.items():
        cls = s["class"]
        if cls == ROOM:
            rooms.append(RoomSpec(name, s[COLOUR], s[LEFT], s[BOTTOM], s[RIGHT], s[TOP]))
        elif cls == DOOR:
            doors.append(DoorSpec(name, s[LEFT], s[BOTTOM], bool(s.get("locked", False))))
        elif cls == BLOCK:
            blocks.append(ObjectSpec(name, s[X], s[Y], s[SHAPE], s[COLOUR]))
        else:
            agent = AgentSpec(s[X], s[Y], s[DIRECTION], name)
    return CleanupConfig(tuple(rooms), tuple(doors), tuple(blocks), agent, move_noise)


def state_from_json(data: Any) -> OOState:
    """The OO-MDP state (the domain's attribute names; doors at their cell) of a state in the corpus schema."""
    return CleanupLayout(config_from_json(data)).initial_state()


def layout_from_json(data: Any, move_noise: float = 0.0) -> CleanupLayout:
    """The validated grid layout of a state in the corpus schema (for planning on it)."""
    return CleanupLayout(config_from_json(data, move_noise))


def layout_from_state(state: OOState, move_noise: float = 0.0) -> CleanupLayout:
    """The grid layout of a Cleanup OO-MDP state (:func:`state_from_json`'s form: doors at their cell)."""
    rooms, doors, blocks, agent = [], [], [], None
    for o in state.objects():
        if o.cls == ROOM:
            rooms.append(RoomSpec(o.name, o[COLOUR], o[LEFT], o[BOTTOM], o[RIGHT], o[TOP]))
        elif o.cls == DOOR:
            doors.append(DoorSpec(o.name, o[X], o[Y], bool(o.get("locked", False))))
        elif o.cls == BLOCK:
            blocks.append(ObjectSpec(o.name, o[X], o[Y], o[SHAPE], o[COLOUR]))
        elif o.cls == AGENT:
            agent = AgentSpec(o[X], o[Y], o[DIRECTION], o.name)
    return CleanupLayout(CleanupConfig(tuple(rooms), tuple(doors), tuple(blocks), agent, move_noise))
