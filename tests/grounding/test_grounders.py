"""The grounder protocol: model files to grounders by kind, task specs out, default models trained once and cached."""

from __future__ import annotations

import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.cache import CACHE_ENV
from groundplan.grounding import default_models
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.default_models import (DEFAULT_RECIPES, ClassifierRecipe, GrounderError, Seq2SeqRecipe,
                                                 default_grounder, default_model_path, grounder_for)
from groundplan.grounding.grounders import ClassifierGrounder, Seq2SeqGrounder, load_grounder
from groundplan.grounding.ltl_corpus_gen import generate_cleanup
from groundplan.grounding.model_file import ModelFileError, save_classifier
from groundplan.grounding.result import FormulaGrounding, GoalGrounding
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.translator import LtlTranslator, save_translator
from groundplan.planning.task_spec import FormulaSpec, GoalSpec

TINY_SEQ2SEQ = Seq2SeqRecipe(commands=120, epochs=1, hidden_size=16)


@pytest.fixture
def classifier_file(tmp_path, tiny_cleanup_corpus):
    from groundplan.grounding.training import train_classifier

    corpus = load_multilevel_corpus(tiny_cleanup_corpus)
    examples, labels = list(corpus.examples), corpus.labels
    model = train_classifier("single-rnn", examples, labels, seed=0, epochs=30)
    return save_classifier(model, tmp_path / "classifier.pt", corpus="tiny")


@pytest.fixture
def seq2seq_file(tmp_path):
    pairs = generate_cleanup(120, seed=0)
    translator = LtlTranslator.fit([p.command for p in pairs], [p.formula for p in pairs], hidden_size=16,
                                   training=TrainingConfig(epochs=1))
    return save_translator(translator, tmp_path / "seq2seq.pt", corpus="generated")


def test_load_grounder_dispatches_on_the_files_kind(classifier_file, seq2seq_file):
    classifier = load_grounder(classifier_file)
    assert isinstance(classifier, ClassifierGrounder) and classifier.kind == "classifier"
    grounding = classifier.ground("go up one step")
    assert isinstance(grounding, GoalGrounding) and isinstance(grounding.spec, GoalSpec)
    assert (grounding.level, str(grounding.spec), grounding.spec.level, grounding.spec.step) == (0, "goNorth", 0, "north")
    lifted = classifier.ground("take the chair to the blue room")
    assert str(lifted.spec) == lifted.lifted == "blockInRegion blockIsChair roomIsBlue"  # lifted, bound by the planner
    assert lifted.spec.level == lifted.level in (1, 2) and lifted.grounded == "blockInRegion block0 room2"

    translator = load_grounder(seq2seq_file, threshold=0.0)
    assert isinstance(translator, Seq2SeqGrounder) and translator.kind == "seq2seq"
    formula = translator.ground("go to the blue room but avoid the red room")
    assert isinstance(formula, FormulaGrounding) and isinstance(formula.spec, FormulaSpec)
    assert 0.0 < formula.probability <= 1.0 and not formula.unsure and formula.known_words == 1.0


@pytest.mark.parametrize("text", ["", "   ", "🙂🙂", "zxq blorf"])
def test_seq2seq_is_unsure_without_a_known_word(seq2seq_file, text):
    grounding = load_grounder(seq2seq_file, threshold=0.0).ground(text)
    assert grounding.known_words == 0.0 and grounding.unsure and "no known word" in grounding.unsure_reason
    assert isinstance(grounding.spec, FormulaSpec)  # still a well-formed formula, just not to act on


def test_bad_files_and_kinds_are_refused(tmp_path, seq2seq_file):
    payload = torch.load(seq2seq_file, weights_only=True)
    payload["kind"] = "telepathy"
    torch.save(payload, tmp_path / "odd.pt")
    with pytest.raises(ModelFileError, match=r"odd.pt holds a 'telepathy' model; .*'classifier', 'seq2seq-ltl'"):
        load_grounder(tmp_path / "odd.pt")
    (tmp_path / "junk.pt").write_bytes(b"no model here")
    with pytest.raises(ModelFileError, match="junk.pt is not a groundplan model file"):
        grounder_for(None, tmp_path / "junk.pt")
    with pytest.raises(ModelFileError, match="does not exist"):
        grounder_for("classifier", tmp_path / "missing.pt")
    with pytest.raises(GrounderError, match=r"--grounder classifier but .*seq2seq.pt holds a seq2seq model"):
        grounder_for("classifier", seq2seq_file)
    assert grounder_for(None, seq2seq_file).kind == "seq2seq"
    with pytest.raises(GrounderError, match="unknown grounder 'gpt'; choose one of classifier, seq2seq, parser, symbols"):
        grounder_for("gpt")
    with pytest.raises(GrounderError, match=r"--grounder parser but .*seq2seq.pt holds a seq2seq model"):
        grounder_for("parser", seq2seq_file)


