"""Lifted translation (Lang2LTL): lifting and filling, the referring-expression tagger, the wrapper and its file."""

from __future__ import annotations

import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.datasets import DATASETS
from groundplan.grounding.grounders import Seq2SeqGrounder, load_grounder
from groundplan.grounding.lifting import (DomainNaming, FillError, accuracy_by_shape, domain_of, fill_formula,
                                          lift_command, lift_formula)
from groundplan.grounding.ltl_corpus_gen import generate_cleanup, generate_pick_place, write_corpus
from groundplan.grounding.ltl_spans import Span
from groundplan.grounding.span_evaluation import read_span_rows, tagger_scores
from groundplan.grounding.span_tagger import SpanTagger, TaggerConfig
from groundplan.grounding.seq2seq.lifted import LIFTED, LiftedTranslator, load_any_translator
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.translator import LtlTranslator, save_translator
from ltl_pairs import colour_pairs

CLEANUP, PICK_PLACE = DomainNaming.of("cleanup-4room"), DomainNaming.of("pick-place")


@pytest.mark.parametrize("generate,naming", [(generate_cleanup, CLEANUP), (generate_pick_place, PICK_PLACE)])
def test_generated_pairs_lift_and_fill_back_to_themselves(generate, naming):
    for pair in generate(200, seed=4):
        lifted = lift_command(pair.command, pair.spans)
        formula = lift_formula(pair.formula, lifted.referents, naming)
        assert fill_formula(formula, lifted.referents, naming) == pair.formula
        assert not {naming.role_of(t) for t in formula.split()} - {None}, "every named colour is lifted"
        assert not set(lifted.text.split()) & set(naming.colours)


def test_a_colour_said_twice_is_one_placeholder_and_an_object_becomes_its_value():
    command = "push the seat to the blue room, then the red room, then the blue room again"
    spans = (Span(5, 13, "object", "chair"), Span(17, 30, "room", "blue"), Span(37, 49, "room", "red"),
             Span(56, 69, "room", "blue"))
    lifted = lift_command(command, spans)
    assert lifted.text == "push chair to ref1 , then ref2 , then ref1 again"
    assert lifted.referents == ("blue", "red")
    assert lift_formula("F & chair_in_blue F & R F B", lifted.referents, CLEANUP) == "F & chair_in_ref1 F & ref2 F ref1"


def test_filling_reads_the_placeholders_in_the_reading_domain():
    assert fill_formula("& F ref1 G ! ref2", ("red", "blue"), CLEANUP) == "& F R G ! B"
    assert fill_formula("& F ref1 G ! ref2", ("red", "blue"), PICK_PLACE) == "& F binned_red G ! binned_blue"
    assert fill_formula("& G F & S N_ref1 G ! ref1", ("green",), PICK_PLACE) == "& G F & S N_green G ! binned_green"
    with pytest.raises(FillError, match="no role 'chair_in'"):
        fill_formula("F chair_in_ref1", ("red",), PICK_PLACE)
    with pytest.raises(FillError, match="no referent 2"):
        fill_formula("F & ref1 F ref2", ("red",), CLEANUP)
    assert domain_of(["G ! binned_red", "G F S"]) == "pick-place" and domain_of(["F R"]) == "cleanup-4room"
    rows = accuracy_by_shape(["F R", "F B", "F & R F B"], ["F R", "F C", "F & R F B"])
    assert rows == [{"shape": "F ref1", "commands": 2, "accuracy": 0.5},
                    {"shape": "F & ref1 F ref2", "commands": 1, "accuracy": 1.0}]


@pytest.fixture(scope="module")
def tagger():
    return SpanTagger.fit([(p.command, p.spans) for p in generate_cleanup(600, seed=0)], TaggerConfig(word_vectors=False))


def test_the_tagger_finds_generated_spans_and_most_referents_of_real_commands(tagger):
    held = tagger_scores(tagger, [(p.command, p.spans) for p in generate_cleanup(200, seed=9)])
    assert held["f1"] > 0.95 and held["referents_exact"] > 0.95
    real = tagger_scores(tagger, read_span_rows(DATASETS / "referring-expressions" / "rss2017-sample.spans.jsonl"))
    assert real["commands"] == 40 and real["referents_exact"] >= 0.6
    (span,) = [s for s in tagger.spans("go to the rde room please") if s.kind == "room"]
    assert span.value == "red", "a misspelt colour is read by its letters"
    assert [s.kind for s in tagger.spans("take the chair to the green room")] == ["object", "room"]


