"""Cross-validated exact-match accuracy of the LTL translator (Gopalan et al. RSS 2018, dissertation ch. 5).

``runs`` times, the corpus is shuffled with its own seed and cut into
``folds`` parts; each part is translated by a model trained on the others.
A prediction is correct when the whole formula equals the reference token
for token; it is invalid when it does not parse as a prefix formula.
Both greedy (published) and grammar-constrained decoding are scored on the
same trained models, by exact match and by equivalence up to operand order
(:mod:`.canonical`). A fold's model may be a vote of several seeds and
train on colour-expanded pairs (:mod:`.ensemble`); :func:`validate` scores
such a choice on a held-out share of one training fold, never a test fold.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np
import torch

from ...sweep import collect_sweep
from ..corpus import Example, load_parallel
from .canonical import equivalent
from ..span_tagger import SpanTagger
from .ensemble import TranslatorVote, expanded_training_pairs
from .lifted import LiftedTranslator
from .propositions import check_label, is_valid, sidecar_propositions
from .training import TrainingConfig
from .translator import LtlTranslator

DECODINGS = ("constrained", "greedy")


def corpus_propositions(path: str | Path, given: Sequence[str] = ()) -> tuple[str, ...]:
    """The corpus's declared propositions: ``given`` (``--propositions``) and its ``NAME.props`` sidecars."""
    return tuple(dict.fromkeys((*given, *sidecar_propositions(path))))


def load_ltl_corpus(path: str | Path, propositions: Sequence[str] = ()) -> list[Example]:
    """The parallel corpus at ``path`` (DESIGN.md formats) whose labels are prefix formulas, with
    ``propositions`` and the corpus's sidecar names declared (:func:`corpus_propositions`).

    A label that does not parse is reported with its file, line, the
    parser's message and, when declaring operator letters as propositions
    would make it parse, that fix.
    """
    declared = corpus_propositions(path, propositions)
    examples = load_parallel(path)
    for example in examples:
        check_label(example.label, example.where, declared)
    return examples


def is_valid_formula(text: str, declared: Sequence[str] = ()) -> bool:
    """Whether ``text`` parses as one prefix formula (``declared`` names read as propositions)."""
    return is_valid(text, declared)


@dataclass(frozen=True)
class FoldResult:
    """One trained model's test predictions under both decodings."""

    run: int
    fold: int
    test_indices: tuple[int, ...]
    predictions: dict[str, tuple[str, ...]]
    train_seconds: float
    train_cpu_seconds: float
    declared: tuple[str, ...] = ()
    epochs_used: int = 0

    def accuracy(self, references: Sequence[str], decoding: str) -> float:
        return float(np.mean([p == references[i] for p, i in zip(self.predictions[decoding], self.test_indices)]))

    def equivalent_accuracy(self, references: Sequence[str], decoding: str) -> float:
        """Accuracy with formulas equal up to operand order counted right (:func:`.canonical.equivalent`)."""
        return float(np.mean([equivalent(references[i], p, self.declared)
                              for p, i in zip(self.predictions[decoding], self.test_indices)]))

    def invalid_rate(self, decoding: str) -> float:
        return float(np.mean([not is_valid_formula(p, self.declared) for p in self.predictions[decoding]]))


@dataclass
class CrossValidation:
    """Every fold of every run, and summaries per decoding."""

    references: tuple[str, ...]
    folds: list[FoldResult] = field(default_factory=list)

    def accuracies(self, decoding: str) -> np.ndarray:
        return np.array([f.accuracy(self.references, decoding) for f in self.folds])

    def summary(self, decoding: str) -> dict:
        accuracies = self.accuracies(decoding)
        equivalents = np.array([f.equivalent_accuracy(self.references, decoding) for f in self.folds])
        return {"accuracy_mean": float(accuracies.mean()), "accuracy_std": float(accuracies.std()),
                "equivalent_mean": float(equivalents.mean()), "equivalent_std": float(equivalents.std()),
                "invalid_rate": float(np.mean([f.invalid_rate(decoding) for f in self.folds])),
                "fold_accuracies": accuracies.tolist(), "epochs_used": [f.epochs_used for f in self.folds]}

    def predictions(self, decoding: str) -> list[tuple[int, str]]:
        """(corpus index, prediction) over all folds and runs."""
        return [(i, p) for f in self.folds for i, p in zip(f.test_indices, f.predictions[decoding])]


def fold_indices(count: int, folds: int, seed: int) -> list[np.ndarray]:
    """A seeded shuffle of ``range(count)`` cut into ``folds`` near-equal parts."""
    if not 2 <= folds <= count:
        raise ValueError(f"need 2 <= folds <= corpus size ({count}), got {folds} folds")
    return np.array_split(np.random.default_rng(seed).permutation(count), folds)


