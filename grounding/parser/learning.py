"""Weakly supervised learning: GENLEX and the validation-driven perceptron (Artzi and Zettlemoyer, TACL 2013).

Williams et al. (ICRA 2018; dissertation 6.2) learn the parser from state
pairs alone. A parse is *valid* for a command when its goal condition is
false in every start state and true in every end state of its pairs
(:func:`groundplan.planning.logical_eval.validates`), or, in the
planning-based baseline, when planning for it reproduces the end states
(:mod:`.planning_validation`). For each epoch and each command (in a seeded
order):

1. lexical generation: when the current lexicon gives the command no valid
   parse (and its n-grams' lexemes changed since GENLEX last found nothing
   for it), each of its n-grams in turn gets every GENLEX candidate lexeme
   (:func:`.lexicon.candidate_lexemes`) and the command is parsed with beam
   ``genlex_beam``; the lexemes of the best-scoring valid parses join the
   lexicon;
2. update: the command is parsed with the lexicon; when an invalid parse
   scores within ``margin`` of the best valid one, the weights move by the
   best valid parse's features minus the best such invalid parse's.

The model keeps the averaged weights (the mean over every command visited).

Commands longer than ``settings.max_words`` are left out. Everything is
deterministic given ``settings.seed``.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ...planning.logical_eval import validates
from ...planning.logical_form import Term
from .chart import Parse
from .corpus import Example
from .lexicon import candidate_lexemes
from .model import ParserModel, ParserSettings

Validator = Callable[[Term, int], bool]
"""``validator(form, example_index) -> valid?`` for the examples being trained on."""
MAX_NEW_PARSES = 4
"""At most this many best valid parses per command give their lexemes to the lexicon (ties are common)."""


def form_validator(examples: list[Example]) -> Validator:
    """Validation by checking the form on the state pairs (Williams et al.), cached per (form, example)."""
    cache: dict[tuple[Term, int], bool] = {}

    def valid(form: Term, index: int) -> bool:
        key = (form, index)
        if key not in cache:
            cache[key] = validates(form, examples[index].models)
        return cache[key]

    return valid


@dataclass
class TrainingLog:
    epochs: list[dict] = field(default_factory=list)
    wall_s: float = 0.0
    cpu_s: float = 0.0
    """CPU time of this process (one thread: the learner is single-threaded)."""
    cut_short: bool = False
    """True when a wall-time cap stopped training before its last epoch."""
    skipped: int = 0
    """Commands left out of training for their length (``settings.max_words``)."""


def _genlex(model: ParserModel, ex: Example, index: int, valid: Validator) -> int:
    """Add the lexemes of the best valid parses found with one n-gram's GENLEX candidates; return how many."""
    settings = model.settings
    best: list[Parse] = []
    base = model.parse_words(ex.words, settings.genlex_beam)
    for span, candidates in candidate_lexemes(ex.words, settings.max_ngram).items():
        result = model.parse_words(ex.words, settings.genlex_beam, {span: candidates}, base)
        for p in result.parses:
            if valid(p.semantics, index):
                if not best or p.score > best[0].score + 1e-9:
                    best = [p]
                elif abs(p.score - best[0].score) <= 1e-9 and len(best) < MAX_NEW_PARSES:
                    best.append(p)
                break  # parses are sorted: the first valid one is this span's best
    added = 0
    for p in best:
        for entry in p.item.entries():
            added += model.lexicon.add(entry.lexeme)
    return added


class _Average:
    """The averaged perceptron (Collins 2002; Freund and Schapire 1999): the returned weights are the mean
    of the weights after every command visited, kept lazily (``w - u / c``), so the last epoch's last few
    updates cannot swing the model."""

    def __init__(self):
        self.steps = 1
        self.scaled: dict[str, float] = {}

    def record(self, feature: str, value: float) -> None:
        self.scaled[feature] = self.scaled.get(feature, 0.0) + self.steps * value

    def averaged(self, weights: dict[str, float]) -> dict[str, float]:
        return {f: w - self.scaled.get(f, 0.0) / self.steps for f, w in weights.items()}


def _update(model: ParserModel, parses: list[Parse], index: int, valid: Validator, average: _Average) -> bool:
    good = [p for p in parses if valid(p.semantics, index)]
    if not good:
        return False
    best = good[0]
    bad = next((p for p in parses if not valid(p.semantics, index)), None)
    if bad is None or bad.score < best.score - model.settings.margin:
        return False
    delta: Counter = best.features()
    delta.subtract(bad.features())
    for feature, value in delta.items():
        if value:
            model.weights[feature] = model.weights.get(feature, 0.0) + value
            average.record(feature, value)
    return True


def train(examples: list[Example], settings: ParserSettings = ParserSettings(), validator: Validator | None = None,
          progress: Callable[[int, int], None] | None = None, wall_cap_s: float | None = None,
          on_epoch: Callable[[dict], None] | None = None) -> tuple[ParserModel, TrainingLog]:
    """Learn a parser from ``examples`` (validated by ``validator``, the form check by default).

    ``progress(done, total)`` is called after each command and
    ``on_epoch(row)`` after each epoch (the row of :attr:`TrainingLog.epochs`);
    ``wall_cap_s`` stops after the command that crosses it (the log says so)."""
    valid = validator or form_validator(examples)
    model = ParserModel.initial(settings)
    rng = np.random.default_rng(settings.seed)
    log = TrainingLog(skipped=sum(len(e.words) > settings.max_words for e in examples))
    start, cpu_start = time.perf_counter(), time.process_time()
    total = settings.epochs * len(examples)
    average = _Average()
    tried: dict[int, frozenset] = {}  # command -> its spans' lexemes when GENLEX last found nothing for it
    for epoch in range(settings.epochs):
        added = updates = parsed_valid = 0
        for step, index in enumerate(rng.permutation(len(examples))):
            ex = examples[int(index)]
            if len(ex.words) > settings.max_words:
                if progress is not None:
                    progress(epoch * len(examples) + step + 1, total)
                continue
            parses = model.parse_words(ex.words, settings.genlex_beam).parses
            known = frozenset(x for v in model.lexicon.spans(ex.words).values() for x in v)
            if (tried.get(int(index)) != known
                    and not any(valid(p.semantics, int(index)) for p in parses)):
                new = _genlex(model, ex, int(index), valid)
                added += new
                if new:
                    parses = model.parse_words(ex.words, settings.genlex_beam).parses
                else:
                    tried[int(index)] = known
            parsed_valid += bool(parses) and valid(parses[0].semantics, int(index))
            updates += _update(model, parses, int(index), valid, average)
            average.steps += 1
            if progress is not None:
                progress(epoch * len(examples) + step + 1, total)
            if wall_cap_s is not None and time.perf_counter() - start > wall_cap_s:
                log.cut_short = True
                break
        log.epochs.append({"epoch": epoch + 1, "lexemes_added": added, "updates": updates,
                           "top_parse_valid": parsed_valid, "lexicon": len(model.lexicon)})
        if on_epoch is not None:
            on_epoch(log.epochs[-1])
        if log.cut_short:
            break
    model.weights = average.averaged(model.weights)
    log.wall_s = time.perf_counter() - start
    log.cpu_s = time.process_time() - cpu_start
    return model, log
