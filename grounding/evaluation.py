"""Cross-validated evaluation of the grounding models: the two tables of Arumugam et al. (RSS 2017).

1. Level selection and reward grounding accuracy per model under k-fold
   cross validation on all levels at once (a prediction grounds the reward
   when both its level and its lifted goal are right), averaged over runs
   with different fold assignments.
2. Train on one level, evaluate on another: a model trained only on level
   i's commands and label space; on level i itself by k-fold cross
   validation, on level j by grounding j's commands whose goal exists at
   level i (``agentInRegion`` at L1 is ``agentInRoom`` at L0; L0's single
   steps and L1's doorways exist at no other level).

Folds are the jobs of :func:`groundplan.sweep.run_sweep` (local processes
or Ray, each worker one torch thread), placed by index as they finish; run r
draws its folds with ``seed + r`` and every model seed derives from it, so
the same seed gives the same tables on every backend.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ..planning.oomdp import OOState
from ..sweep import collect_sweep
from .classifier_ensemble import ClassifierEnsemble
from .dataset import corpus_world
from .embeddings import SentenceEncoder
from ..planning.domains.cleanup_binding import bind, lift
from .prediction import LiftedExample
from .reward_functions import across_levels
from .training import ENCODER_SUFFIX, split_members, train_classifier
from .vocabulary import LabelSpace


@dataclass
class ModelScores:
    """Accuracies of one model over the runs (each pooled over its folds) and its confusion counts,
    ``{((gold level, gold lifted), (predicted level, predicted lifted)): count}``."""

    name: str
    level_runs: list[float] = field(default_factory=list)
    reward_runs: list[float] = field(default_factory=list)
    confusion: Counter = field(default_factory=Counter)
    mistakes: list[tuple[int, LiftedExample, tuple[int, str]]] = field(default_factory=list)
    """Every wrong prediction: (run, the test example, the predicted (level, lifted goal)), in fold order."""
    train_s: float = 0.0
    train_cpu_s: float = 0.0

    @property
    def level_accuracy(self) -> float:
        return float(np.mean(self.level_runs))

    @property
    def reward_accuracy(self) -> float:
        return float(np.mean(self.reward_runs))

    @property
    def level_std(self) -> float:
        return float(np.std(self.level_runs))

    @property
    def reward_std(self) -> float:
        return float(np.std(self.reward_runs))

    def to_dict(self) -> dict:
        return {"level_accuracy": self.level_accuracy, "level_accuracy_std": self.level_std,
                "reward_accuracy": self.reward_accuracy, "reward_accuracy_std": self.reward_std,
                "level_accuracy_runs": self.level_runs, "reward_accuracy_runs": self.reward_runs,
                "train_wall_s": self.train_s, "train_cpu_s": self.train_cpu_s}


@dataclass(frozen=True)
class Job:
    """Train ``name`` on ``train`` and predict every set in ``tests``."""

    name: str
    train: tuple[LiftedExample, ...]
    tests: tuple[tuple[LiftedExample, ...], ...]
    labels: LabelSpace
    seed: int
    epochs: int | None
    sentence_vectors: tuple[tuple[str, ...], np.ndarray] | None


def run_job(job: Job) -> tuple[dict[str, list[list[tuple[int, str]]]], dict[str, tuple[float, float]]]:
    """Worker: per model name, the predicted (level, lifted goal) per test set and the training wall and CPU time.

    An ensemble ``X*N`` also gives its first member's predictions and times under ``X``: member 0 is the
    model ``X`` trained with the job's seed, so one job fills both rows."""
    import torch

    torch.set_num_threads(1)
    encoder = SentenceEncoder.from_vectors(*job.sentence_vectors) if job.sentence_vectors else None
    single, members = split_members(job.name)
    trained, times = [], []
    for i in range(members):
        t0, c0 = time.perf_counter(), time.process_time()
        trained.append(train_classifier(single, job.train, job.labels, seed=job.seed + i, epochs=job.epochs,
                                        encoder=encoder))
        times.append((time.perf_counter() - t0, time.process_time() - c0))
    models = {job.name: ClassifierEnsemble(trained) if members > 1 else trained[0]}
    spent = {job.name: (sum(w for w, _ in times), sum(c for _, c in times))}
    if members > 1:
        models[single], spent[single] = trained[0], times[0]
    return {name: [[(p.level, p.lifted) for p in model.predict([e.text for e in test])] for test in job.tests]
            for name, model in models.items()}, spent


