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
from groundplan.grounding.seq2seq import unseen as unseen_module
from groundplan.grounding.seq2seq.evaluation import FoldResult, cross_validate, fold_indices
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.unseen import UnseenPoint, split_by_formula, unseen_formula_experiment
from ltl_pairs import colour_pairs

torch.set_num_threads(1)
runner = CliRunner()
TINY = dict(hidden_size=16, embedding_size=8)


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


def test_folds_partition_the_colour_pairs(repeat=1):
    parts = fold_indices(11, 3, seed=0)
    assert sorted(np.concatenate(parts).tolist()) == list(range(11))
    assert [len(p) for p in parts] == [4, 4, 3]
    with pytest.raises(ValueError, match="folds"):
        fold_indices(3, 5, seed=0)


def test_cross_validation_scores_every_fold_and_constrained_output_is_always_valid():
    commands, formulas = colour_pairs(repeat=1)
    result = cross_validate(commands, formulas, folds=2, runs=2, training=TrainingConfig(epochs=1, batch_size=4),
                            **TINY)
    assert len(result.folds) == 4
    assert sorted(i for f in result.folds[:2] for i in f.test_indices) == list(range(len(commands)))
    summary = result.summary("constrained")
    assert summary["invalid_rate"] == 0.0
    assert 0.0 <= summary["accuracy_mean"] <= 1.0 and len(summary["fold_accuracies"]) == 4


def test_unseen_split_keeps_train_and_test_formulas_apart():
    _, formulas = colour_pairs(repeat=1)
    train, test = split_by_formula(formulas, 0.5, np.random.default_rng(0))
    assert not {formulas[i] for i in train} & {formulas[i] for i in test}
    assert len(set(formulas[i] for i in train)) == 6 and sorted(train + test) == list(range(len(formulas)))
    point = UnseenPoint(0.5, (0.2, 0.4, 0.6))
    assert point.mean == pytest.approx(0.4)
    assert point.ci95 == pytest.approx(4.302653 * 0.2 / np.sqrt(3), rel=1e-5)


def test_unseen_trials_are_placed_by_job_whatever_order_they_finish_in(monkeypatch):
    """Jobs run (attention, fraction, trial) in order; a fake sweep finishes them backwards and is stopped
    before jobs 1, 6 and 7: each point keeps its own trials, and a fraction with none is left out."""
    commands, formulas = colour_pairs(repeat=1)
    seen = []

    def backwards_then_stopped(function, jobs, workers, backend, address, on_result):
        done = {}
        for index in (5, 4, 3, 2, 0):
            test = jobs[index][1][3]
            predicted = tuple(formulas[i] if index % 2 == 0 else "F R" for i in test)
            done[index] = FoldResult(0, 0, tuple(test), {"constrained": predicted, "greedy": predicted}, 0.0, 0.0,
                                     epochs_used=index)
            on_result(index, done[index])
        return done, True

    monkeypatch.setattr(unseen_module, "collect_sweep", backwards_then_stopped)
    result = unseen_formula_experiment(commands, formulas, fractions=(0.3, 0.6), trials=2,
                                       attentions=("none", "agnostic"), training=TrainingConfig(patience=3),
                                       seed=7, on_trial=lambda kind, fraction, trial, _: seen.append(
                                           (kind, fraction, trial)))
    assert result.interrupted and (result.trials_finished, result.trials_total) == (5, 8)
    none, agnostic = result.curves["none"], result.curves["agnostic"]
    assert [(p.fraction, p.epochs_used, p.accuracies) for p in none] == [(0.3, (0,), (1.0,)),
                                                                         (0.6, (2, 3), (1.0, 0.0))]
    assert [(p.fraction, p.epochs_used, p.accuracies) for p in agnostic] == [(0.3, (4, 5), (1.0, 0.0))]
    assert seen == [("agnostic", 0.3, 1), ("agnostic", 0.3, 0), ("none", 0.6, 1), ("none", 0.6, 0),
                    ("none", 0.3, 0)]


def test_unseen_trials_give_the_same_models_on_one_and_two_workers():
    commands, formulas = colour_pairs(repeat=1)
    runs = []
    for workers in (1, 2):
        predictions = {}
        result = unseen_formula_experiment(
            commands, formulas, fractions=(0.5,), trials=2, attentions=("none", "agnostic"),
            training=TrainingConfig(epochs=6, patience=1, batch_size=4), workers=workers,
            on_trial=lambda kind, fraction, trial, fold: predictions.update({(kind, trial): fold.predictions}),
            **TINY)
        runs.append((result, predictions))
    (one, one_predictions), (two, two_predictions) = runs
    assert not one.interrupted and one.curves == two.curves and one_predictions == two_predictions
    epochs = [e for points in one.curves.values() for p in points for e in p.epochs_used]
    assert len(epochs) == 4 and all(1 <= e <= 6 for e in epochs)


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


def test_cli_corpus_train_eval_and_ground_with_plan(tmp_path: Path):
    data = tmp_path / "corpus"
    result = invoke("ltl-corpus", "--domain", "cleanup-4room", "--size", "60", "--out", str(data))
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


def test_cli_unseen_keeps_a_fixed_epoch_count_and_reports_the_epochs_used(tmp_path: Path):
    commands, formulas = colour_pairs(repeat=1)
    write_corpus(list(zip(commands, formulas)), tmp_path / "corpus", "pairs")
    report = tmp_path / "unseen.json"
    result = invoke("eval", "seq2seq-unseen", "--corpus", str(tmp_path / "corpus"), "-a", "none", "--fractions",
                    "0.5", "--runs", "2", "--patience", "0", "--epochs", "2", "--plot", str(tmp_path / "u.png"),
                    "--json", str(report))
    assert result.exit_code == 0, result.output
    assert "epochs" in result.output and "2 epochs" in result.output
    data = json.loads(report.read_text())
    assert data["patience"] == 0 and not data["interrupted"] and data["trials_finished"] == 2
    assert data["curves"]["none"][0]["epochs_used"] == [2, 2]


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
