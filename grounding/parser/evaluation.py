"""Precision, recall and F1 of a parser on held-out commands, and cross-validation grouped by pair set.

Williams et al. (ICRA 2018; dissertation table 6.2): a test command counts
as correct when its top parse validates on all of its state pairs;
precision is over the commands that got a parse, recall over all of them.
Errors are split three ways: no parse, a top parse that does not validate
with no valid parse in the beam, and a valid parse ranked below an invalid
one (a ranking error the weights could fix). Training may use fewer pairs
per command (``pairs``, table 6.2's ablation) and a share of each fold's
training sets of state pairs (``train_share``, the learning curve of
:mod:`.learning_curve`); testing always uses all.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ...planning.logical_eval import validates
from ...planning.logical_form import to_text
from ...sweep import collect_sweep
from .corpus import Example, grouped_folds
from .learning import train
from .model import ParserModel, ParserSettings

NO_PARSE, TOP_INVALID, VALID_BELOW = "no_parse", "top_invalid", "valid_below_invalid"
CORRECT = "correct"


@dataclass
class Scores:
    correct: int = 0
    parsed: int = 0
    total: int = 0
    failures: dict[str, int] = field(default_factory=lambda: {NO_PARSE: 0, TOP_INVALID: 0, VALID_BELOW: 0})
    parse_s: list[float] = field(default_factory=list)
    outcomes: list[dict] = field(default_factory=list)
    """Per command, in order: its ``text``, its ``outcome`` (``correct`` or a failure kind) and its ``top`` parse's
    logical form (None without a parse); cross-validation adds the ``fold`` (from 1)."""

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
        self.outcomes.extend(other.outcomes)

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
            outcome = NO_PARSE
        elif validates(parses[0].semantics, ex.models):
            outcome = CORRECT
        elif any(validates(p.semantics, ex.models) for p in parses[1:]):
            outcome = VALID_BELOW
        else:
            outcome = TOP_INVALID
        out.parsed += bool(parses)
        out.correct += outcome == CORRECT
        if outcome != CORRECT:
            out.failures[outcome] += 1
        out.outcomes.append({"text": ex.text, "outcome": outcome, "top": to_text(parses[0].semantics) if parses else None})
    return out


@dataclass
class CrossValidation:
    """Scores pooled over the folds that finished, one row per fold (in fold order), and whether Ctrl-C
    stopped the folds first (``interrupted``: the rows are those that finished)."""

    overall: Scores
    folds: list[dict]
    wall_s: float
    interrupted: bool = False


@dataclass(frozen=True)
class FoldJob:
    """Train on ``train`` and score on ``test``: one fold, a job of :func:`groundplan.sweep.run_sweep`."""

    fold: int
    train: tuple[Example, ...]
    test: tuple[Example, ...]
    settings: ParserSettings


def run_fold(job: FoldJob) -> tuple[Scores, float, int]:
    """Worker: the fold's test scores, its training wall time and the size of its learned lexicon."""
    model, log = train(list(job.train), job.settings)
    scores = score(model, list(job.test))
    scores.outcomes = [{"fold": job.fold + 1, **o} for o in scores.outcomes]
    return scores, log.wall_s, len(model.lexicon)


def training_groups(examples: list[Example], indices: list[int], share: float, seed: int, fold: int) -> list[int]:
    """The indices (in order) of the examples whose set of state pairs is in a seeded ``share`` of those of ``indices``.

    One permutation of the distinct pair sets, drawn from ``(seed, fold)``, and its first
    ``max(1, round(share * sets))``: for one fold and seed a smaller share keeps a subset of a larger
    share's sets, and ``share`` 1.0 keeps every index."""
    if not 0.0 < share <= 1.0:
        raise ValueError(f"a training share lies in (0, 1], got {share}")
    keys = sorted({examples[i].pair_key for i in indices})
    order = np.random.default_rng([seed, fold]).permutation(len(keys))
    kept = {keys[j] for j in order[:max(1, round(share * len(keys)))]}
    return [i for i in indices if examples[i].pair_key in kept]


def fold_jobs(examples: list[Example], k: int, settings: ParserSettings = ParserSettings(), pairs: int = 3,
              seed: int = 0, train_share: float = 1.0) -> list[FoldJob]:
    """The ``k`` folds grouped by set of state pairs, each training on ``train_share`` of its training pair sets
    (:func:`training_groups`) with ``pairs`` pairs per command; the test folds do not depend on the share."""
    jobs = []
    for f, test_idx in enumerate(grouped_folds(examples, k, seed)):
        held = set(test_idx)
        kept = training_groups(examples, [i for i in range(len(examples)) if i not in held], train_share, seed, f)
        jobs.append(FoldJob(f, tuple(examples[i].with_pairs(pairs) for i in kept),
                            tuple(examples[i] for i in test_idx), settings))
    return jobs


def pooled(jobs: list[FoldJob], done: dict[int, tuple[Scores, float, int]]) -> tuple[Scores, list[dict]]:
    """Scores pooled over the finished jobs (``done`` by index into ``jobs``) and one row per fold, in fold order."""
    overall, folds = Scores(), []
    for index in sorted(done):
        s, train_s, lexicon = done[index]
        overall.add(s)
        job = jobs[index]
        folds.append({"fold": job.fold + 1, "train": len(job.train), "test": len(job.test), **s.to_dict(),
                      "train_s": train_s, "lexicon": lexicon})
    return overall, folds


def fold_line(job: FoldJob, k: int, result: tuple[Scores, float, int]) -> str:
    """A progress line for one finished fold."""
    s, train_s, _ = result
    return (f"fold {job.fold + 1}/{k}: F1 {s.f1:.3f} (P {s.precision:.3f}, R {s.recall:.3f}), "
            f"trained in {train_s:.1f} s")


def cross_validate(examples: list[Example], k: int, settings: ParserSettings = ParserSettings(), pairs: int = 3,
                   seed: int = 0, progress: Callable[[str], None] | None = None, workers: int = 1,
                   backend: str = "local", address: str | None = None, train_share: float = 1.0) -> CrossValidation:
    """``k``-fold cross-validation grouped by set of state pairs, training with ``pairs`` pairs per command on
    ``train_share`` of each fold's training pair sets (:func:`fold_jobs`; 1.0: all of them).

    Folds are the jobs of :func:`groundplan.sweep.run_sweep` (``workers`` at once, local processes or
    Ray); training is seeded by ``settings``, so the result does not depend on the backend or the number
    of workers. Ctrl-C keeps the folds that finished (``interrupted``)."""
    start = time.perf_counter()
    jobs = fold_jobs(examples, k, settings, pairs, seed, train_share)

    def announce(index: int, result: tuple[Scores, float, int]) -> None:
        if progress is not None:
            progress(fold_line(jobs[index], k, result))

    done, stopped = collect_sweep(run_fold, jobs, workers, backend, address, announce)
    overall, folds = pooled(jobs, done)
    return CrossValidation(overall, folds, time.perf_counter() - start, stopped)
