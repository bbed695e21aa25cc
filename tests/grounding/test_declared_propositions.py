"""Corpora whose proposition names are operator letters (X and Z as rooms): declared, they win."""

from __future__ import annotations

import json

import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.corpus import CorpusError
from groundplan.grounding.seq2seq.errors import classify_error
from groundplan.grounding.seq2seq.evaluation import corpus_propositions, load_ltl_corpus
from groundplan.grounding.seq2seq.grammar import PrefixGrammar
from groundplan.grounding.seq2seq.propositions import (operator_letters_as_propositions, parse_declared,
                                                       parse_propositions, sidecar_propositions)
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.translator import LtlTranslator, load_translator, save_translator
from groundplan.grounding.seq2seq.vocabulary import SPECIALS, Vocabulary
from groundplan.planning.ltl.formula import Atom, FormulaError, Unary, parse_prefix

torch.set_num_threads(1)

ROOMS = {"x": "X", "z": "Z", "blue": "B"}


def write(folder, pairs, name="cleanup"):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.en").write_text("".join(c + "\n" for c, _ in pairs))
    (folder / f"{name}.ml").write_text("".join(f + "\n" for _, f in pairs))
    return folder


def pairs():
    out = []
    for a, pa in ROOMS.items():
        out.append((f"go to room {a}", f"F {pa}"))
        for b, pb in ROOMS.items():
            if a != b:
                out += [(f"go to room {a} but avoid room {b}", f"& F {pa} G ! {pb}"),
                        (f"go to room {a} then room {b}", f"F & {pa} F {pb}")]
    return out


def test_declared_names_are_read_as_propositions():
    assert parse_declared("F X", ("X",)) == Unary("F", Atom("X"))
    assert parse_declared("X B", ("Z",)) == parse_prefix("X B")  # undeclared X is still next
    with pytest.raises(FormulaError):
        parse_prefix("F X")
    with pytest.raises(FormulaError, match="unknown proposition 'Z'"):
        parse_declared("F Z", ("X", "Z"), propositions=("X", "B"))
    assert operator_letters_as_propositions("& F X G ! B") == [("X",), ("G",), ("F",)]
    assert operator_letters_as_propositions("F X") == [("X",)]
    assert operator_letters_as_propositions("F &") == []


def test_a_declaration_with_an_empty_name_or_a_constant_is_refused_by_position(tmp_path):
    assert parse_propositions(" X, Z,X ") == ("X", "Z") and parse_propositions("") == ()
    for text, position, why in [("B,,C", 2, "empty"), ("X,", 2, "empty"), ("true", 1, "constant"),
                                ("Z,false", 2, "constant"), ("X,1a", 2, "not a proposition name")]:
        with pytest.raises(CorpusError, match=f"name {position} of .*{why}"):
            parse_propositions(text)
    corpus = write(tmp_path / "c", pairs())
    (corpus / "cleanup.props").write_text("X\ntrue\n")
    with pytest.raises(CorpusError, match=r"cleanup\.props:2: 'true' is a constant"):
        sidecar_propositions(corpus)


def test_an_undeclared_clash_says_which_letter_and_how_to_declare_it(tmp_path):
    corpus = write(tmp_path / "c", [("go to room x", "F X"), ("go to blue", "F B")])
    with pytest.raises(CorpusError, match=r"cleanup\.ml:1: 'F X' is not a prefix LTL formula: .*parses only if X "
                                          r"is a proposition here: declare the names with --propositions X or a "
                                          r"NAME.props"):
        load_ltl_corpus(corpus)
    assert len(load_ltl_corpus(corpus, ("X",))) == 2
    (corpus / "cleanup.props").write_text("X\n\nZ\n")
    assert corpus_propositions(corpus) == ("X", "Z") and len(load_ltl_corpus(corpus)) == 2
    (corpus / "cleanup.props").write_text("X-1\n")
    with pytest.raises(CorpusError, match=r"cleanup\.props:1: 'X-1' is not a proposition name"):
        load_ltl_corpus(corpus)


def test_grammar_translator_and_model_file_keep_the_declaration(tmp_path):
    vocabulary = Vocabulary(SPECIALS + ("F", "X", "B"))
    assert PrefixGrammar(vocabulary).propositions == ("B",)
    assert PrefixGrammar(vocabulary, ("X",)).propositions == ("X", "B")
    assert PrefixGrammar(vocabulary, ("X",)).arities().tolist()[-3:] == [1, 0, 0]
    commands, formulas = zip(*pairs())
    translator = LtlTranslator.fit(list(commands) * 3, list(formulas) * 3, attention="bahdanau", declared=("X", "Z"),
                                   training=TrainingConfig(epochs=15, batch_size=8, learning_rate=0.005),
                                   hidden_size=48, embedding_size=16)
    assert set(translator.propositions) == {"X", "Z", "B"}
    predictions = translator.translate(list(commands))
    assert sum(p == f for p, f in zip(predictions, formulas)) / len(formulas) >= 0.8
    assert all(parse_declared(p, ("X", "Z")) for p in predictions)
    loaded = load_translator(save_translator(translator, tmp_path / "m.pt"))
    assert loaded.declared == ("X", "Z") and loaded.translate(list(commands[:4])) == predictions[:4]
    assert classify_error("F X", "F Z", ("X", "Z")) == "wrong atoms"


def test_cli_takes_propositions_and_sidecars_and_refuses_structural_errors(tmp_path):
    runner = CliRunner()
    corpus = write(tmp_path / "c", pairs())
    common = ["--corpus", str(corpus), "--epochs", "1", "--batch-size", "8"]
    result = runner.invoke(app, ["train", "seq2seq", *common, "--out", str(tmp_path / "m.pt")])
    assert result.exit_code == 2 and "--propositions X" in result.output
    result = runner.invoke(app, ["train", "seq2seq", *common, "--propositions", "X,Z", "--out", str(tmp_path / "m.pt")])
    assert result.exit_code == 0, result.output
    assert load_translator(tmp_path / "m.pt").declared == ("X", "Z")
    (corpus / "cleanup.props").write_text("X\nZ\n")
    with (corpus / "cleanup.ml").open("a") as labels:
        labels.write("\n")  # a trailing blank line in one file only: a blemish
    result = runner.invoke(app, ["eval", "seq2seq", *common, "--folds", "2", "--runs", "1",
                                 "--json", str(tmp_path / "e.json")])
    assert result.exit_code == 0, result.output
    assert "trailing blank lines 1" in result.output
    assert json.loads((tmp_path / "e.json").read_text())["declared_propositions"] == ["X", "Z"]
    (corpus / "cleanup.en").write_text("one command\n")
    result = runner.invoke(app, ["eval", "seq2seq", *common])
    assert result.exit_code == 2 and "lines but" in result.output
