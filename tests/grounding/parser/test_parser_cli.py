"""``train parser``, ``eval parser``, ``parser lexicon`` and ``ground`` with a parser model, on a corpus slice."""

from __future__ import annotations

import json
from collections import Counter

import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.grounders import ParserGrounder, load_grounder
from groundplan.grounding.model_file import ModelFileError

runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


@pytest.fixture(scope="module")
def trained(corpus_slice, tmp_path_factory):
    model = tmp_path_factory.mktemp("parser") / "model.pt"
    result = invoke("train", "parser", "--corpus", str(corpus_slice), "--epochs", "2", "--out", str(model))
    assert result.exit_code == 0, result.output
    return model


@pytest.fixture()
def state_file(corpus_slice, tmp_path):
    row = json.loads(corpus_slice.read_text().splitlines()[0])
    path = tmp_path / "state.json"
    path.write_text(json.dumps(row["demos"][0]["pre"]) + "\n")
    return path


def test_help():
    for verb in (["train", "parser"], ["eval", "parser"], ["bench", "parser"], ["parser", "lexicon"]):
        result = invoke(*verb, "--help")
        assert result.exit_code == 0 and "Examples" in result.output, result.output


def test_model_file_round_trip(trained):
    grounder = load_grounder(trained)
    assert isinstance(grounder, ParserGrounder)
    payload = torch.load(trained, weights_only=True)
    assert len(grounder.model.lexicon) == len(payload["lexicon"])
    assert grounder.model.weights == dict(zip(payload["weights"]["names"], payload["weights"]["values"].tolist()))


def test_a_tampered_model_file_is_refused_naming_the_entry(trained, tmp_path):
    payload = torch.load(trained, weights_only=True)
    payload["lexicon"][0][1] = ["teleport"]
    bad = tmp_path / "bad.pt"
    torch.save(payload, bad)
    with pytest.raises(ModelFileError, match="bad.pt.*lexicon entry 0"):
        load_grounder(bad)


def test_ground_prints_parses_goal_and_plan(trained, state_file):
    result = invoke("ground", "--model", str(trained), "--state", str(state_file), "--plan", "go to the green room")
    assert result.exit_code == 0, result.output
    assert "parse 1" in result.output and "(in agent0 room1)" in result.output
    assert "AMDP goal: agentInRoom agent0 room1" in result.output and "goal reached" in result.output


def test_no_parse_shows_the_partial_parses_and_exits_1(trained, state_file):
    result = invoke("ground", "--model", str(trained), "--state", str(state_file), "the green wibble quux")
    assert result.exit_code == 1, result.output
    assert "no parse" in result.output and "partial: 'the green" in result.output


def test_a_malformed_state_file_names_the_key(trained, tmp_path):
    path = tmp_path / "state.json"
    path.write_text(json.dumps({"objects": {"agent0": {"class": "agent", "x": 1, "y": 1}}}) + "\n")
    result = invoke("ground", "--model", str(trained), "--state", str(path), "go to the green room")
    assert result.exit_code == 2
    assert "line 1" in result.output and "'direction'" in result.output


def test_a_malformed_corpus_line_names_the_line_and_key(corpus_slice, tmp_path):
    lines = corpus_slice.read_text().splitlines()
    row = json.loads(lines[1])
    del row["demos"][2]["post"]["objects"]["room0"]["top"]
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join([lines[0], json.dumps(row), *lines[2:]]) + "\n")
    result = invoke("eval", "parser", "--corpus", str(bad), "--folds", "2")
    assert result.exit_code == 2
    assert "line 2" in result.output and "demos[2].post" in result.output and "'top'" in result.output


def test_eval_writes_the_scores(trained, corpus_slice, tmp_path):
    out = tmp_path / "eval.json"
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--model", str(trained), "--json", str(out))
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert {"precision", "recall", "f1", "folds", "wall_s", "failures", "provenance"} <= set(data)
    assert set(data["failures"]) == {"no_parse", "top_invalid", "valid_below_invalid"}
    assert 0.0 < data["recall"] <= data["precision"] <= 1.0
    outcomes = data["outcomes"]  # one per command, in corpus order, agreeing with the counts
    texts = [json.loads(line)["command"] for line in corpus_slice.read_text().splitlines() if line.strip()]
    assert [o["text"] for o in outcomes] == texts
    kinds = Counter(o["outcome"] for o in outcomes)
    assert kinds["correct"] == round(data["recall"] * len(texts)) and all(kinds[k] == n for k, n in data["failures"].items())
    assert all((o["top"] is None) == (o["outcome"] == "no_parse") for o in outcomes)


def test_lexicon_dump(trained):
    result = invoke("parser", "lexicon", "--model", str(trained))
    assert result.exit_code == 0, result.output
    assert "lexemes" in result.output and "skip" in result.output


def test_eval_needs_one_of_model_and_folds(corpus_slice):
    result = invoke("eval", "parser", "--corpus", str(corpus_slice))
    assert result.exit_code == 2 and "exactly one of" in result.output


def test_cross_validation_folds_run_in_workers_with_the_same_scores(corpus_slice, tmp_path):
    outputs = []
    for workers in ("1", "2"):
        out = tmp_path / f"cv{workers}.json"
        result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--folds", "2", "--epochs", "2",
                        "--workers", workers, "--json", str(out))
        assert result.exit_code == 0, result.output
        outputs.append(json.loads(out.read_text()))
    one, two = outputs
    assert two["workers"] == 2 and not two["interrupted"]
    assert [f["fold"] for f in two["folds"]] == [1, 2]
    for key in ("precision", "recall", "f1", "failures"):
        assert one[key] == two[key]
    assert [(f["correct"], f["parsed"], f["lexicon"]) for f in one["folds"]] == \
        [(f["correct"], f["parsed"], f["lexicon"]) for f in two["folds"]]
    assert one["outcomes"] == two["outcomes"] and {o["fold"] for o in one["outcomes"]} == {1, 2}
