"""Typos and dropped words for generated commands, at the rates and of the kinds a crowd shows.

Works on the words of a command being built (:class:`..ltl_spans.Token`),
so a misspelt word stays inside its referring expression's span. Each word
of three letters or more is misspelt with probability
``rates.out_of_dictionary`` (the measured share of words outside a
dictionary), by one of the slips of ``rates.typo_kinds``: two letters
swapped, a letter dropped, doubled, inserted or replaced by a neighbouring
key, or the word joined to the next one ("goto"); "other" slips are made as
a replaced key. A preposition after a verb of motion ("go to the red room")
is dropped at ``rates.missing_preposition``.
"""

from __future__ import annotations

import numpy as np

from ..ltl_spans import Token
from .crowd_rates import CrowdRates

_ROWS = ("qwertyuiop", "asdfghjkl", "zxcvbnm")
NEIGHBOUR_KEYS = {
    ch: "".join(_ROWS[r2][c2] for r2 in range(max(0, r - 1), min(3, r + 2))
                for c2 in range(max(0, c - 1), c + 2) if c2 < len(_ROWS[r2]) and (r2, c2) != (r, c))
    for r, row in enumerate(_ROWS) for c, ch in enumerate(row)
}
"""Each letter's neighbours on a QWERTY keyboard: the key a slipping finger hits instead."""
_MOTIONS = frozenset(("go", "move", "head", "walk", "come", "return", "run", "proceed"))
_PREPOSITIONS = frozenset(("to", "into"))


def misspell(rng: np.random.Generator, word: str, kind: str) -> str:
    """``word`` with one slip of ``kind`` (swap, drop, double, insert, substitute or other)."""
    i = int(rng.integers(len(word)))
    if kind == "swap":
        i = min(i, len(word) - 2)
        return word[:i] + word[i + 1] + word[i] + word[i + 2:]
    if kind == "drop":
        return word[:i] + word[i + 1:]
    if kind == "double":
        return word[:i] + word[i] + word[i:]
    near = NEIGHBOUR_KEYS.get(word[i], "e")
    key = near[int(rng.integers(len(near)))]
    if kind == "insert":
        return word[:i] + key + word[i:]
    return word[:i] + key + word[i + 1:]


def corrupt(rng: np.random.Generator, words: list[Token], rates: CrowdRates) -> list[Token]:
    """The words with typos and dropped prepositions at ``rates``; spans follow their words."""
    kinds = [k for k, _ in rates.typo_kinds]
    weights = np.array([w for _, w in rates.typo_kinds], dtype=float)
    out: list[Token] = []
    i = 0
    while i < len(words):
        word = words[i]
        if (word.text in _PREPOSITIONS and out and out[-1].text in _MOTIONS
                and rng.random() < rates.missing_preposition):
            i += 1
            continue
        if len(word.text) >= 3 and word.text.isalpha() and kinds and rng.random() < rates.out_of_dictionary:
            kind = kinds[int(rng.choice(len(kinds), p=weights / weights.sum()))]
            nxt = words[i + 1] if i + 1 < len(words) else None
            if kind == "join":
                if nxt is not None and nxt.text.isalpha() and nxt.referent == word.referent:
                    out.append(Token(word.text + nxt.text, word.referent))
                    i += 2
                    continue
                kind = "drop"
            word = Token(misspell(rng, word.text, kind), word.referent)
        out.append(word)
        i += 1
    return out
