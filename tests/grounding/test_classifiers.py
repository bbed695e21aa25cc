"""The grounding classifiers learn, are seeded, never crash on garbage, and survive their model files."""

from __future__ import annotations

import pytest
import torch

from groundplan.grounding.classifiers import Hyperparameters
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.classifier_grounding import ground_command
from groundplan.grounding.ibm2 import IBM2Grounder
from groundplan.grounding.model_file import FORMAT_VERSION, ModelFileError, load_classifier, save_classifier
from groundplan.grounding.training import train_classifier

torch.set_num_threads(1)


@pytest.fixture
def data(tiny_cleanup_corpus):
    corpus = load_multilevel_corpus(tiny_cleanup_corpus)
    return list(corpus.examples), corpus.labels


def accuracy(model, examples):
    predictions = model.predict([e.text for e in examples])
    return sum((p.level, p.lifted) == (e.level, e.lifted) for p, e in zip(predictions, examples)) / len(examples)


@pytest.mark.parametrize("name", ["ibm2", "multi-nn", "multi-rnn", "single-rnn"])
def test_each_model_fits_the_tiny_corpus(data, name):
    examples, labels = data
    model = train_classifier(name, examples, labels, seed=0, epochs=40)
    assert accuracy(model, examples) >= 0.9
    untrained = train_classifier(name, examples, labels, seed=0, epochs=1)
    if name != "ibm2":
        assert accuracy(untrained, examples) < accuracy(model, examples)


def test_single_rnn_predicts_level_and_goal(data):
    examples, labels = data
    model = train_classifier("single-rnn", examples, labels, seed=1, epochs=40)
    p = model.predict(["go up one step"])[0]
    assert (p.level, p.lifted) == (0, "goNorth")
    assert 0.5 < p.probability <= p.level_probability <= 1.0


def test_same_seed_same_model_other_seed_other_model(data):
    examples, labels = data
    a = train_classifier("single-rnn", examples, labels, seed=3, epochs=3).log_joint(["go to the red room"])
    b = train_classifier("single-rnn", examples, labels, seed=3, epochs=3).log_joint(["go to the red room"])
    c = train_classifier("single-rnn", examples, labels, seed=4, epochs=3).log_joint(["go to the red room"])
    assert (a == b).all() and not (a == c).all()


@pytest.mark.parametrize("name", ["ibm2", "multi-nn", "single-rnn"])
def test_garbage_and_empty_commands_get_an_unsure_answer(data, name):
    examples, labels = data
    model = train_classifier(name, examples, labels, seed=0, epochs=2)
    for text in ["", "   ", "zxq blorf wibble", "!!! ??? ###", "ä" * 500, "go " * 300]:
        result = ground_command(model, text, threshold=0.5)
        assert (result.level, result.lifted) in labels
        assert 0.0 <= result.probability <= 1.0
    assert ground_command(model, "zxq blorf", threshold=0.0).unsure  # no known word: unsure at any threshold


def test_hyperparameters_are_the_published_ones():
    hp = Hyperparameters()
    assert (hp.learning_rate, hp.batch_size, hp.dropout) == (1e-3, 16, 0.5)
    with pytest.raises(ValueError, match="unknown architecture"):
        Hyperparameters(architecture="transformer")


@pytest.mark.parametrize("name", ["ibm2", "single-rnn", "multi-nn"])
def test_model_file_round_trip(tmp_path, data, name):
    examples, labels = data
    model = train_classifier(name, examples, labels, seed=0, epochs=3)
    path = save_classifier(model, tmp_path / "m.pt", corpus="tiny")
    loaded = load_classifier(path, expected_labels=labels.labels)
    texts = ["go to the green room", "nonsense words"]
    assert (loaded.log_joint(texts) == model.log_joint(texts)).all()
    assert loaded.vocabulary == model.vocabulary and loaded.labels == model.labels


def test_model_file_for_another_corpus_or_version_is_refused(tmp_path, data):
    examples, labels = data
    model = train_classifier("multi-nn", examples, labels, seed=0, epochs=1)
    path = save_classifier(model, tmp_path / "m.pt", corpus="tiny")
    other = [*labels.labels, (1, "agentInRegion doorJoinsBlueRed")]
    with pytest.raises(ModelFileError, match=r"trained on corpus 'tiny' whose labels differ.*1 labels the model does not know"):
        load_classifier(path, expected_labels=other)
    payload = torch.load(path, weights_only=True)
    payload["format_version"] = FORMAT_VERSION + 1
    torch.save(payload, path)
    with pytest.raises(ModelFileError, match=f"format version {FORMAT_VERSION + 1}; this groundplan reads version {FORMAT_VERSION}"):
        load_classifier(path)
    (tmp_path / "junk.pt").write_bytes(b"not a model at all")
    with pytest.raises(ModelFileError, match="is not a groundplan model file"):
        load_classifier(tmp_path / "junk.pt")
    torch.save({"weights": {}}, tmp_path / "foreign.pt")
    with pytest.raises(ModelFileError, match="not a groundplan grounding model file"):
        load_classifier(tmp_path / "foreign.pt")


def test_a_file_that_would_run_code_is_not_loaded(tmp_path):
    import pickle

    class Evil:
        def __reduce__(self):
            return (print, ("pwned",))

    (tmp_path / "evil.pt").write_bytes(pickle.dumps({"format": "groundplan.grounding-model", "x": Evil()}))
    with pytest.raises(ModelFileError, match="not a groundplan model file"):
        load_classifier(tmp_path / "evil.pt")


def test_ibm2_is_deterministic(data):
    examples, labels = data
    a, b = IBM2Grounder.fit(examples, labels), IBM2Grounder.fit(examples, labels)
    assert (a.t == b.t).all() and (a.a == b.a).all()


def test_glove_vectors_start_the_rnn_embeddings(tmp_path, data):
    from groundplan.grounding.embeddings import load_glove

    examples, labels = data
    (tmp_path / "v.txt").write_text("chair 1 0 0 0 0\nroom 0 1 0 0 0\nblue 0 0 1 0 0\n")
    vectors = load_glove(tmp_path / "v.txt")
    model = train_classifier("single-rnn", examples, labels, seed=0, epochs=1, word_vectors=vectors,
                             word_vectors_name="v.txt")
    assert model.hp.embedding_dim == 5 and model.hp.word_vectors == "v.txt"
    row = model.vocabulary.words.index("chair")
    assert torch.allclose(model.network.embedding.weight[row], torch.tensor([1.0, 0, 0, 0, 0]), atol=0.05)
    with pytest.raises(ValueError, match="has none"):
        train_classifier("multi-nn", examples, labels, word_vectors=vectors)
    reloaded = load_classifier(save_classifier(model, tmp_path / "g.pt", corpus="tiny"))
    assert reloaded.hp.word_vectors == "v.txt"