class EvaluationInterrupted(KeyboardInterrupt):
    """Ctrl-C during an evaluation: ``partial`` is the table over the ``finished`` of ``jobs`` folds that ended."""

    def __init__(self, partial, finished: int, jobs: int):
        super().__init__(f"interrupted after {finished} of {jobs} folds")
        self.partial, self.finished, self.jobs = partial, finished, jobs


def _announcing(on_done: Callable[[Job], None] | None, jobs: list[Job]):
    """``on_done`` as :func:`groundplan.sweep.collect_sweep` calls back (with the job's index and result)."""
    return None if on_done is None else (lambda index, _result: on_done(jobs[index]))


def fold_indices(n: int, folds: int, seed: int) -> list[np.ndarray]:
    """``folds`` disjoint index sets covering ``range(n)``, shuffled by ``seed``."""
    if not 2 <= folds <= n:
        raise ValueError(f"cross validation needs 2 <= folds <= {n} examples, got {folds}")
    perm = np.random.default_rng(seed).permutation(n)
    return [np.sort(perm[k::folds]) for k in range(folds)]


def sentence_vectors_for(names: Sequence[str], examples: Sequence[LiftedExample],
                         encoder: SentenceEncoder | None) -> tuple[tuple[str, ...], np.ndarray] | None:
    """The frozen encoder's vectors for every text, computed once, if any model uses it."""
    if not any(split_members(n)[0].endswith(ENCODER_SUFFIX) for n in names):
        return None
    texts = tuple(sorted({e.text for e in examples}))
    return texts, (encoder or SentenceEncoder()).encode(list(texts))


def trained_models(names: Sequence[str]) -> list[str]:
    """The names of ``names`` that :func:`cross_validate` trains per fold: all but a single model whose
    ensemble (``X*N``) is also named, which trains it as its first member."""
    covered = {split_members(n)[0] for n in names if split_members(n)[1] > 1}
    return [n for n in names if n not in covered]


def label_text(level: int, lifted: str) -> str:
    return f"L{level} {lifted}"


def cross_validate(examples: Sequence[LiftedExample], labels: LabelSpace, names: Sequence[str], folds: int = 10,
                   runs: int = 3, seed: int = 0, epochs: int | None = None, workers: int = 1,
                   encoder: SentenceEncoder | None = None, on_done: Callable[[Job], None] | None = None,
                   backend: str = "local", address: str | None = None) -> dict[str, ModelScores]:
    """Table 1: level selection and reward grounding accuracy of each model (``workers``, ``backend`` and
    ``address`` as :func:`groundplan.sweep.run_sweep` takes them)."""
    vectors = sentence_vectors_for(names, examples, encoder)
    covered = set(names) - set(trained_models(names))
    jobs, where = [], []
    for run in range(runs):
        for k, test_idx in enumerate(fold_indices(len(examples), folds, seed + run)):
            test = set(test_idx.tolist())
            train = tuple(e for i, e in enumerate(examples) if i not in test)
            for name in names:
                if name not in covered:  # an ensemble of it in ``names`` trains it as its first member
                    jobs.append(Job(name, train, (tuple(examples[i] for i in test_idx),), labels,
                                    seed + 1000 * run + k, epochs, vectors))
                    where.append(run)
    scores = {name: ModelScores(name) for name in names}
    hits: dict[tuple[str, int], list[int]] = {}
    done, stopped = collect_sweep(run_job, jobs, workers, backend, address, _announcing(on_done, jobs))
    for k, (job, run) in enumerate(zip(jobs, where)):
        if k not in done:
            continue
        predicted, spent = done[k]
        for name, per_test in predicted.items():
            if name not in scores:
                continue
            s = scores[name]
            s.train_s += spent[name][0]
            s.train_cpu_s += spent[name][1]
            tally = hits.setdefault((name, run), [0, 0, 0])
            for gold, (level, lifted) in zip(job.tests[0], per_test[0]):
                tally[0] += level == gold.level
                tally[1] += level == gold.level and lifted == gold.lifted
                tally[2] += 1
                s.confusion[((gold.level, gold.lifted), (level, lifted))] += 1
                if (level, lifted) != (gold.level, gold.lifted):
                    s.mistakes.append((run, gold, (level, lifted)))
    for (name, _run), (level_ok, reward_ok, n) in sorted(hits.items(), key=lambda kv: kv[0][1]):
        scores[name].level_runs.append(level_ok / n)
        scores[name].reward_runs.append(reward_ok / n)
    if stopped:
        raise EvaluationInterrupted({n: s for n, s in scores.items() if s.level_runs}, len(done), len(jobs))
    return scores


