"""The words the LTL generator's templates share, drawn at the rates a crowd uses them.

A :class:`Phrasing` holds the seeded generator and the :class:`.crowd_rates.CrowdRates`
in force; its noun phrases are marked as referring expressions
(:func:`..ltl_spans.mark`): a room by its colour, said with the colour words
the crowd used for it (``pink`` for the red room at the measured share), an
article dropped as often as the crowd drops it; the object by the crowd's
nouns for it (``chair``, ``object``, ``backpack``...), now and then with a
colour adjective that names no room (the chair is yellow in the RSS 2017
world). Clauses are joined with commas and full stops at the measured rates.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..ltl_spans import mark
from .crowd_rates import CrowdRates

GO = (("go to", 12), ("move to", 4), ("head to", 1), ("walk to", 1), ("enter", 1), ("go into", 1),
      ("get to", 1), ("make your way to", 0.3), ("travel to", 0.3), ("proceed to", 0.3), ("navigate to", 0.3),
      ("run to", 0.2), ("reach", 0.3), ("go over to", 0.3), ("return to", 0.5), ("go back to", 0.5))
ROOM_NOUNS = (("room", 16), ("area", 0.3), ("region", 0.2), ("space", 0.2), ("zone", 0.1), ("side", 0.2))
THEN = (("then", 6), ("and then", 4), ("and", 4), ("after that", 1), ("and after that", 0.5), ("next", 0.5),
        ("and next", 0.3), ("afterwards", 0.3), ("then go", 0.2), ("", 2))
OPENERS = ("please", "robot,", "can you", "could you please", "i want you to", "okay robot,", "ok robot,",
           "could you", "you should", "i need you to", "go ahead and", "now", "robot, please", "i would like you to")
ENDINGS = ("please", "now", "thanks", "thank you", "right away", "as soon as you can", "for me", "please robot")
PUSH = (("push", 8), ("move", 3), ("bring", 1.5), ("take", 1), ("get", 1), ("carry", 0.5), ("drag", 0.3),
        ("slide", 0.3), ("return", 0.3), ("put", 0.5))
FETCH = (("get", 3), ("grab", 1.5), ("find", 1), ("locate", 1), ("go to", 2), ("go behind", 1), ("pick up", 0.5),
         ("retrieve", 0.5), ("take", 1))
INTO = (("to", 5), ("into", 4), ("in", 1), ("back to", 1), ("back into", 1), ("over to", 0.3), ("up into", 0.3),
        ("all the way to", 0.2), ("through the door into", 0.5), ("towards", 0.3), ("thru the door to", 0.1))
DOORS = (("the door", 10), ("the doorway", 1.5), ("the open door", 0.8), ("the opening", 0.4),
         ("the connecting door", 0.4), ("the nearest door", 0.3), ("the door below", 0.2), ("the exit", 0.3))
OTHER_DOORS = (("the other door", 5), ("the second door", 1), ("another door", 1), ("the next door", 1),
               ("the other doorway", 0.5), ("the door on the left", 0.3))
THROUGH = (("through", 8), ("thru", 1), ("out through", 0.3), ("across", 0.3))


JOINS_PER_COMMAND = 3
"""About how many clauses a crowd command joins (the median real command has 15 words)."""


def _per_join(share: float) -> float:
    return 1 - (1 - share) ** (1 / JOINS_PER_COMMAND)


def _weighted(rng: np.random.Generator, table: Sequence[tuple[str, float]]) -> str:
    weights = np.array([w for _, w in table], dtype=float)
    return table[int(rng.choice(len(table), p=weights / weights.sum()))][0]


@dataclass
class Phrasing:
    """Seeded word choices at the rates of ``rates``; ``object_colours`` are adjectives said of the object."""

    rng: np.random.Generator
    rates: CrowdRates
    object_colours: tuple[str, ...] = ()
    _colour_words: dict = field(init=False)

    def __post_init__(self) -> None:
        self._colour_words = {c: words for c, words in self.rates.colour_words}

    def pick(self, options: Sequence[str]) -> str:
        return options[int(self.rng.integers(len(options)))]

    def weighted(self, table: Sequence[tuple[str, float]]) -> str:
        return _weighted(self.rng, table)

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def colour_word(self, colour: str) -> str:
        """A word the crowd used for ``colour`` (the colour itself when the rates know no other)."""
        return _weighted(self.rng, self._colour_words.get(colour, ((colour, 1.0),)))

    def room(self, colour: str, article: bool = True) -> str:
        """A marked mention of the ``colour`` room: "the pink room", "red room", "the room that is blue"."""
        word, noun = self.colour_word(colour), self.weighted(ROOM_NOUNS)
        if self.chance(0.04):
            return mark("room", colour, f"the {noun} that is {word}")
        if not article or self.chance(self.rates.room_without_article):
            return mark("room", colour, f"{word} {noun}")
        return mark("room", colour, f"the {word} {noun}")

    def restated(self, colour: str) -> str:
        """A second mention of a room already named: "the pink one", "that room, the red one"."""
        word = self.colour_word(colour)
        return self.pick((mark("room", colour, f"the {word} one"), f"that is {mark('room', colour, f'the {word} one')}",
                          f"i mean {mark('room', colour, f'the {word} room')}", mark("room", colour, f"{word}"),
                          f"yes {mark('room', colour, f'the {word} room')}"))

    def chair(self, article: str | None = None) -> str:
        """A marked mention of the object: "the chair", "the yellow object", "a backpack"."""
        noun = _weighted(self.rng, self.rates.object_words or (("chair", 1.0),))
        if self.object_colours and self.chance(self.rates.coloured_object):
            noun = f"{self.pick(self.object_colours)} {noun}"
        if article is None:
            article = self.weighted((("the", 10), ("", 1), ("that", 0.3), ("a", 0.3), ("this", 0.2)))
        return mark("object", "chair", f"{article} {noun}".strip())

    def go(self) -> str:
        return self.weighted(GO)

    def door(self, other: bool = False) -> str:
        """A doorway, said without a colour: "the doorway", "the open door", "the other door"."""
        return self.weighted(OTHER_DOORS if other else DOORS)

    def through(self) -> str:
        return self.weighted(THROUGH)

    def then(self) -> str:
        """The words between two clauses: a connective, a comma or a full stop, each per join at the rate that
        gives the measured share of commands over :data:`JOINS_PER_COMMAND` joins."""
        if self.chance(_per_join(self.rates.multi_sentence)):
            return "."
        word = self.weighted(THEN)
        return f", {word}".rstrip() if self.chance(_per_join(self.rates.comma)) else word

    def push(self) -> str:
        return self.weighted(PUSH)

    def fetch(self) -> str:
        return self.weighted(FETCH)

    def into(self) -> str:
        return self.weighted(INTO)

    def polite(self, core: str) -> str:
        """``core`` with an opener, an ending or both, at the measured politeness rate."""
        if not self.chance(self.rates.polite):
            return core
        form = int(self.rng.integers(3))
        opener = self.pick(OPENERS) if form != 1 else ""
        ending = self.pick(ENDINGS) if form != 0 else ""
        return " ".join(p for p in (opener, core, ending) if p)
