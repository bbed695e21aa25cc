"""The propositions generated formulas are written over, per domain (the planning domains' names)."""

from __future__ import annotations

from ...planning.domains import cleanup_4room, pick_place

CLEANUP_ROOM_PROPOSITIONS = {colour: proposition for _, colour, proposition in cleanup_4room.ROOMS}
CLEANUP_CHAIR_PROPOSITIONS = {colour: f"chair_in_{colour}" for colour in CLEANUP_ROOM_PROPOSITIONS}
PICK_PLACE_SCANNED, PICK_PLACE_ALL_BINNED = "S", "A"
PICK_PLACE_ALL_BUT = {colour: f"N_{colour}" for colour in pick_place.COLOURS}
PICK_PLACE_BINNED = {colour: f"binned_{colour}" for colour in pick_place.COLOURS}
CLEANUP_COLOUR_OF = {**{p: c for c, p in CLEANUP_ROOM_PROPOSITIONS.items()},
                     **{p: c for c, p in CLEANUP_CHAIR_PROPOSITIONS.items()}}
"""A Cleanup proposition -> the colour of the room it names (``R`` and ``chair_in_red`` -> ``red``)."""