@dataclass
class LevelCell:
    """Accuracy of a model trained on one level and evaluated on another, over ``n`` commands."""

    correct: int = 0
    n: int = 0
    excluded: int = 0

    @property
    def accuracy(self) -> float | None:
        return self.correct / self.n if self.n else None

    def to_dict(self) -> dict:
        return {"accuracy": self.accuracy, "n": self.n, "excluded_no_equivalent_goal": self.excluded}


def _at_level(example: LiftedExample, level: int, world: OOState) -> LiftedExample:
    reward = across_levels(str(bind(example.lifted, world)), level)
    return LiftedExample(example.text, level, str(lift(reward, world)))


def cross_level(examples: Sequence[LiftedExample], labels: LabelSpace, names: Sequence[str], folds: int = 10, seed: int = 0, epochs: int | None = None,
                workers: int = 1, encoder: SentenceEncoder | None = None,
                on_done: Callable[[Job], None] | None = None, backend: str = "local",
                address: str | None = None) -> dict[str, dict[tuple[int, int], LevelCell]]:
    """Table 2: accuracy of each model trained on level i (rows) and evaluated on level j (columns)."""
    world = corpus_world()
    vectors = sentence_vectors_for(names, examples, encoder)
    levels = labels.levels
    by_level = {lv: [e for e in examples if e.level == lv] for lv in levels}
    spaces = {lv: LabelSpace(tuple(p for p in labels.labels if p[0] == lv)) for lv in levels}
    jobs, keys = [], []
    for train_level in levels:
        own = by_level[train_level]
        for k, test_idx in enumerate(fold_indices(len(own), folds, seed)):
            test = set(test_idx.tolist())
            for name in names:
                jobs.append(Job(name, tuple(e for i, e in enumerate(own) if i not in test),
                                (tuple(own[i] for i in test_idx),), spaces[train_level], seed + k, epochs, vectors))
                keys.append((train_level, (train_level,)))
        others = [lv for lv in levels if lv != train_level]
        tests = []
        for test_level in others:
            mapped = [_at_level(e, train_level, world) for e in by_level[test_level]]
            tests.append(tuple(m for m in mapped if m.level == train_level and (m.level, m.lifted) in spaces[train_level]))
        for name in names:
            jobs.append(Job(name, tuple(own), tuple(tests), spaces[train_level], seed, epochs, vectors))
            keys.append((train_level, tuple(others)))
    table: dict[str, dict[tuple[int, int], LevelCell]] = {n: {} for n in names}
    done, stopped = collect_sweep(run_job, jobs, workers, backend, address, _announcing(on_done, jobs))
    for k, (job, (train_level, test_levels)) in enumerate(zip(jobs, keys)):
        if k not in done:
            continue
        predicted, _spent = done[k]
        for test_level, gold_set, predictions in zip(test_levels, job.tests, predicted[job.name]):
            cell = table[job.name].setdefault((train_level, test_level), LevelCell())
            for gold, (level, lifted) in zip(gold_set, predictions):
                cell.correct += lifted == gold.lifted
                cell.n += 1
            if test_level != train_level:
                cell.excluded = len(by_level[test_level]) - len(gold_set)
    if stopped:
        raise EvaluationInterrupted(table, len(done), len(jobs))
    return table
