"""The semantic parser: a factored lexicon, a weight vector and its settings; commands to ranked parses.

Williams et al. (ICRA 2018; dissertation 6.2): a weighted linear CCG
(:mod:`.chart`) over the lexicon of :mod:`.lexicon`, parsed with a beam of
150 at test time (75 while generating lexical entries). A parse's logical
form is a goal condition of :mod:`groundplan.planning.logical_eval`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from .chart import ROOT_SHIFTS, SHIFT, SKIP, ChartResult, parse, tokenize
from .lexicon import SEED, Lexicon


@dataclass(frozen=True)
class ParserSettings:
    """The learner's and parser's settings (published values where the paper gives them)."""

    epochs: int = 15
    beam: int = 150
    genlex_beam: int = 75
    max_ngram: int = 2
    max_words: int = 12
    """Longer commands are left out of training (CKY is cubic in the length; 20 of the 407 are longer); they are
    still parsed at test time."""
    margin: float = 1.0
    skip_weight: float = -1.0
    seed_weight: float = 0.5
    shift_weight: float = -0.5
    root_shift_weight: float = -1.0
    """A verbless goal costs as much as a skipped word (the verb it lacks)."""
    seed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "ParserSettings":
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown parser settings {sorted(unknown)}")
        return cls(**data)


@dataclass
class ParserModel:
    lexicon: Lexicon
    weights: dict[str, float]
    settings: ParserSettings = field(default_factory=ParserSettings)

    @classmethod
    def initial(cls, settings: ParserSettings) -> "ParserModel":
        """The seed lexicon; seed lexemes start at ``seed_weight``, a skipped word costs ``skip_weight``."""
        weights = {SKIP: settings.skip_weight, SHIFT: settings.shift_weight,
                   **{f: settings.root_shift_weight for f in ROOT_SHIFTS}}
        for lexeme in SEED:
            weights[f"lexeme|{' '.join(lexeme.words)}|{','.join(lexeme.constants)}"] = settings.seed_weight
        return cls(Lexicon(SEED), weights, settings)

    def parse_words(self, words: tuple[str, ...], beam: int | None = None, extra=None,
                    base: ChartResult | None = None) -> ChartResult:
        return parse(words, self.lexicon.spans(words), self.weights, beam or self.settings.beam, extra, base)

    def parse(self, text: str, beam: int | None = None) -> ChartResult:
        """The ranked parses of ``text`` (best first), or the closest partial parses when there is none."""
        return self.parse_words(tokenize(text), beam)