def test_the_tagger_survives_its_payload(tagger, tmp_path):
    torch.save(tagger.to_payload(), tmp_path / "t.pt")
    loaded = SpanTagger.from_payload(torch.load(tmp_path / "t.pt", weights_only=True))
    for command in ("go to the blue room but avoid the red room", "put the chair in the yellow area"):
        assert loaded.spans(command) == tagger.spans(command)


@pytest.fixture(scope="module")
def lifted(tagger):
    commands, formulas = colour_pairs(4)  # red, green and blue rooms only
    return LiftedTranslator.fit(commands, formulas, tagger, lambda c, f: LtlTranslator.fit(
        c, f, attention="bahdanau", training=TrainingConfig(epochs=15, batch_size=8, learning_rate=0.005),
        hidden_size=48, embedding_size=16))


def test_a_lifted_translator_reads_colours_and_domains_its_training_never_had(lifted, tmp_path):
    assert "Y" not in lifted.translator.propositions and "ref2" in lifted.translator.propositions
    unseen = ["go to the yellow room but avoid the red room", "go to the green room then the yellow room"]
    assert lifted.translate(unseen) == ["& F Y G ! R", "F & C F Y"]
    in_pick_place = lifted.reading("pick-place").translate(unseen)
    assert in_pick_place == ["& F binned_yellow G ! binned_red", "F & binned_green F binned_yellow"]
    path = save_translator(lifted, tmp_path / "lifted.pt", corpus="pairs")
    assert LIFTED in torch.load(path, weights_only=True)
    loaded = load_any_translator(path)
    assert isinstance(loaded, LiftedTranslator) and loaded.translate(unseen) == lifted.translate(unseen)
    grounder = load_grounder(path)
    assert isinstance(grounder, Seq2SeqGrounder) and str(grounder.ground(unseen[0]).spec) == "& F Y G ! R"
    ((formula, probability),) = lifted.translate_scored(["go to the room"])
    if "ref" in formula:  # a placeholder the command gave no colour for cannot be filled
        assert probability == 0.0


def test_ground_fills_a_lifted_model_in_the_domain_asked_for(lifted, tmp_path):
    path = save_translator(lifted, tmp_path / "lifted.pt")
    env = {"COLUMNS": "200", "NO_COLOR": "1"}
    command = "go to the yellow room but avoid the red room"
    result = CliRunner().invoke(app, ["ground", "--model", str(path), "--domain", "pick-place", command], env=env)
    assert result.exit_code == 0 and "binned_yellow" in result.output, result.output
    result = CliRunner().invoke(app, ["ground", "--model", str(path), command], env=env)
    assert result.exit_code == 0 and "binned" not in result.output and "Y" in result.output


def test_the_cli_refuses_lifting_what_cannot_be_lifted(tmp_path):
    runner, env = CliRunner(), {"COLUMNS": "200", "NO_COLOR": "1"}
    write_corpus([("scan the table", "G F S"), ("scan it", "G F S"), ("put all in the bin", "G F & S A")],
                 tmp_path / "plain", "c")
    result = runner.invoke(app, ["train", "seq2seq", "--corpus", str(tmp_path / "plain"), "--lifted",
                                 "--out", str(tmp_path / "m.pt")], env=env)
    assert result.exit_code == 2 and "no colour proposition" in result.output
    pairs = generate_cleanup(60, seed=1)
    unlifted = save_translator(LtlTranslator.fit([p.command for p in pairs], [p.formula for p in pairs], hidden_size=16,
                                                 training=TrainingConfig(epochs=1)), tmp_path / "u.pt")
    result = runner.invoke(app, ["eval", "seq2seq", "--model", str(unlifted), "--corpus",
                                 str(DATASETS / "pick-place-commands"), "--domain", "pick-place"], env=env)
    assert result.exit_code == 2 and "not lifted" in result.output


def test_the_wrapper_lifts_any_architecture_and_its_file_says_which(tagger, tmp_path):
    commands, formulas = colour_pairs(1)
    lifted = LiftedTranslator.fit(commands, formulas, tagger, lambda c, f: LtlTranslator.fit(
        c, f, attention="copy", encoder="minilm-ft", decoder="transformer", hidden_size=32,
        training=TrainingConfig(epochs=1, batch_size=8)))
    payload = lifted.to_payload()
    assert payload["architecture"] == "pretrained" and LIFTED in payload
    loaded = load_any_translator(save_translator(lifted, tmp_path / "pretrained-lifted.pt"))
    assert isinstance(loaded, LiftedTranslator)
    assert loaded.translate_scored(commands[:3]) == lifted.translate_scored(commands[:3])
