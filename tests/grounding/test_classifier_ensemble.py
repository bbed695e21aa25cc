"""An ensemble of classifier seeds averages its members, survives its model file, and shares its first
member with the single model in cross validation."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from groundplan.grounding.classifier_ensemble import ClassifierEnsemble
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.evaluation import cross_validate, trained_models
from groundplan.grounding.grounders import load_grounder
from groundplan.grounding.model_file import ModelFileError, classifier_payload, load_classifier, save_classifier
from groundplan.grounding.training import check_model_name, display_name, train_classifier

torch.set_num_threads(1)


@pytest.fixture
def data(tiny_cleanup_corpus):
    corpus = load_multilevel_corpus(tiny_cleanup_corpus)
    return list(corpus.examples), corpus.labels


def test_members_are_the_seeds_and_their_probabilities_are_averaged(data):
    examples, labels = data
    ensemble = train_classifier("multi-nn*3", examples, labels, seed=5, epochs=3)
    assert isinstance(ensemble, ClassifierEnsemble) and len(ensemble.members) == 3
    texts = ["go to the red room", "push the chair down and right into the blue room", "zxq"]
    singles = [train_classifier("multi-nn", examples, labels, seed=5 + i, epochs=3) for i in range(3)]
    for member, single in zip(ensemble.members, singles):
        assert np.array_equal(member.log_joint(texts), single.log_joint(texts))
    mean = np.mean([np.exp(s.log_joint(texts)) for s in singles], axis=0)
    assert np.allclose(np.exp(ensemble.log_joint(texts)), mean / mean.sum(axis=1, keepdims=True))
    assert not np.allclose(ensemble.log_joint(texts), singles[0].log_joint(texts))
    for p in ensemble.predict(texts):
        assert (p.level, p.lifted) in labels and 0.0 < p.probability <= p.level_probability <= 1.0 + 1e-9


def test_ensemble_names_are_checked():
    assert display_name("single-rnn+minilm*5") == "Single-RNN + MiniLM, 5 seeds"
    for bad, why in (("single-rnn*1", "2 <= N"), ("single-rnn*many", "2 <= N"), ("ibm2*3", "no ensemble"),
                     ("single-rnn*3*2", "unknown model"), ("gru*3", "unknown model")):
        with pytest.raises(ValueError, match=why):
            check_model_name(bad)


def test_ensemble_model_file_round_trip_and_refusals(tmp_path, data):
    examples, labels = data
    ensemble = train_classifier("single-rnn*2", examples, labels, seed=0, epochs=2)
    path = save_classifier(ensemble, tmp_path / "ensemble.pt", corpus="tiny")
    loaded = load_classifier(path, expected_labels=labels.labels)
    texts = ["go to the green room", "take the chair to the blue room"]
    assert np.allclose(loaded.log_joint(texts), ensemble.log_joint(texts))
    grounding = load_grounder(path).ground("take the chair to the blue room")
    assert grounding.spec is not None and grounding.probability > 0.0
    payload = classifier_payload(ensemble, "tiny")
    del payload["members"][1]["weights"]
    torch.save(payload, tmp_path / "broken.pt")
    with pytest.raises(ModelFileError, match="lacks the field 'weights'"):
        load_classifier(tmp_path / "broken.pt")
    payload = classifier_payload(ensemble, "tiny")
    payload["members"][1] = classifier_payload(train_classifier("multi-nn", examples, labels, epochs=1), "tiny")
    torch.save(payload, tmp_path / "mixed.pt")
    with pytest.raises(ModelFileError, match="ensemble members differ"):
        load_classifier(tmp_path / "mixed.pt")


def test_cross_validation_takes_the_single_row_from_the_ensembles_first_member(data):
    examples, labels = data
    names = ["multi-nn", "multi-nn*2"]
    assert trained_models(names) == ["multi-nn*2"]
    both = cross_validate(examples, labels, names, folds=3, runs=1, seed=0, epochs=2)
    alone = cross_validate(examples, labels, ["multi-nn"], folds=3, runs=1, seed=0, epochs=2)
    assert both["multi-nn"].reward_runs == alone["multi-nn"].reward_runs
    assert both["multi-nn"].confusion == alone["multi-nn"].confusion
    assert sum(both["multi-nn*2"].confusion.values()) == len(examples)
    assert both["multi-nn*2"].train_s > both["multi-nn"].train_s
