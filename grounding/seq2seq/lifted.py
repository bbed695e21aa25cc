"""Lifted translation (Lang2LTL, Liu et al. CoRL 2023): tag, lift, translate, fill, around any translator.

:class:`LiftedTranslator` holds a trained translator of lifted commands
(any model with ``translate_scored``, ``to_payload``, ``declared``,
``epochs_used`` and ``known_fraction``, such as
:class:`.translator.LtlTranslator` under every ``--attention`` and
``--encoder``), the referring-expression tagger
(:class:`..span_tagger.SpanTagger`) and the domain whose propositions it
fills by default. :meth:`LiftedTranslator.fit` tags the training commands,
lifts them and their formulas (:mod:`..lifting`) and hands the lifted pairs
to whatever ``train`` function it is given; translating tags and lifts the
command, translates it and fills the placeholders with the propositions of
the reading domain (the training one, or another: a model trained on
Cleanup World reads pick-and-place commands). A formula that cannot be
filled (a placeholder the command gave no colour for, a role the domain
lacks) is returned lifted with probability 0, so a grounder calls it unsure.

The model file is the inner translator's payload with a ``lifted`` entry:
the tagger's arrays and the default domain (:func:`translator_from_payload`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, Mapping, Optional, Sequence

from ...planning.domains.labelled_scenarios import labelled_scenario
from ..lifting import DomainNaming, FillError, LiftedCommand, domain_of, fill_formula, lift_command, lift_formula
from ..model_file import ModelFileError, read_model_file
from ..span_tagger import SpanTagger
from .translator import LtlTranslator

LIFTED = "lifted"
"""The model-file key of a lifted translator's tagger and domain."""


@dataclass
class LiftedTranslator:
    """A translator of lifted commands, the tagger that lifts them, and the domain it fills in."""

    translator: object
    tagger: SpanTagger
    domain: str

    @classmethod
    def fit(cls, commands: Sequence[str], formulas: Sequence[str], tagger: SpanTagger,
            train: Callable[[list[str], list[str]], object], domain: Optional[str] = None) -> "LiftedTranslator":
        """Lift the pairs with ``tagger``'s spans over ``domain`` (default: the one the formulas use) and train the
        inner translator with ``train(lifted commands, lifted formulas)``."""
        domain = domain or domain_of(formulas)
        naming = DomainNaming.of(domain)
        lifted = lift_all(tagger, commands)
        inner = train([c.text for c in lifted], [lift_formula(f, c.referents, naming) for c, f in zip(lifted, formulas)])
        return cls(inner, tagger, domain)

    def reading(self, domain: str) -> "LiftedTranslator":
        """The same model filling in ``domain``'s propositions."""
        DomainNaming.of(domain)
        return replace(self, domain=domain)

    @property
    def declared(self) -> tuple[str, ...]:
        return self.translator.declared

    @property
    def epochs_used(self) -> int:
        return self.translator.epochs_used

    @property
    def propositions(self) -> tuple[str, ...]:
        """The reading domain's propositions and the inner translator's own (lifted tokens included)."""
        return tuple(dict.fromkeys((*labelled_scenario(self.domain).propositions, *self.translator.propositions)))

    def translate_scored(self, commands: Sequence[str], constrained: bool = True) -> list[tuple[str, float]]:
        """The filled formula of every command and the inner translator's probability (0 when it cannot be filled)."""
        naming = DomainNaming.of(self.domain)
        lifted = lift_all(self.tagger, commands)
        out = []
        for command, (formula, probability) in zip(lifted, self.translator.translate_scored([c.text for c in lifted],
                                                                                             constrained)):
            try:
                out.append((fill_formula(formula, command.referents, naming), probability))
            except FillError:
                out.append((formula, 0.0))
        return out

    def translate(self, commands: Sequence[str], constrained: bool = True) -> list[str]:
        return [formula for formula, _ in self.translate_scored(commands, constrained)]

    def known_fraction(self, command: str) -> float:
        return self.translator.known_fraction(lift_all(self.tagger, [command])[0].text)

    def to_payload(self, corpus: str = "") -> dict:
        return {**self.translator.to_payload(corpus), LIFTED: {"domain": self.domain, "tagger": self.tagger.to_payload()}}


def lift_all(tagger: SpanTagger, commands: Sequence[str]) -> list[LiftedCommand]:
    """Every command lifted by the spans ``tagger`` finds in it."""
    return [lift_command(command, tagger.spans(command)) for command in commands]


Reader = Callable[[Mapping, "str | Path"], object]


def translator_from_payload(payload: Mapping, path: str | Path = "<model>",
                            reader: Reader = LtlTranslator.from_payload) -> object:
    """The translator a checked model-file payload holds: ``reader``'s, wrapped in a :class:`LiftedTranslator` when
    the payload says it is lifted."""
    if LIFTED not in payload:
        return reader(payload, path)
    inner = reader({k: v for k, v in payload.items() if k != LIFTED}, path)
    try:
        lifted = payload[LIFTED]
        tagger, domain = SpanTagger.from_payload(lifted["tagger"]), str(lifted["domain"])
        DomainNaming.of(domain)
    except (KeyError, TypeError, ValueError, AttributeError) as error:
        raise ModelFileError(f"{path}: inconsistent lifted translator ({type(error).__name__}: {error})") from None
    return LiftedTranslator(inner, tagger, domain)


def load_any_translator(path: str | Path) -> object:
    """The translator of a model file, lifted or not (:func:`translator_from_payload`)."""
    return translator_from_payload(read_model_file(path), path)
