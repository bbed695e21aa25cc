"""Weakly supervised learning on a real slice of the corpus: GENLEX, the perceptron, validation, determinism."""

from __future__ import annotations

from groundplan.grounding.parser.corpus import grouped_folds, load_corpus
from groundplan.grounding.parser.evaluation import score
from groundplan.grounding.parser.learning import _Average, form_validator, train
from groundplan.grounding.parser.model import ParserModel, ParserSettings
from groundplan.grounding.parser.planning_validation import planning_validator
from groundplan.planning.logical_form import parse_term

SETTINGS = ParserSettings(epochs=3, seed=0)


def test_training_learns_new_lexemes_and_fits_the_slice(corpus_slice):
    examples = load_corpus(corpus_slice)
    model, log = train(examples, SETTINGS)
    seed = ParserModel.initial(SETTINGS)
    assert len(model.lexicon) > len(seed.lexicon)
    assert score(model, examples).recall > score(seed, examples).recall + 0.1
    assert log.epochs[-1]["top_parse_valid"] >= log.epochs[0]["top_parse_valid"]


def test_training_is_deterministic_given_the_seed(corpus_slice):
    examples = load_corpus(corpus_slice)[:20]
    a, _ = train(examples, SETTINGS)
    b, _ = train(examples, SETTINGS)
    assert a.weights == b.weights and a.lexicon.lexemes() == b.lexicon.lexemes()


def test_folds_never_split_a_set_of_state_pairs(corpus_slice):
    examples = load_corpus(corpus_slice)
    folds = grouped_folds(examples, 3, seed=1)
    assert sorted(i for f in folds for i in f) == list(range(len(examples)))
    fold_of = {i: k for k, f in enumerate(folds) for i in f}
    for i, a in enumerate(examples):
        for j, b in enumerate(examples):
            if a.pair_key == b.pair_key:
                assert fold_of[i] == fold_of[j]


def test_both_validators_accept_the_right_form_and_reject_a_wrong_one(corpus_slice):
    examples = load_corpus(corpus_slice)
    index = next(i for i, e in enumerate(examples) if e.text == "Move to the blue room")
    right = parse_term("(in agent (the (lambda $0 e (and (room $0) (blue $0)))))")
    wrong = parse_term("(in agent (the (lambda $0 e (and (room $0) (green $0)))))")
    by_forms = form_validator(examples)
    assert by_forms(right, index) and not by_forms(wrong, index)
    # Planning reproduces the end state's placement only where the shortest plan stops where the worker did.
    by_planning = planning_validator(examples, horizon=20)
    assert not by_planning(wrong, index)
    assert not planning_validator(examples, horizon=1)(right, index)


def test_the_averaged_perceptron_keeps_the_mean_weight_over_the_commands_visited():
    average = _Average()
    weights = {"a": 0.0, "b": 0.5}
    for step in range(4):  # "a" gains 1 after the first command and loses it again after the third
        if step in (0, 2):
            value = 1.0 if step == 0 else -1.0
            weights["a"] += value
            average.record("a", value)
        average.steps += 1
    mean = average.averaged(weights)
    assert mean["b"] == 0.5  # never updated: its seed weight
    assert abs(mean["a"] - 0.4) < 1e-12  # held 1 over 2 of the 5 visits counted (the start included)
