"""Equivalence-aware scoring, the corpus ceiling, error substitutions, voting, expansion and --validate."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.error_analysis import unreachable
from groundplan.grounding.ltl_corpus_gen import write_corpus
from groundplan.grounding.seq2seq.canonical import canonical, equivalent
from groundplan.grounding.seq2seq.ensemble import TranslatorVote, colour_map, expanded_training_pairs
from groundplan.grounding.seq2seq.errors import error_report, substitution
from groundplan.grounding.seq2seq.evaluation import fold_indices, validation_rows

torch.set_num_threads(1)
runner = CliRunner()


def test_equivalence_up_to_operand_order_and_idempotence():
    assert equivalent("& F B F C", "& F C F B")
    assert equivalent("| B | C R", "| | R B C")
    assert equivalent("F B", "F F B") and equivalent("B", "! ! B") and equivalent("F B", "F & B B")
    # Order matters under the temporal operators and between different operators.
    assert not equivalent("F & B F C", "F & C F B")
    assert not equivalent("U B C", "U C B")
    assert not equivalent("& B | C R", "| B & C R")
    assert not equivalent("F B", "F & B")  # does not parse
    assert canonical("F &") is None
    # A declared operator letter is a proposition.
    assert equivalent("& X Z", "& Z X", declared=("X", "Z"))


def test_unreachable_counts_texts_with_several_labels():
    texts = ["a", "a", "a", "b", "b", "c"]
    labels = ["F B", "F B", "F C", "F R", "F C", "F R"]
    assert unreachable(texts, labels) == (6, 2, 2)
    assert unreachable(["a", "b"], ["F B", "F B"]) == (2, 0, 0)


def test_error_report_tabulates_confusions_and_substitutions():
    refs = ["F & chair_in_blue F C", "F & chair_in_blue F C", "F C", "F C", "F R"]
    preds = ["F chair_in_blue", "F chair_in_blue", "F R", "F C", "F &"]
    report = error_report(["x"] * 5, refs, preds)
    assert report.confusions[0] == ("F & chair_in_blue F C", "F chair_in_blue", 2)
    assert ("C", "-", 2) in report.substitutions and ("C", "R", 1) in report.substitutions
    assert sum(n for _, _, n in report.substitutions) == 3  # the invalid output has no substitution
    assert substitution("F C", "F & chair_in_green F C") == ("-", "chair_in_green")


class _Fixed:
    """A stand-in member with fixed (formula, probability) answers (the vote only reads translate_scored)."""

    declared, epochs_used = (), 3

    def __init__(self, answers):
        self.answers = answers

    def translate_scored(self, commands, constrained=True):
        return self.answers[:len(commands)]


def test_vote_takes_the_plurality_then_the_larger_probability():
    vote = TranslatorVote([_Fixed([("F B", 0.9), ("F C", 0.4)]), _Fixed([("F C", 0.6), ("F C", 0.5)]),
                           _Fixed([("F C", 0.5), ("F R", 0.9)])])
    assert vote.translate(["x", "y"]) == ["F C", "F C"]
    tie = TranslatorVote([_Fixed([("F B", 0.9)]), _Fixed([("F C", 0.6)])])
    assert tie.translate(["x"]) == ["F B"]


def test_expansion_uses_only_the_corpus_colours():
    commands, formulas = ["go to the red room", "take the chair to the blue room"], ["F R", "F chair_in_blue"]
    assert set(colour_map(formulas)) == {"red", "blue"}
    texts, labels = expanded_training_pairs(commands, formulas, per_pair=2)
    assert texts == ["go to the red room", "go to the blue room", "take the chair to the blue room",
                     "take the chair to the red room"]
    assert labels == ["F R", "F B", "F chair_in_blue", "F chair_in_red"]
    assert expanded_training_pairs(commands, formulas, per_pair=1) == (commands, formulas)
    # A command that leaves its room unsaid keeps its one formula (the same words never get another).
    unsaid = expanded_training_pairs(["go down four left five", "go to red then blue"], ["F R", "F & R F B"], 6)
    assert unsaid == (["go down four left five", "go to red then blue", "go to blue then red"],
                      ["F R", "F & R F B", "F & B F R"])


def test_validation_rows_never_touch_the_first_test_fold():
    train, held = validation_rows(100, 5, 3, 0.25)
    test = fold_indices(100, 5, 3)[0]
    assert len(held) == 20 and len(train) == 60
    assert not set(train) & set(held) and not (set(train) | set(held)) & set(test)
    assert np.array_equal(validation_rows(100, 5, 3, 0.25)[1], held)


def test_cli_validate_reports_ceiling_and_equivalence(tmp_path: Path):
    rooms = {"red": "R", "green": "C", "blue": "B"}
    pairs = [(f"go to the {a} room", f"F {p}") for a, p in rooms.items()] * 8
    pairs += [("go to the red room", "F C")]  # one text with two gold formulas
    write_corpus(pairs, tmp_path, "tiny")
    out = tmp_path / "v.json"
    result = runner.invoke(app, ["eval", "seq2seq", "-c", str(tmp_path), "--validate", "0.3", "--epochs", "2",
                                 "--patience", "0", "--members", "2", "--json", str(out)])
    assert result.exit_code == 0, result.output
    assert "ceiling: 96.00%" in result.output
    data = json.loads(out.read_text())
    assert data["ceiling"]["unreachable"] == 1 and data["members"] == 2
    assert len(data["fold_accuracies"]) == 1 and 0.0 <= data["equivalent_mean"] <= 1.0
    _, held = validation_rows(25, 5, 0, 0.3)
    assert sorted(p["line"] for p in data["predictions"]) == [int(i) + 1 for i in held]
    bad = runner.invoke(app, ["eval", "seq2seq", "-c", str(tmp_path), "--validate", "1.5"])
    assert bad.exit_code == 2 and "--validate" in bad.output
