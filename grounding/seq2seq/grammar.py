"""Well-formedness of prefix formulas by counting open argument slots.

A prefix formula (``F & B F C``) is read left to right with one open slot at
the start; a token of arity ``a`` fills one slot and opens ``a`` new ones, so
the formula is complete exactly when the count reaches zero, and malformed
if it reaches zero early or never. Grammar-constrained decoding uses the same
count to forbid every token that could not lead to a complete formula within
the remaining length, to forbid the end symbol while slots are open and to
force it once none are (dissertation ch. 5; Gopalan et al. RSS 2018 report
invalid outputs of unconstrained greedy decoding, which this rules out).

Operators and their arities are those of :mod:`groundplan.planning.ltl.formula`;
every other target token is a leaf (a proposition or a constant), and so is a
declared proposition that shares an operator's letter (:mod:`.propositions`).
"""

from __future__ import annotations

from dataclasses import dataclass
import torch

from .vocabulary import EOS_ID, SPECIALS, Vocabulary
from ...planning.ltl.formula import BINARY, UNARY

OPERATOR_ARITY = {**{op: 1 for op in UNARY}, **{op: 2 for op in BINARY}}


@dataclass(frozen=True)
class PrefixGrammar:
    """Arity of every target token: operators from :data:`OPERATOR_ARITY`, propositions (and ``declared``
    names) 0."""

    vocabulary: Vocabulary
    declared: tuple[str, ...] = ()

    def arity(self, token: str) -> int:
        return 0 if token in self.declared else OPERATOR_ARITY.get(token, 0)

    @property
    def propositions(self) -> tuple[str, ...]:
        """The non-operator target tokens: the corpus's propositions."""
        return tuple(t for t in self.vocabulary.tokens[len(SPECIALS):] if self.arity(t) == 0)

    def arities(self) -> torch.Tensor:
        """Per target id: its arity, or -1 for the special tokens (never part of a formula)."""
        values = [-1] * len(SPECIALS) + [self.arity(t) for t in self.vocabulary.tokens[len(SPECIALS):]]
        return torch.tensor(values, dtype=torch.long)

    def allowed(self, open_slots: torch.Tensor, remaining: torch.Tensor, arities: torch.Tensor) -> torch.Tensor:
        """Boolean mask (batch x vocabulary) of the tokens that keep each formula completable.

        ``open_slots`` is the count before this step; ``remaining`` the tokens
        that may still be emitted after this one (not counting the end
        symbol). A formula with no open slot may only end.
        """
        after = open_slots[:, None] - 1 + arities[None, :]
        mask = (arities[None, :] >= 0) & (open_slots[:, None] > 0) & (after <= remaining[:, None])
        mask[:, EOS_ID] = open_slots == 0
        return mask

