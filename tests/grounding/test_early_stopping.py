"""Early stopping of the seq2seq translator on a held-out split of its training pairs."""

from __future__ import annotations

import json

import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.seq2seq.training import EpochReport, TrainingConfig, epochs_used, validation_split
from groundplan.grounding.seq2seq.translator import LtlTranslator, load_translator, save_translator

from ltl_pairs import colour_pairs

torch.set_num_threads(1)


def test_the_validation_split_is_seeded_and_disjoint():
    config = TrainingConfig(patience=3, validation=0.25, seed=4)
    train, held = validation_split(40, config)
    assert len(held) == 10 and not set(train) & set(held) and len(train) + len(held) == 40
    assert (validation_split(40, config)[1] == held).all()
    assert (validation_split(40, TrainingConfig(patience=3, validation=0.25, seed=5))[1] != held).any()
    train, held = validation_split(40, TrainingConfig())
    assert len(train) == 40 and len(held) == 0


def test_epochs_used_is_the_first_best_held_out_epoch():
    reports = [EpochReport(1, 1.0, 0.1, 0.5, 0.9), EpochReport(2, 0.8, 0.1, 0.9, 0.4),
               EpochReport(3, 0.7, 0.1, 0.9, 0.4), EpochReport(4, 0.6, 0.1, 0.8, 0.3)]
    assert epochs_used(reports) == 2
    assert epochs_used([EpochReport(e, 1.0, 0.1) for e in (1, 2, 3)]) == 3


def test_training_stops_when_held_out_accuracy_stops_improving(tmp_path):
    commands, formulas = colour_pairs()
    seen = []
    config = TrainingConfig(epochs=60, batch_size=8, learning_rate=0.01, patience=2, validation=0.2, seed=1)
    translator = LtlTranslator.fit(commands, formulas, attention="bahdanau", training=config, hidden_size=32,
                                   embedding_size=16, on_epoch=seen.append)
    assert len(seen) < 60 and all(r.validation_accuracy is not None for r in seen)
    best = max(r.validation_accuracy for r in seen)
    assert best == 1.0 and translator.epochs_used == len(seen) - 2
    assert seen[translator.epochs_used - 1].validation_accuracy == best
    loaded = load_translator(save_translator(translator, tmp_path / "m.pt"))
    assert loaded.epochs_used == translator.epochs_used


def test_eval_with_a_model_scores_it_on_a_corpus_it_never_saw(tmp_path):
    runner = CliRunner()
    commands, formulas = colour_pairs()
    train = tmp_path / "train"
    train.mkdir()
    (train / "a.en").write_text("".join(c + "\n" for c in commands))
    (train / "a.ml").write_text("".join(f + "\n" for f in formulas))
    result = runner.invoke(app, ["train", "seq2seq", "--corpus", str(train), "--attention", "bahdanau",
                                 "--epochs", "2", "--patience", "3", "--out", str(tmp_path / "cli.pt")])
    assert result.exit_code == 0, result.output
    assert "early stopping (patience 3, growing to 0.5 x the best epoch, at most 2 epochs)" in result.output
    assert "kept" in result.output
    translator = LtlTranslator.fit(commands, formulas, attention="bahdanau", hidden_size=32, embedding_size=16,
                                   training=TrainingConfig(epochs=25, batch_size=8, learning_rate=0.01, seed=1))
    save_translator(translator, tmp_path / "m.pt")
    test = tmp_path / "test"
    test.mkdir()
    (test / "b.en").write_text("go to the red room but avoid the blue room\ngo to the yellow room\n")
    (test / "b.ml").write_text("& F R G ! B\nF Y\n")
    result = runner.invoke(app, ["eval", "seq2seq", "--corpus", str(test), "--model", str(tmp_path / "m.pt"),
                                 "--json", str(tmp_path / "e.json")])
    assert result.exit_code == 0, result.output
    assert "never saw Y" in result.output
    data = json.loads((tmp_path / "e.json").read_text())
    assert data["commands"] == 2 and data["decodings"]["constrained"]["accuracy"] == 0.5


def test_the_small_corpus_rule_waits_for_its_minimum_and_its_growing_patience():
    """A model that plateaus early still trains to ``min_epochs``; a late best epoch earns a longer patience; the
    learning rate falls on a plateau."""
    config = TrainingConfig(patience=3, patience_growth=0.5, min_epochs=12, lr_decay=0.5)
    assert config.patience_at(2) == 3 and config.patience_at(10) == 5 and config.patience_at(21) == 11
    commands, formulas = colour_pairs()
    seen = []
    training = TrainingConfig(epochs=40, batch_size=8, learning_rate=0.01, patience=1, validation=0.2, seed=1,
                              min_epochs=38)
    LtlTranslator.fit(commands, formulas, attention="bahdanau", training=training, hidden_size=32, embedding_size=16,
                      on_epoch=seen.append)
    assert len(seen) >= 38, "never stopped before min_epochs"
    plain = []
    LtlTranslator.fit(commands, formulas, attention="bahdanau", hidden_size=32, embedding_size=16,
                      training=TrainingConfig(**{**training.to_dict(), "min_epochs": 0}), on_epoch=plain.append)
    assert len(plain) < len(seen), "without the minimum the same run stops sooner"
    for bad in ({"min_epochs": -1}, {"patience_growth": -0.5}, {"lr_decay": 0.0}, {"lr_decay": 1.5}):
        try:
            TrainingConfig(**bad)
        except ValueError as err:
            assert "min_epochs" in str(err)
        else:
            raise AssertionError(f"{bad} was accepted")


def test_eval_seq2seq_cross_validates_a_seeded_subsample(tmp_path):
    commands, formulas = colour_pairs()
    folder = tmp_path / "c"
    folder.mkdir()
    (folder / "a.en").write_text("".join(c + "\n" for c in commands))
    (folder / "a.ml").write_text("".join(f + "\n" for f in formulas))
    args = ["eval", "seq2seq", "--corpus", str(folder), "--folds", "2", "--runs", "1", "--epochs", "3",
            "--subsample", "20", "--min-epochs", "2", "--json"]
    result = CliRunner().invoke(app, args + [str(tmp_path / "s.json")])
    assert result.exit_code == 0, result.output
    assert "a seeded subsample of 20 commands" in result.output and "at least 2 epochs" in result.output
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["commands"] == 20 and data["subsample"] == 20 and data["training"]["min_epochs"] == 2
    lines = sorted({p["line"] for p in data["predictions"]})
    assert len(lines) == 20 and max(lines) <= len(commands)
    result = CliRunner().invoke(app, args[:-1] + ["--subsample", str(len(commands) + 1)])
    flat = "".join(result.output.split()).replace("│", "")
    assert result.exit_code == 2 and "'--subsample'" in flat and "commandsaskedfor" in flat
