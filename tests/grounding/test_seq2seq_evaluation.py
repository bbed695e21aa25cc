"""Cross-validation, the unseen-formula split, the error report, and the seq2seq CLI end to end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.ltl_corpus_gen import write_corpus
from groundplan.grounding.seq2seq.errors import classify_error, error_report
from groundplan.grounding.seq2seq.evaluation import cross_validate, fold_indices
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.unseen import UnseenPoint, split_by_formula, unseen_formula_experiment

torch.set_num_threads(1)
runner = CliRunner()
TINY = dict(hidden_size=16, embedding_size=8)


def corpus() -> tuple[list[str], list[str]]:
    rooms = {"red": "R", "green": "C", "blue": "B"}
    commands, formulas = [], []
    for a, pa in rooms.items():
        for b, pb in rooms.items():
            if a != b:
                commands += [f"go to the {a} room but avoid the {b} room", f"go to {a} then {b}"]
                formulas += [f"& F {pa} G ! {pb}", f"F & {pa} F {pb}"]
    return commands, formulas


def test_error_classes():
    assert classify_error("F & B F C", "F & B F C") is None
    assert classify_error("F & B F C", "F & C F B") == "swapped atoms"
    assert classify_error("F & B F C", "F & B F R") == "wrong atoms"
    assert classify_error("F & B F C", "& F B G ! C") == "wrong structure"
    assert classify_error("F & B F C", "F & B") == "invalid"
    report = error_report(["go to b then c", "a much longer command than the other one is"],
                          ["F & B F C", "F B"], ["F & C F B", "F B"])
    assert report.correct == 1 and report.by_class["swapped atoms"] == 1
    assert [(r.label, r.accuracy) for r in report.by_command_length] == [("0-5", 0.0), ("6-10", 1.0)]
    assert [(r.label, r.count) for r in report.by_formula_length] == [("2", 1), ("5", 1)]


def test_folds_partition_the_corpus():
    parts = fold_indices(11, 3, seed=0)
    assert sorted(np.concatenate(parts).tolist()) == list(range(11))
    assert [len(p) for p in parts] == [4, 4, 3]
    with pytest.raises(ValueError, match="folds"):
        fold_indices(3, 5, seed=0)


def test_cross_validation_scores_every_fold_and_constrained_output_is_always_valid():
    commands, formulas = corpus()
    result = cross_validate(commands, formulas, folds=2, runs=2, training=TrainingConfig(epochs=1, batch_size=4),
                            **TINY)
    assert len(result.folds) == 4
    assert sorted(i for f in result.folds[:2] for i in f.test_indices) == list(range(len(commands)))
    summary = result.summary("constrained")
    assert summary["invalid_rate"] == 0.0
    assert 0.0 <= summary["accuracy_mean"] <= 1.0 and len(summary["fold_accuracies"]) == 4


def test_unseen_split_keeps_train_and_test_formulas_apart():
    _, formulas = corpus()
    train, test = split_by_formula(formulas, 0.5, np.random.default_rng(0))
    assert not {formulas[i] for i in train} & {formulas[i] for i in test}
    assert len(set(formulas[i] for i in train)) == 6 and sorted(train + test) == list(range(len(formulas)))
    point = UnseenPoint(0.5, (0.2, 0.4, 0.6))
    assert point.mean == pytest.approx(0.4)
    assert point.ci95 == pytest.approx(4.302653 * 0.2 / np.sqrt(3), rel=1e-5)


def test_unseen_formula_experiment_runs_each_trial():
    commands, formulas = corpus()
    seen = []
    points = unseen_formula_experiment(commands, formulas, fractions=(0.5,), trials=2,
                                       training=TrainingConfig(epochs=1), on_trial=lambda *a: seen.append(a), **TINY)
    assert len(points) == 1 and len(points[0].accuracies) == 2 and len(seen) == 2


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


def test_cli_corpus_train_eval_and_ground_with_plan(tmp_path: Path):
    data = tmp_path / "corpus"
    result = invoke("ltl-corpus", "--domain", "cleanup-4room", "--count", "60", "--out", str(data))
    assert result.exit_code == 0, result.output
    report = tmp_path / "eval.json"
    result = invoke("eval", "seq2seq", "--corpus", str(data), "--folds", "2", "--runs", "1", "--attention",
                    "agnostic", "--epochs", "1", "--json", str(report))
    assert result.exit_code == 0, result.output
    scores = json.loads(report.read_text())
    assert {"accuracy_mean", "accuracy_std", "invalid_rate"} <= set(scores)
    assert scores["decodings"]["constrained"]["invalid_rate"] == 0.0
    model = tmp_path / "model.pt"
    result = invoke("train", "seq2seq", "--corpus", str(data), "--epochs", "1", "--out", str(model))
    assert result.exit_code == 0, result.output
    # One epoch on 60 commands is not sure of anything: plan whatever it grounds.
    result = invoke("ground", "--model", str(model), "--threshold", "0", "--plan",
                    "go to the blue room but avoid the red room")
    assert "formula" in result.output and "the trace" in result.output
    assert result.exit_code == (0 if "the trace satisfies" in result.output else 1), result.output


def test_cli_errors_name_the_problem(tmp_path: Path):
    write_corpus([("go to red", "F R"), ("go", "F & R")], tmp_path, "bad")
    result = invoke("eval", "seq2seq", "--corpus", str(tmp_path), "--folds", "2")
    assert result.exit_code != 0 and "bad.ml:2" in result.output
    result = invoke("eval", "seq2seq", "--corpus", str(tmp_path), "--attention", "luong")
    assert result.exit_code == 2 and "luong" in result.output
    result = invoke("ltl-corpus", "--out", str(tmp_path / "x"))
    assert result.exit_code == 2 and "--domain" in result.output


def test_the_formula_picks_the_scenario_that_defines_its_propositions():
    from groundplan.grounding.seq2seq.end_to_end import NoScenarioForFormula, scenario_for

    assert scenario_for("& F B G ! R").name == "cleanup-4room"
    assert scenario_for("& G F & S N_red G ! binned_red").name == "pick-place"
    with pytest.raises(NoScenarioForFormula, match="uses Q"):
        scenario_for("F Q")
