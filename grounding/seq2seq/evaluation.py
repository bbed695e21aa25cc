"""Cross-validated exact-match accuracy of the LTL translator (Gopalan et al. RSS 2018, dissertation ch. 5).

``runs`` times, the corpus is shuffled with its own seed and cut into
``folds`` parts; each part is translated by a model trained on the others.
A prediction is correct when the whole formula equals the reference token
for token; it is invalid when it does not parse as a prefix formula.
Both greedy (published) and grammar-constrained decoding are scored on the
same trained models.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from ..corpus import Example, load_parallel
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
        return {"accuracy_mean": float(accuracies.mean()), "accuracy_std": float(accuracies.std()),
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


def cross_validate(commands: Sequence[str], formulas: Sequence[str], folds: int = 5, runs: int = 3,
                   attention: str = "none", training: TrainingConfig = TrainingConfig(), seed: int = 0,
                   on_fold: Optional[Callable[[FoldResult, "CrossValidation"], None]] = None,
                   **fit_options) -> CrossValidation:
    """Train and test ``folds`` x ``runs`` models; run ``r`` shuffles with ``seed + r``.

    Fold ``f`` of run ``r`` trains with seed ``training.seed + 1000 r + f``,
    so the whole experiment is fixed by ``seed`` and ``training.seed``.
    """
    if len(commands) != len(formulas):
        raise ValueError(f"{len(commands)} commands but {len(formulas)} formulas")
    if runs < 1:
        raise ValueError(f"runs must be at least 1, got {runs}")
    result = CrossValidation(tuple(formulas))
    for run in range(runs):
        parts = fold_indices(len(commands), folds, seed + run)
        for fold, test in enumerate(parts):
            train = np.concatenate([p for i, p in enumerate(parts) if i != fold])
            config = TrainingConfig(**{**training.to_dict(), "seed": training.seed + 1000 * run + fold})
            start, cpu_start = time.perf_counter(), time.process_time()
            translator = LtlTranslator.fit([commands[i] for i in train], [formulas[i] for i in train],
                                           attention=attention, training=config, **fit_options)
            seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - cpu_start
            test_commands = [commands[i] for i in test]
            predictions = {d: tuple(translator.translate(test_commands, constrained=d == "constrained"))
                           for d in DECODINGS}
            outcome = FoldResult(run, fold, tuple(int(i) for i in test), predictions, seconds, cpu_seconds,
                                 translator.declared, translator.epochs_used)
            result.folds.append(outcome)
            if on_fold is not None:
                on_fold(outcome, result)
    return result
