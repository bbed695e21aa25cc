"""Cross validation: folds partition the corpus, tables are seeded, and the level table maps goals across levels."""

from __future__ import annotations

import numpy as np
import pytest

from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.evaluation import cross_level, cross_validate, fold_indices


@pytest.fixture
def data(tiny_cleanup_corpus):
    corpus = load_multilevel_corpus(tiny_cleanup_corpus)
    return list(corpus.examples), corpus.labels


def test_folds_partition_and_follow_the_seed():
    folds = fold_indices(23, 5, seed=1)
    assert sorted(np.concatenate(folds).tolist()) == list(range(23))
    assert all(len(f) in (4, 5) for f in folds)
    assert all((a == b).all() for a, b in zip(folds, fold_indices(23, 5, seed=1)))
    assert not all((a == b).all() for a, b in zip(folds, fold_indices(23, 5, seed=2)))
    with pytest.raises(ValueError, match="2 <= folds"):
        fold_indices(3, 5, 0)


def test_cross_validate_scores_each_model_per_run(data):
    examples, labels = data
    scores = cross_validate(examples, labels, ["ibm2", "multi-nn"], folds=3, runs=2, seed=0, epochs=3)
    for s in scores.values():
        assert len(s.level_runs) == len(s.reward_runs) == 2
        assert 0.0 <= s.reward_accuracy <= s.level_accuracy <= 1.0
        assert sum(s.confusion.values()) == 2 * len(examples)
    assert scores["ibm2"].reward_accuracy > 0.5  # the tiny corpus repeats each command three times
    again = cross_validate(examples, labels, ["ibm2"], folds=3, runs=2, seed=0)
    assert again["ibm2"].reward_runs == scores["ibm2"].reward_runs


def test_train_on_one_level_maps_goals_across_levels(data):
    examples, labels = data
    table = cross_level(examples, labels, ["ibm2"], folds=3, seed=0)["ibm2"]
    assert set(table) == {(i, j) for i in (0, 1, 2) for j in (0, 1, 2)}
    assert table[(0, 0)].n == 15
    assert table[(1, 0)].n == 9 and table[(1, 0)].excluded == 6  # goNorth/goSouth exist only at L0
    assert table[(2, 1)].accuracy is not None and table[(0, 2)].n == 9
