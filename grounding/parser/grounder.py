"""The semantic parser as a grounder: a command to a logical goal condition, with its k best parses.

Williams et al. (ICRA 2018; dissertation ch. 6): the top parse's logical
form is the :class:`~groundplan.planning.task_spec.LogicalGoalSpec`; its
probability is the top parse's share of the beam under a softmax of the
scores. Given a world (an OO-MDP state), the form's references are resolved
there for display (:func:`groundplan.planning.logical_eval.resolve`). A
command with no parse raises :class:`NoParseError` carrying the closest
partial parses (the best items over the longest spans that have any).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...planning.logical_eval import StateModel, resolve
from ...planning.logical_form import to_text
from ...planning.oomdp import OOState
from ...planning.task_spec import LogicalGoalSpec
from ..result import DEFAULT_THRESHOLD, Grounding
from .categories import category_text
from .chart import tokenize
from .model import ParserModel

KIND = "parser"


class NoParseError(ValueError):
    """No parse of the command; ``partial`` holds the closest partial parses as (words, category, form)."""

    def __init__(self, text: str, partial: list[tuple[str, str, str]]):
        self.text, self.partial = text, partial
        shown = "; ".join(f"{w!r}: {c} : {f}" for w, c, f in partial) or "none (no word is in the lexicon)"
        super().__init__(f"no parse of {text!r}; closest partial parses: {shown}")


@dataclass(frozen=True)
class LogicalGrounding(Grounding):
    """A parser's grounding: ``spec`` is the top parse's :class:`LogicalGoalSpec`; ``parses`` the k best
    (score, probability, form text); ``resolved`` the form with its references resolved in the world asked
    about (None without one, ``resolve_error`` when a reference names no object or several)."""

    parses: tuple[tuple[float, float, str], ...]
    resolved: str | None
    resolve_error: str | None

    def rows(self) -> list[tuple[str, str]]:
        rows = [("command", repr(self.text))]
        rows += [(f"parse {i + 1}", f"{score:+.2f}  p = {p:.3f}  {form}") for i, (score, p, form) in
                 enumerate(self.parses)]
        rows.append(("logical form", str(self.spec)))
        if self.resolved is not None or self.resolve_error is not None:
            rows.append(("goal", self.resolved if self.resolved is not None else f"unresolved: {self.resolve_error}"))
        rows.append(("probability", f"{self.probability:.3f}"))
        return rows


@dataclass
class ParserGrounder:
    """A trained parser (:mod:`.model`) as a grounder; ``k`` parses are reported."""

    model: ParserModel
    threshold: float = DEFAULT_THRESHOLD
    k: int = 5
    kind = KIND

    def ground(self, text: str, world: OOState | None = None) -> LogicalGrounding:
        words = tokenize(text)
        result = self.model.parse_words(words)
        if not result.parses:
            partial = [(" ".join(words[i:j]), category_text(item.category), to_text(item.semantics))
                       for (i, j), item in result.partial]
            raise NoParseError(text, partial)
        top = result.parses[0].score
        z = sum(math.exp(p.score - top) for p in result.parses)
        parses = tuple((p.score, math.exp(p.score - top) / z, to_text(p.semantics)) for p in result.parses[:self.k])
        known = {w for lexeme in self.model.lexicon.lexemes() for w in lexeme.words}
        known_share = sum(w in known for w in words) / len(words)
        form = result.parses[0].semantics
        resolved = error = None
        if world is not None:
            grounded = resolve(form, StateModel(world))
            if grounded is None:
                error = "a reference names no object of the world, or several"
            else:
                resolved = to_text(grounded)
        return LogicalGrounding(text, LogicalGoalSpec(form), parses[0][1], known_share, self.threshold, parses,
                                resolved, error)
