"""Synthetic to real: a translator trained on generated commands and K real ones, tested on the other real ones.

Pan et al. (ICRA 2023, "Data-efficient learning of natural language to
LTL translators") train on synthetic commands and at most 12 human
annotations and test on all the other human commands; :func:`synthetic_to_real`
is that protocol on any generated corpus and any real one. Run ``r`` draws
its ``annotate`` real commands with seed ``seed + r`` and trains with seed
``training.seed + 1000 r``; the folds it returns index the real corpus, so
its accuracy, ceiling and error report are the real commands'.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Optional, Sequence

import numpy as np

from .evaluation import CrossValidation, FoldResult, fit_and_predict
from .training import TrainingConfig


def annotated_rows(count: int, annotate: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(annotated rows, test rows) of a real corpus of ``count`` commands, drawn from ``seed``."""
    if not 0 <= annotate < count:
        raise ValueError(f"annotate must be in [0, {count - 1}] for a corpus of {count} commands, got {annotate}")
    order = np.random.default_rng([seed, annotate]).permutation(count)
    return np.sort(order[:annotate]), np.sort(order[annotate:])


def synthetic_to_real(synthetic: Sequence[str], synthetic_formulas: Sequence[str], real: Sequence[str],
                      real_formulas: Sequence[str], annotate: int, runs: int = 1, attention: str = "bahdanau",
                      training: TrainingConfig = TrainingConfig(), seed: int = 0,
                      on_fold: Optional[Callable[[FoldResult, CrossValidation], None]] = None,
                      **fit_options) -> CrossValidation:
    """``runs`` translators, each trained on every synthetic pair and ``annotate`` real ones (a seeded draw a
    run) and tested on the rest of ``real``."""
    commands, formulas = [*synthetic, *real], [*synthetic_formulas, *real_formulas]
    offset = len(synthetic)
    result = CrossValidation(tuple(real_formulas))
    for run in range(runs):
        annotated, test = annotated_rows(len(real), annotate, seed + run)
        config = TrainingConfig(**{**training.to_dict(), "seed": training.seed + 1000 * run})
        train = np.concatenate([np.arange(offset), annotated + offset])
        fold = fit_and_predict(commands, formulas, train, test + offset, attention, config, run=run, **fit_options)
        fold = dataclasses.replace(fold, test_indices=tuple(int(i) - offset for i in fold.test_indices))
        result.folds.append(fold)
        if on_fold is not None:
            on_fold(fold, result)
    return result
