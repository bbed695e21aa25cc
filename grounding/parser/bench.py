"""Validation on the forms against planning-based validation, on one split (dissertation table 6.3).

Williams et al. (ICRA 2018) train on 50 commands and test on 20, with the
planning baseline at horizons 1, 10 and 20: the learner that checks the
goal condition on the end states took 87 s, the one that plans for every
candidate parse 20 minutes to 13 hours. :func:`run_bench` draws such a
split (seeded; no set of state pairs on both sides), trains each learner
with a wall-time cap (a capped run scores the model it had, and its time is
a lower bound), and scores both on the test commands the same way
(:func:`.evaluation.score`). Each learner is one job of the sweep runner
(:mod:`groundplan.sweep`), timed inside its job; jobs run at once share the
machine's cores, so their times are comparable only under the same load.

Measured here (``groundplan bench parser``, seed 0, this 2-core machine
under load 4, 2026-12-15): 1.1 s on the forms (F1 0.270) against 1.5 s,
5.9 s and 124 s with planning at h = 1, 10, 20 (F1 0.108 each), so 1.4x,
5.4x and 113x. Both learners parse with the same chart, 94% of the forms
learner's time under cProfile; at h = 1 and 10 that shared cost bounds
the ratio, at h = 20 breadth-first planning (``plan_within``: the grid's
moves and state copies) took 99% of the baseline's first epoch under
cProfile. Both validators cache
their verdict per (form, command) within a run, so neither re-checks a
form in a later epoch.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ...sweep import collect_sweep
from .corpus import Example
from .evaluation import score
from .learning import train
from .model import ParserSettings
from .planning_validation import planning_validator

FORMS = "forms"


@dataclass
class BenchRow:
    learner: str
    horizon: int | None
    learn_s: float
    capped: bool
    precision: float
    recall: float
    f1: float

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def draw_split(examples: list[Example], train_size: int, test_size: int, seed: int) -> tuple[list[int], list[int]]:
    """Seeded train and test indices whose sets of state pairs do not overlap."""
    rng = np.random.default_rng(seed)
    groups: dict[str, list[int]] = {}
    for i, ex in enumerate(examples):
        groups.setdefault(ex.pair_key, []).append(i)
    keys = sorted(groups)
    rng.shuffle(keys)
    test: list[int] = []
    train_idx: list[int] = []
    for key in keys:
        members = groups[key]
        if len(test) < test_size:
            test.extend(members[:test_size - len(test)])
        elif len(train_idx) < train_size:
            train_idx.extend(members[:train_size - len(train_idx)])
    return train_idx, test


@dataclass(frozen=True)
class LearnerJob:
    """One learner trained on ``train`` (capped at ``cap_s`` wall seconds) and scored on ``test``: the form check
    (``horizon`` None) or planning-based validation at ``horizon``; a job of :func:`groundplan.sweep.run_sweep`."""

    horizon: int | None
    train: tuple[Example, ...]
    test: tuple[Example, ...]
    settings: ParserSettings
    cap_s: float


@dataclass
class ParserBench:
    """The rows that finished, in run order (forms first, then each horizon), and whether Ctrl-C stopped the runs."""

    rows: list[BenchRow]
    interrupted: bool = False


def run_learner(job: LearnerJob) -> BenchRow:
    """Worker: train and score one learner; its time to learn is measured here, inside the job."""
    train_set = list(job.train)
    validator = None if job.horizon is None else planning_validator(train_set, job.horizon)
    t0 = time.perf_counter()
    model, log = train(train_set, job.settings, validator, wall_cap_s=job.cap_s)
    learn_s = time.perf_counter() - t0
    s = score(model, list(job.test))
    return BenchRow(FORMS if job.horizon is None else "planning", job.horizon, learn_s, log.cut_short,
                    s.precision, s.recall, s.f1)


def row_line(row: BenchRow) -> str:
    """A progress line for one finished learner."""
    where = "" if row.horizon is None else f" h={row.horizon}"
    return (f"{row.learner}{where}: learned in {row.learn_s:.1f} s{' (capped)' if row.capped else ''}, "
            f"F1 {row.f1:.3f}")


def run_bench(examples: list[Example], train_size: int = 50, test_size: int = 20,
              horizons: tuple[int, ...] = (1, 10, 20), cap_s: float = 180.0,
              settings: ParserSettings = ParserSettings(), seed: int = 0,
              progress: Callable[[str], None] | None = None, workers: int = 1, backend: str = "local",
              address: str | None = None) -> ParserBench:
    """Both learners on one split: the form check and planning-based validation at each horizon, each an
    independent job of :func:`groundplan.sweep.collect_sweep` (``workers`` at once, local processes or Ray; the
    rows in run order whatever order they finish in). Training is seeded by ``settings``, so every row but its
    wall time is the same on any backend and worker count. Ctrl-C keeps the runs that finished."""
    train_idx, test_idx = draw_split(examples, train_size, test_size, seed)
    train_set = tuple(examples[i] for i in train_idx)
    test_set = tuple(examples[i] for i in test_idx)
    jobs = [LearnerJob(horizon, train_set, test_set, settings, cap_s) for horizon in (None, *horizons)]
    done, interrupted = collect_sweep(run_learner, jobs, workers, backend, address,
                                      None if progress is None else lambda _index, row: progress(row_line(row)))
    return ParserBench([done[k] for k in sorted(done)], interrupted)
