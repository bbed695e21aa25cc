"""Precision, recall and F1 of a parser on held-out commands, and cross-validation grouped by pair set.

Williams et al. (ICRA 2018; dissertation table 6.2): a test command counts
as correct when its top parse validates on all of its state pairs;
precision is over the commands that got a parse, recall over all of them.
Errors are split three ways: no parse, a top parse that does not validate
with no valid parse in the beam, and a valid parse ranked below an invalid
one (a ranking error the weights could fix). Training may use fewer pairs
per command (``pairs``, table 6.2's ablation); testing always uses all.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from typing import Callable

from ...planning.logical_eval import validates
from .corpus import Example, grouped_folds
from .learning import train
from .model import ParserModel, ParserSettings

NO_PARSE, TOP_INVALID, VALID_BELOW = "no_parse", "top_invalid", "valid_below_invalid"


@dataclass
class Scores:
    correct: int = 0
    parsed: int = 0
    total: int = 0
    failures: dict[str, int] = field(default_factory=lambda: {NO_PARSE: 0, TOP_INVALID: 0, VALID_BELOW: 0})
    parse_s: list[float] = field(default_factory=list)

    @property
    def precision(self) -> float:
        return self.correct / self.parsed if self.parsed else 0.0

    @property
    def recall(self) -> float:
        return self.correct / self.total if self.total else 0.0

    @property
    def f1(self) -> float:
        p, r = self.precision, self.recall
        return 2 * p * r / (p + r) if p + r else 0.0

    def add(self, other: "Scores") -> None:
        self.correct += other.correct
        self.parsed += other.parsed
        self.total += other.total
        for k, v in other.failures.items():
            self.failures[k] += v
        self.parse_s.extend(other.parse_s)

    def to_dict(self) -> dict:
        return {"precision": self.precision, "recall": self.recall, "f1": self.f1, "correct": self.correct,
                "parsed": self.parsed, "total": self.total, "failures": dict(self.failures),
                "parse_median_s": statistics.median(self.parse_s) if self.parse_s else None}


def score(model: ParserModel, examples: list[Example]) -> Scores:
    """Parse each command (beam ``model.settings.beam``) and check its top parse on all its pairs."""
    out = Scores(total=len(examples))
    for ex in examples:
        t0 = time.perf_counter()
        parses = model.parse_words(ex.words).parses
        out.parse_s.append(time.perf_counter() - t0)
        if not parses:
            out.failures[NO_PARSE] += 1
            continue
        out.parsed += 1
        if validates(parses[0].semantics, ex.models):
            out.correct += 1
        elif any(validates(p.semantics, ex.models) for p in parses[1:]):
            out.failures[VALID_BELOW] += 1
        else:
            out.failures[TOP_INVALID] += 1
    return out


@dataclass
class CrossValidation:
    overall: Scores
    folds: list[dict]
    wall_s: float


def cross_validate(examples: list[Example], k: int, settings: ParserSettings = ParserSettings(), pairs: int = 3,
                   seed: int = 0, progress: Callable[[str], None] | None = None) -> CrossValidation:
    """``k``-fold cross-validation grouped by set of state pairs, training with ``pairs`` pairs per command."""
    start = time.perf_counter()
    overall, folds = Scores(), []
    for f, test_idx in enumerate(grouped_folds(examples, k, seed)):
        held = set(test_idx)
        train_set = [examples[i].with_pairs(pairs) for i in range(len(examples)) if i not in held]
        model, log = train(train_set, settings)
        s = score(model, [examples[i] for i in test_idx])
        overall.add(s)
        folds.append({"fold": f + 1, "train": len(train_set), "test": len(test_idx), **s.to_dict(),
                      "train_s": log.wall_s, "lexicon": len(model.lexicon)})
        if progress is not None:
            progress(f"fold {f + 1}/{k}: F1 {s.f1:.3f} (P {s.precision:.3f}, R {s.recall:.3f}), "
                     f"trained in {log.wall_s:.1f} s")
    return CrossValidation(overall, folds, time.perf_counter() - start)
