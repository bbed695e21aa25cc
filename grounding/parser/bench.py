"""Validation on the forms against planning-based validation, on one split (dissertation table 6.3).

Williams et al. (ICRA 2018) train on 50 commands and test on 20, with the
planning baseline at horizons 1, 10 and 20: the learner that checks the
goal condition on the end states took 87 s, the one that plans for every
candidate parse 20 minutes to 13 hours. :func:`run_bench` draws such a
split (seeded; no set of state pairs on both sides), trains each learner
with a wall-time cap (a capped run scores the model it had, and its time is
a lower bound), and scores both on the test commands the same way
(:func:`.evaluation.score`).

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


def run_bench(examples: list[Example], train_size: int = 50, test_size: int = 20,
              horizons: tuple[int, ...] = (1, 10, 20), cap_s: float = 180.0,
              settings: ParserSettings = ParserSettings(), seed: int = 0,
              progress: Callable[[str], None] | None = None) -> list[BenchRow]:
    """Both learners on one split: the form check, then planning-based validation at each horizon."""
    train_idx, test_idx = draw_split(examples, train_size, test_size, seed)
    train_set = [examples[i] for i in train_idx]
    test_set = [examples[i] for i in test_idx]
    rows = []
    runs = [(FORMS, None)] + [("planning", h) for h in horizons]
    for learner, horizon in runs:
        validator = None if horizon is None else planning_validator(train_set, horizon)
        t0 = time.perf_counter()
        model, log = train(train_set, settings, validator, wall_cap_s=cap_s)
        learn_s = time.perf_counter() - t0
        s = score(model, test_set)
        rows.append(BenchRow(learner, horizon, learn_s, log.cut_short, s.precision, s.recall, s.f1))
        if progress is not None:
            where = "" if horizon is None else f" h={horizon}"
            progress(f"{learner}{where}: learned in {learn_s:.1f} s{' (capped)' if log.cut_short else ''}, "
                     f"F1 {s.f1:.3f}")
    return rows