def fit_and_predict(commands: Sequence[str], formulas: Sequence[str], train: Sequence[int], test: Sequence[int],
                    attention: str, config: TrainingConfig, members: int = 1, expand: int = 1,
                    run: int = 0, fold: int = 0, tagger: Optional[SpanTagger] = None, **fit_options) -> FoldResult:
    """Train on rows ``train`` (colour-expanded to ``expand`` variants a pair; ``members`` seeds voting,
    member ``m`` seeded ``config.seed + 100 m``; lifted by ``tagger``'s spans when given, :mod:`.lifted`) and
    translate rows ``test`` under both decodings."""
    start, cpu_start = time.perf_counter(), time.process_time()
    train_commands, train_formulas = expanded_training_pairs([commands[i] for i in train],
                                                             [formulas[i] for i in train], expand, config.seed)

    def member(m: int):
        training = TrainingConfig(**{**config.to_dict(), "seed": config.seed + 100 * m})

        def fit(c: Sequence[str], f: Sequence[str]) -> LtlTranslator:
            return LtlTranslator.fit(c, f, attention=attention, training=training, **fit_options)

        return fit(train_commands, train_formulas) if tagger is None else \
            LiftedTranslator.fit(train_commands, train_formulas, tagger, fit)

    fitted = [member(m) for m in range(members)]
    translator = fitted[0] if members == 1 else TranslatorVote(fitted)
    seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - cpu_start
    test_commands = [commands[i] for i in test]
    predictions = {d: tuple(translator.translate(test_commands, constrained=d == "constrained")) for d in DECODINGS}
    return FoldResult(run, fold, tuple(int(i) for i in test), predictions, seconds, cpu_seconds,
                      translator.declared, translator.epochs_used)


class CrossValidationInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`cross_validate`: ``partial`` holds the folds that finished, of ``jobs``."""

    def __init__(self, partial: CrossValidation, jobs: int):
        super().__init__(f"interrupted after {len(partial.folds)} of {jobs} folds")
        self.partial, self.jobs = partial, jobs


def fold_job(job: tuple) -> FoldResult:
    """A sweep's unit of work, ``(threads, fit_and_predict's arguments, fit options)``: one model trained and
    its test rows translated (torch held to the job's threads)."""
    threads, args, fit_options = job
    if threads is not None:
        torch.set_num_threads(threads)
    return fit_and_predict(*args, **fit_options)


def cross_validate(commands: Sequence[str], formulas: Sequence[str], folds: int = 5, runs: int = 3,
                   attention: str = "none", training: TrainingConfig = TrainingConfig(), seed: int = 0,
                   on_fold: Optional[Callable[[FoldResult, "CrossValidation"], None]] = None,
                   members: int = 1, expand: int = 1, workers: int = 1, backend: str = "local",
                   address: str | None = None, threads: int | None = None, **fit_options) -> CrossValidation:
    """Train and test ``folds`` x ``runs`` models; run ``r`` shuffles with ``seed + r``.

    Fold ``f`` of run ``r`` trains with seed ``training.seed + 1000 r + f``,
    so the whole experiment is fixed by ``seed`` and ``training.seed``
    (``members`` and ``expand``: :func:`fit_and_predict`), whichever
    ``workers``, ``backend`` and ``address`` run the folds
    (:func:`groundplan.sweep.run_sweep`; ``threads``: torch threads in each).
    ``on_fold`` sees folds as they finish; ``folds`` are kept in (run, fold)
    order. Ctrl-C raises :class:`CrossValidationInterrupted` with those done.
    """
    if len(commands) != len(formulas):
        raise ValueError(f"{len(commands)} commands but {len(formulas)} formulas")
    if runs < 1:
        raise ValueError(f"runs must be at least 1, got {runs}")
    jobs = []
    for run in range(runs):
        parts = fold_indices(len(commands), folds, seed + run)
        for fold, test in enumerate(parts):
            train = np.concatenate([p for i, p in enumerate(parts) if i != fold])
            config = TrainingConfig(**{**training.to_dict(), "seed": training.seed + 1000 * run + fold})
            jobs.append((threads, (tuple(commands), tuple(formulas), train, test, attention, config, members,
                                   expand, run, fold), fit_options))
    result = CrossValidation(tuple(formulas))

    def finished(_index: int, outcome) -> None:
        result.folds.append(outcome)
        if on_fold is not None:
            on_fold(outcome, result)

    _done, stopped = collect_sweep(fold_job, jobs, workers, backend, address, finished)
    result.folds.sort(key=lambda f: (f.run, f.fold))
    if stopped:
        raise CrossValidationInterrupted(result, len(jobs))
    return result


def validation_rows(count: int, folds: int, seed: int, share: float) -> tuple[np.ndarray, np.ndarray]:
    """(rows to train, rows held out): fold 1's training part of the run seeded ``seed``, split by ``share``
    (seeded too). The test fold is never among them."""
    if not 0.0 < share < 1.0:
        raise ValueError(f"the held-out share must lie in (0, 1), got {share}")
    parts = fold_indices(count, folds, seed)
    train = np.random.default_rng([seed, 2]).permutation(np.concatenate(parts[1:]))
    held = max(1, int(round(share * len(train))))
    return np.sort(train[held:]), np.sort(train[:held])


def validate(commands: Sequence[str], formulas: Sequence[str], folds: int = 5, share: float = 0.2,
             attention: str = "none", training: TrainingConfig = TrainingConfig(), seed: int = 0,
             members: int = 1, expand: int = 1, **fit_options) -> CrossValidation:
    """One model trained on :func:`validation_rows` and scored on the held-out rows: how settings are chosen
    without looking at any test fold."""
    train, held = validation_rows(len(commands), folds, seed, share)
    result = CrossValidation(tuple(formulas))
    result.folds.append(fit_and_predict(commands, formulas, train, held, attention, training, members, expand,
                                        **fit_options))
    return result