def test_default_model_is_trained_once_then_read_from_the_cache(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    first = default_grounder("seq2seq", progress=False, recipe=TINY_SEQ2SEQ, cache=cache)
    (path,) = cache.iterdir()
    assert path == default_model_path("seq2seq", TINY_SEQ2SEQ, cache) and path.name.startswith("seq2seq-")
    stamp = path.stat().st_mtime_ns

    def no_training(*args, **kwargs):
        raise AssertionError("the cached model was trained again")

    monkeypatch.setattr(default_models, "_train", no_training)
    again = default_grounder("seq2seq", progress=False, recipe=TINY_SEQ2SEQ, cache=cache)
    assert path.stat().st_mtime_ns == stamp and list(cache.iterdir()) == [path]
    text = "go to the green room and then to the blue room"
    assert again.ground(text) == first.ground(text)
    assert default_model_path("seq2seq", Seq2SeqRecipe(commands=120, epochs=2, hidden_size=16), cache) != path


def test_same_recipe_same_model_and_the_cache_env(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "env"))
    a = default_models.ensure_default_model("seq2seq", progress=False, recipe=TINY_SEQ2SEQ)
    b = default_models.ensure_default_model("seq2seq", progress=False, recipe=TINY_SEQ2SEQ, cache=tmp_path / "other")
    assert a.parent == tmp_path / "env" / "models" and a.name == b.name  # models/ under the cache root
    weights_a, weights_b = (torch.load(p, weights_only=True)["weights"] for p in (a, b))
    assert all(torch.equal(weights_a[k], weights_b[k]) for k in weights_a)
    assert not list((tmp_path / "env" / "models").glob("*.part"))  # written atomically: no temporary left behind


def test_default_classifier_grounds_to_a_goal_spec(tmp_path):
    grounder = default_grounder("classifier", progress=False, recipe=ClassifierRecipe(epochs=1), cache=tmp_path)
    grounding = grounder.ground("go to the green room")
    assert isinstance(grounding.spec, GoalSpec) and grounding.spec.level == grounding.level
    assert torch.load(next(tmp_path.iterdir()), weights_only=True)["default_model"]["recipe"]["epochs"] == 1
    with pytest.raises(GrounderError, match="a Seq2SeqRecipe does not train a classifier grounder"):
        default_grounder("classifier", progress=False, recipe=TINY_SEQ2SEQ, cache=tmp_path)


def test_cli_builds_the_defaults_and_grounds_with_them(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    monkeypatch.setitem(DEFAULT_RECIPES, "seq2seq", TINY_SEQ2SEQ)
    runner = CliRunner()
    env = {"COLUMNS": "200", "NO_COLOR": "1"}
    result = runner.invoke(app, ["train", "default-models", "--grounder", "seq2seq"], env=env)
    assert result.exit_code == 0, result.output
    assert "trained in" in result.output
    result = runner.invoke(app, ["train", "default-models", "-g", "seq2seq"], env=env)
    assert result.exit_code == 0 and "already cached" in result.output
    result = runner.invoke(app, ["ground", "--grounder", "seq2seq", "--threshold", "0", "go to the blue room"], env=env)
    assert result.exit_code == 0, result.output
    assert "formula" in result.output
    result = runner.invoke(app, ["train", "default-models", "-g", "symbols"], env=env)
    assert result.exit_code == 2 and "has no default model" in result.output
    (tmp_path / "junk.pt").write_text("junk")
    result = runner.invoke(app, ["ground", "--model", str(tmp_path / "junk.pt"), "hello"], env=env)
    assert result.exit_code == 2 and "is not a groundplan model file" in result.output
