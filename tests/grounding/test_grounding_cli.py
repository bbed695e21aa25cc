"""``groundplan train grounding``, ``ground``, ``eval grounding`` and ``bench response`` on a tiny corpus."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from groundplan.cli import app

runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


def test_help():
    for verb in (["train", "grounding"], ["ground"], ["eval", "grounding"], ["bench", "response"]):
        result = invoke(*verb, "--help")
        assert result.exit_code == 0, result.output
        assert "Examples" in result.output


def test_train_then_ground_then_plan(tmp_path, tiny_cleanup_corpus):
    model = tmp_path / "m.pt"
    result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--arch", "single-rnn", "--epochs", "30",
                    "--out", str(model))
    assert result.exit_code == 0, result.output
    assert "30/30" in result.output and model.is_file()
    result = invoke("ground", "--model", str(model), "go up one step", "--plan")
    assert result.exit_code == 0, result.output
    assert "L0" in result.output and "goNorth" in result.output and "goal reached" in result.output
    result = invoke("ground", "--model", str(model), "", "--threshold", "0.99")
    assert result.exit_code == 0, result.output
    assert "unsure" in result.output
    result = invoke("ground", "--model", str(model), "--corpus", str(tiny_cleanup_corpus), "go to the green room")
    assert result.exit_code == 0, result.output
    assert "agent0" in result.output


def test_eval_writes_tables_and_confusion(tmp_path, tiny_cleanup_corpus):
    out = tmp_path / "eval.json"
    confusion = tmp_path / "confusion.json"
    result = invoke("eval", "grounding", "--corpus", str(tiny_cleanup_corpus), "--folds", "3", "--runs", "1", "--arch", "ibm2",
                    "--workers", "1", "--json", str(out), "--confusion", str(confusion))
    assert result.exit_code == 0, result.output
    assert "IBM Model 2" in result.output and "train on one level" in result.output
    data = json.loads(out.read_text())
    assert set(data["models"]["ibm2"]) >= {"level_accuracy", "reward_accuracy", "level_accuracy_std", "reward_accuracy_std"}
    assert "L1->L2" in data["train_on_one_level"]["ibm2"]
    assert "ceiling" in result.output and "errors by kind" in result.output
    assert data["ceiling"]["unreachable"] == 0 and data["ceiling"]["reward_ceiling"] == 1.0
    errors = {row["kind"]: row["count"] for row in data["models"]["ibm2"]["errors"]}
    assert sum(errors.values()) == round(33 * (1 - data["models"]["ibm2"]["reward_accuracy"]))
    assert sum(row["count"] for row in json.loads(confusion.read_text())["ibm2"]) == 33
    assert "LTL reading" in result.output
    assert data["models"]["ibm2"]["ltl_reading"]["commands"] == 27  # the tiny corpus's 33 less its 6 single steps
    mistakes = data["models"]["ibm2"]["mistakes"]
    assert len(mistakes) == sum(errors.values())
    for m in mistakes:  # each names its corpus line, which holds that text; the prediction differs from the gold label
        file, line = m["where"].rsplit(":", 1)
        level = m["gold"].split()[0]
        assert file.endswith(f"{level}.ml") and m["predicted"] != m["gold"] and m["run"] == 0
        assert (tiny_cleanup_corpus / f"{level}.en").read_text().splitlines()[int(line) - 1] == m["text"]


def test_clear_errors(tmp_path, tiny_cleanup_corpus):
    result = invoke("eval", "grounding", "--corpus", str(tmp_path / "nowhere"))
    assert result.exit_code == 2 and "neither a corpus directory" in result.output
    result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--arch", "gpt")
    assert result.exit_code == 2 and "unknown model 'gpt'" in result.output
    result = invoke("ground", "--model", str(tmp_path / "missing.pt"), "hello")
    assert result.exit_code == 2 and "does not exist" in result.output
    (tmp_path / "bad.txt").write_text("chair 1 2\nroom 1\n")
    result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--glove", str(tmp_path / "bad.txt"))
    assert result.exit_code == 2 and "bad.txt:2: word 'room' has 1 components" in result.output
    result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--arch", "ibm2", "--glove", str(tmp_path / "bad.txt"))
    assert result.exit_code == 2 and "has none" in result.output
    (tiny_cleanup_corpus / "L1.ml").write_text("agentInRegion agent0 room0\n")
    result = invoke("eval", "grounding", "--corpus", str(tiny_cleanup_corpus))
    assert result.exit_code == 2 and "L1.en has 9 lines but" in result.output


def test_an_ensemble_trains_grounds_and_is_refused_when_malformed(tmp_path, tiny_cleanup_corpus):
    model = tmp_path / "ensemble.pt"
    result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--arch", "single-rnn*2", "--epochs", "30",
                    "--out", str(model))
    assert result.exit_code == 0, result.output
    assert "Single-RNN, 2 seeds" in result.output and "60/60" in result.output
    result = invoke("ground", "--model", str(model), "go up one step", "--plan")
    assert result.exit_code == 0, result.output
    assert "goNorth" in result.output and "goal reached" in result.output
    for bad in ("single-rnn*1", "ibm2*2", "single-rnn*x"):
        result = invoke("train", "grounding", "--corpus", str(tiny_cleanup_corpus), "--arch", bad, "--out", str(model))
        assert result.exit_code == 2 and "--arch" in result.output, result.output
