"""Synthetic to real (Pan et al. 2023): trained on generated commands and K real ones, tested on the rest."""

from __future__ import annotations

import json

import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.transfer import annotated_rows, synthetic_to_real

from ltl_pairs import colour_pairs

torch.set_num_threads(1)

REAL = ["please head to the red room and stay out of the blue one", "visit the green room, then the red room",
        "go into the blue room but never the green room", "red room first and then green",
        "move to the green room but keep away from red", "go blue then red"]
REAL_FORMULAS = ["& F R G ! B", "F & C F R", "& F B G ! C", "F & R F C", "& F C G ! R", "F & B F R"]


def test_the_annotations_are_a_seeded_draw_and_the_test_is_the_rest():
    annotated, test = annotated_rows(10, 3, seed=4)
    assert len(annotated) == 3 and len(test) == 7 and not set(annotated) & set(test)
    assert (annotated_rows(10, 3, seed=4)[0] == annotated).all()
    assert (annotated_rows(10, 3, seed=5)[0] != annotated).any()
    with pytest.raises(ValueError, match="annotate"):
        annotated_rows(10, 10, seed=0)


def test_runs_train_on_the_synthetic_corpus_and_k_real_commands_and_test_on_the_rest():
    commands, formulas = colour_pairs()
    training = TrainingConfig(epochs=30, batch_size=8, learning_rate=0.01, seed=1)
    result = synthetic_to_real(commands, formulas, REAL, REAL_FORMULAS, annotate=2, runs=2, training=training,
                               hidden_size=32, embedding_size=16)
    assert len(result.folds) == 2 and result.references == tuple(REAL_FORMULAS)
    for fold in result.folds:
        assert len(fold.test_indices) == 4 and max(fold.test_indices) < len(REAL)
    assert result.folds[0].test_indices != result.folds[1].test_indices
    assert result.summary("constrained")["accuracy_mean"] >= 0.5, "the generated language carries over"


def test_eval_seq2seq_reads_a_real_corpus_with_a_synthetic_training_corpus(tmp_path):
    commands, formulas = colour_pairs()
    for name, (c, f) in {"syn": (commands, formulas), "real": (REAL, REAL_FORMULAS)}.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "a.en").write_text("".join(x + "\n" for x in c))
        (tmp_path / name / "a.ml").write_text("".join(x + "\n" for x in f))
    args = ["eval", "seq2seq", "--corpus", str(tmp_path / "real"), "--train-corpus", str(tmp_path / "syn"),
            "--annotate", "1", "--runs", "1", "--epochs", "3", "--patience", "0", "--json", str(tmp_path / "t.json")]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads((tmp_path / "t.json").read_text())
    assert data["annotate"] == 1 and data["train_corpus"].endswith("syn") and len(data["predictions"]) == 5
    result = CliRunner().invoke(app, ["eval", "seq2seq", "--corpus", str(tmp_path / "real"), "--annotate", "2"])
    assert result.exit_code == 2 and "--train-corpus" in "".join(result.output.split()).replace("│", "")
