"""The colour-substitution expansion of Gopalan et al. (RSS 2018) for any command-formula corpus."""

from __future__ import annotations

import itertools
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..seq2seq.vocabulary import tokenize_command


def expand_colours(pairs: Iterable[tuple[str, str]], colour_propositions: Mapping[str, Sequence[str]],
                   per_pair: int | None = None, seed: int = 0) -> list[tuple[str, str]]:
    """The colour-substitution expansion of Gopalan et al. (RSS 2018) for any corpus.

    ``colour_propositions`` maps each colour word to the propositions that
    name it, in the same order for every colour (``red: (R, chair_in_red)``).
    For every permutation of the colours, each command's colour words and
    each formula's colour propositions are swapped together; duplicates are
    dropped and each original pair comes first among its variants. A
    permutation that would move a colour the formula names but the command
    does not (real commands often leave the room unsaid: "go down four
    left five") is skipped: it would pair the same words with another
    formula. ``per_pair`` keeps at most that many variants per pair (the original and
    a seeded random choice of the others).
    """
    colours = list(colour_propositions)
    names = {c: tuple(colour_propositions[c]) for c in colours}
    if len({len(n) for n in names.values()}) > 1:
        raise ValueError(f"every colour needs as many propositions: {names}")
    flat = [p for n in names.values() for p in n]
    if len(set(flat)) != len(flat):
        raise ValueError(f"two colours share a proposition in {names}")
    if per_pair is not None and per_pair < 1:
        raise ValueError(f"per_pair must be at least 1, got {per_pair}")
    swaps = []
    for permutation in itertools.permutations(colours):
        words = dict(zip(colours, permutation))
        swaps.append((words, {p: q for c in colours for p, q in zip(names[c], names[words[c]])}))
    colour_of = {p: c for c in colours for p in names[c]}
    rng = np.random.default_rng(seed)
    out: list[tuple[str, str]] = []
    for command, formula in pairs:
        original = tokenize_command(command)
        variants: dict[tuple[str, str], None] = {(command, formula): None}
        unsaid = {colour_of[t] for t in formula.split() if t in colour_of} - set(original)
        for words, propositions in swaps:
            if any(words[c] != c for c in unsaid):
                continue
            swapped = [words.get(w, w) for w in original]
            text = command if swapped == original else " ".join(swapped)
            variants.setdefault((text, " ".join(propositions.get(t, t) for t in formula.split())), None)
        found = list(variants)
        if per_pair is not None and len(found) > per_pair:
            keep = rng.choice(np.arange(1, len(found)), size=per_pair - 1, replace=False)
            found = [found[0]] + [found[i] for i in sorted(keep)]
        out.extend(found)
    return out
