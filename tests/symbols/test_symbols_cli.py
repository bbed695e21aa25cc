"""The symbol verbs on the command line: validation errors exit 2 naming the file, a tiny train-ground-eval."""

import json

import numpy as np
from typer.testing import CliRunner

from groundplan.cli import app

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args], env={"COLUMNS": "200", "NO_COLOR": "1"})


def test_check_of_a_bad_folder_names_the_file(tiny_demos, tmp_path):
    for path in tiny_demos.iterdir():
        (tmp_path / path.name).write_bytes(path.read_bytes())
    assert invoke("record-demos", "--check", tmp_path).exit_code == 0
    np.savez(tmp_path / "odd.npz", observations=np.zeros((3, 270)), t_observations=np.arange(3.0))
    (tmp_path / "odd.txt").write_text("go\n")
    result = invoke("record-demos", "--check", tmp_path)
    assert result.exit_code == 2
    assert "odd.npz: missing array actions, t_actions" in result.output
    result = invoke("train", "symbols", "--demos", tmp_path, "--out", tmp_path / "m.pt")
    assert result.exit_code == 2 and "odd.npz" in result.output


def test_bad_commands_file_names_the_line(tiny_model, tmp_path):
    from groundplan.symbols.model import save_symbol_model

    _, model, _ = tiny_model
    path = save_symbol_model(model, tmp_path / "m.pt")
    commands = tmp_path / "commands.tsv"
    commands.write_text("turn left\tturn_left\ngo forward\tmoonwalk\n")
    result = invoke("eval", "symbols", "--model", path, "--commands", commands, "--drake", 0)
    assert result.exit_code == 2 and "commands.tsv:2: behaviour 'moonwalk'" in result.output
    commands.write_text("turn left\tturn_left\n")
    result = invoke("eval", "symbols", "--model", path, "--commands", commands, "--worlds", "cleanup-3room")
    assert result.exit_code == 2 and "not a corridor scenario" in result.output


def test_ground_and_map_eval(tiny_model, tmp_path):
    from groundplan.symbols.model import save_symbol_model

    _, model, _ = tiny_model
    path = save_symbol_model(model, tmp_path / "m.pt")
    result = invoke("ground", "--model", path, "turn right please")
    assert result.exit_code == 0, result.output
    assert " -> ".join(model.references["turn_right"]) in result.output
    commands = tmp_path / "commands.tsv"
    commands.write_text("turn right please\tturn_right\ngo to the end of the hallway\tcorridor_end\n")
    out = tmp_path / "eval.json"
    result = invoke("eval", "symbols", "--model", path, "--commands", commands, "--worlds", "corridor-unseen-2",
                    "--drake", 0, "--json", out)
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert set(data) >= {"models", "misses", "provenance"} and len(data["models"]) == 1
    assert set(data["models"][0]) >= {"success_rate", "translation_accuracy", "per_world", "per_behaviour", "encoder"}
    assert data["models"][0]["per_world"].keys() == {"corridor-unseen-2"}
