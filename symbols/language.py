"""Instructions for the corridor behaviours (the Turtlebot's five and the Movo's), in varied phrasings, split into
train and test phrasings.

The published instructions came from one person (dissertation 7.4); these
are generated: templates per behaviour, synonyms (corridor / hallway / hall,
intersection / junction / crossing), word order, filler ("please", "okay
robot"), references to corridor features ("where the corridors cross",
"until the dead end") and typos; turns on the spot said as a rotation
("clockwise", "anticlockwise"), and turns at a junction said without
naming it ("go straight and then turn left", "take the first left"). The
Movo's in-place turns are phrased like the Turtlebot's turns on the spot.
Every distinct phrasing (before typos) is put in the train or the test half
by a seeded shuffle per behaviour, so a translator trained on train
phrasings is measured on phrasings it never saw.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..planning.domains.corridor import ALL_BEHAVIOURS

_HALL = ("corridor", "hallway", "hall", "passage")
_JUNCTION = ("intersection", "junction", "crossing", "crossroads")
_GO = ("go", "drive", "move", "head")
_AHEAD = ("straight", "forward", "ahead")

_VERB = ("turn", "rotate", "swing", "pivot", "spin")
_HERE = ("", " here", " on the spot", " in place", " where you are")
_ROTATION = {"right": ("clockwise",), "left": ("counterclockwise", "anticlockwise")}
_NEXT = ("next", "first", "coming")
_TURN = ("{verb} {side}{here}", "{verb} to the {side}{here}", "{verb} to your {side}{here}",
         "{verb} towards your {side} side{here}", "make a {side} turn{here}", "do a {side} turn{here}",
         "face {side}{here}", "just {verb} {side}{here}", "{verb} {rotation}{here}")
_END = ("{go} {ahead} to the end of the {hall}", "{go} to the end of the {hall}", "{go} {ahead} until the dead end",
        "{go} all the way down the {hall}", "follow the {hall} to its end", "{go} {ahead} until you reach the wall",
        "keep going {ahead} to the end of the {hall}", "{go} down the {hall} until it ends",
        "{go} {ahead} until you cannot go any further", "drive to the dead end of the {hall}",
        "{go} {ahead} past the {junction} to the end of the {hall}", "{go} to the very end of this {hall}")
_AT = ("{go} {ahead} and turn {side} at the {junction}", "{go} to the {junction} and take a {side}",
       "{go} down the {hall} and turn {side} at the {junction}", "at the {junction} turn {side}",
       "turn {side} at the next {junction}", "{go} {ahead} then turn {side} where the {hall}s cross",
       "take the {side} at the {junction}", "{go} {ahead} to the {junction} then go {side}",
       "{go} up the {hall} and take a {side} at the {junction}", "when you reach the {junction} turn {side}",
       "{go} {ahead} and take the {side} branch of the {junction}", "follow the {hall} and turn {side} at the {junction}",
       "{go} {ahead} and then turn {side}", "{go} {ahead}, then make a {side}", "take the {next} {side}",
       "{go} {ahead} and take the {next} {side}")
_TO = ("{go} {ahead} to the {junction}", "{go} to the {junction}", "{go} {ahead} until the {junction}",
       "stop at the {junction}", "{go} down the {hall} to the {junction}", "{go} {ahead} and stop at the {junction}",
       "{go} up to the next {junction}", "{go} {ahead} until you reach the {junction}", "{go} as far as the {junction}",
       "follow the {hall} to the {junction}", "{go} {ahead} to where the {hall}s cross", "{go} to the next {junction} and stop")
_BEFORE = ("", "", "", "please ", "okay robot, ", "robot, ", "now ", "could you ", "i want you to ", "alright, ")
_AFTER = ("", "", "", " please", " now", " for me", " thanks")

TEMPLATES = {"turn_right": (_TURN, "right"), "turn_left": (_TURN, "left"), "corridor_end": (_END, ""),
             "intersection_left": (_AT, "left"), "intersection_right": (_AT, "right"),
             "inplace_left": (_TURN, "left"), "inplace_right": (_TURN, "right"), "intersection": (_TO, "")}


def _fill(template: str, side: str) -> list[str]:
    """Every rendering of ``template`` over the synonym slots it uses (a rotation only for a side that has one)."""
    slots = {"hall": _HALL, "junction": _JUNCTION, "go": _GO, "ahead": _AHEAD, "verb": _VERB, "here": _HERE,
             "rotation": _ROTATION.get(side, ()), "next": _NEXT}
    used = [name for name in slots if "{" + name + "}" in template]
    out = []
    for values in itertools.product(*(slots[name] for name in used)):
        out.append(template.format(side=side, **dict(zip(used, values))))
    return out


def _typo(text: str, rng: np.random.Generator) -> str:
    """One typo in one word of four letters or more: a dropped, doubled or swapped letter."""
    words = text.split(" ")
    long = [i for i, w in enumerate(words) if len(w) >= 4 and w.isalpha()]
    if not long:
        return text
    i = int(rng.choice(long))
    w, k = words[i], int(rng.integers(1, len(words[i]) - 1))
    kind = int(rng.integers(3))
    words[i] = w[:k] + w[k + 1:] if kind == 0 else w[:k] + w[k] + w[k:] if kind == 1 else w[:k - 1] + w[k] + w[k - 1] + w[k + 1:]
    return " ".join(words)


@dataclass(frozen=True)
class InstructionGenerator:
    """Phrasings per behaviour, split by ``seed`` into train and test halves; ``typo_rate`` per drawn phrasing."""

    seed: int = 0
    test_fraction: float = 0.5
    typo_rate: float = 0.15

    @cached_property
    def split(self) -> dict[str, dict[str, tuple[str, ...]]]:
        """behaviour -> {"train": phrasings, "test": phrasings}, disjoint."""
        out = {}
        for index, behaviour in enumerate(ALL_BEHAVIOURS):
            templates, side = TEMPLATES[behaviour]
            pool = sorted({p for t in templates for p in _fill(t, side)})
            order = np.random.default_rng([self.seed, index]).permutation(len(pool))
            cut = int(round(len(pool) * self.test_fraction))
            out[behaviour] = {"test": tuple(pool[i] for i in sorted(order[:cut])),
                              "train": tuple(pool[i] for i in sorted(order[cut:]))}
        return out

    def draw(self, behaviour: str, part: str, rng: np.random.Generator) -> str:
        """One instruction for ``behaviour`` from the ``part`` ("train" or "test") phrasings, with filler and
        maybe a typo."""
        if behaviour not in ALL_BEHAVIOURS:
            raise ValueError(f"{behaviour!r} is none of the behaviours {', '.join(ALL_BEHAVIOURS)}")
        phrasings = self.split[behaviour][part]
        text = _BEFORE[int(rng.integers(len(_BEFORE)))] + phrasings[int(rng.integers(len(phrasings)))]
        text += _AFTER[int(rng.integers(len(_AFTER)))]
        return _typo(text, rng) if rng.random() < self.typo_rate else text

    def draw_distinct(self, behaviour: str, part: str, count: int, rng: np.random.Generator) -> list[str]:
        """``count`` instructions of distinct phrasings (fewer only if the part has fewer)."""
        phrasings = self.split[behaviour][part]
        chosen = rng.choice(len(phrasings), size=min(count, len(phrasings)), replace=False)
        out = []
        for i in chosen:
            text = _BEFORE[int(rng.integers(len(_BEFORE)))] + phrasings[int(i)] + _AFTER[int(rng.integers(len(_AFTER)))]
            out.append(_typo(text, rng) if rng.random() < self.typo_rate else text)
        return out
