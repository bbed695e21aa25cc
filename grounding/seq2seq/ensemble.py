"""Several translators voting, and colour-expanded training folds: the two cheap ways past one model.

- :class:`TranslatorVote`: ``members`` translators trained with different
  seeds each translate a command; the formula most of them give wins, ties
  going to the larger summed decoder probability (a plurality vote over
  whole formulas, as an ensemble of sequence models is usually combined
  when their decoders are not run in lockstep).
- :func:`expanded_training_pairs`: the colour substitution of Gopalan et al.
  (RSS 2018; :func:`..ltl_corpus_gen.expand_colours`) applied to a training
  fold only, over the colours whose propositions the fold's formulas use,
  so test commands never leak in and no colour the corpus lacks appears.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import Sequence

from ..ltl_corpus_gen import COLOUR_PROPOSITIONS, expand_colours


@dataclass
class TranslatorVote:
    """A plurality vote of trained :class:`.translator.LtlTranslator` members."""

    members: Sequence

    @property
    def declared(self) -> tuple[str, ...]:
        return self.members[0].declared

    @property
    def epochs_used(self) -> int:
        """The members' largest number of epochs kept."""
        return max(m.epochs_used for m in self.members)

    def translate_scored(self, commands: Sequence[str], constrained: bool = True) -> list[tuple[str, float]]:
        """The winning formula of every command and its members' mean probability of it."""
        outputs = [m.translate_scored(commands, constrained) for m in self.members]
        out = []
        for votes in zip(*outputs):
            tally: dict[str, list[float]] = defaultdict(list)
            for formula, probability in votes:
                tally[formula].append(probability)
            best = max(tally, key=lambda f: (len(tally[f]), sum(tally[f])))
            out.append((best, sum(tally[best]) / len(self.members)))
        return out

    def translate(self, commands: Sequence[str], constrained: bool = True) -> list[str]:
        return [formula for formula, _ in self.translate_scored(commands, constrained)]


def colour_map(formulas: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """Colour word -> propositions, for the colours of the one known domain all of whose colour
    propositions the formulas use (empty when no domain fits)."""
    used = {t for f in formulas for t in f.split()}
    for colours in COLOUR_PROPOSITIONS.values():
        present = {c: names for c, names in colours.items() if set(names) & used}
        if len(present) >= 2:
            return present
    return {}


def expanded_training_pairs(commands: Sequence[str], formulas: Sequence[str], per_pair: int,
                            seed: int = 0) -> tuple[list[str], list[str]]:
    """The training pairs with up to ``per_pair`` colour variants each (the originals first among them);
    unchanged when ``per_pair`` is 1 or no colour propositions are found."""
    colours = colour_map(formulas)
    if per_pair <= 1 or len(colours) < 2:
        return list(commands), list(formulas)
    pairs = expand_colours(zip(commands, formulas), colours, per_pair, seed)
    return [c for c, _ in pairs], [f for _, f in pairs]
