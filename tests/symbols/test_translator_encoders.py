"""The symbol translator on its three encoders: the fine-tuned MiniLM learns the instructions and keeps its encoder
through the model file; an old file without the encoder reads as the GRU; the CLI compares models side by side."""

import json

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.symbols.model import load_symbol_model, save_symbol_model
from groundplan.symbols.translator import SymbolTranslator


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args], env={"COLUMNS": "250", "NO_COLOR": "1"})


def test_minilm_ft_learns_the_instructions_and_survives_the_model_file(tiny_minilm_model, tmp_path):
    model, pairs = tiny_minilm_model
    instructions = [c for c, _ in pairs]
    assert model.translator.encoder == "minilm-ft" and model.translator.model.config.encoder == "minilm-ft"
    readings = model.translator.translate(instructions)
    assert sum(r == s for r, (_, s) in zip(readings, pairs)) >= 0.9 * len(pairs)
    loaded = load_symbol_model(save_symbol_model(model, tmp_path / "m.pt"))
    assert loaded.translator.encoder == "minilm-ft"
    before, after = model.translator.translate_scored(instructions), loaded.translator.translate_scored(instructions)
    assert [s for s, _ in after] == [s for s, _ in before]
    assert [p for _, p in after] == pytest.approx([p for _, p in before])


def test_a_file_from_before_the_encoder_choice_reads_as_the_gru(tiny_model):
    _, model, _ = tiny_model
    payload = model.translator.to_payload()
    del payload["encoder"]
    old = SymbolTranslator.from_payload(payload)
    assert old.encoder == "gru" and old.translate(["turn left"]) == model.translator.translate(["turn left"])


def test_an_unknown_encoder_or_glove_with_minilm_is_refused():
    with pytest.raises(ValueError, match="encoder must be one of gru, minilm, minilm-ft"):
        SymbolTranslator.fit(["turn left"], [("k0",)], TrainingConfig(epochs=1), encoder="bert")
    with pytest.raises(ValueError, match="frozen word vectors go with the gru encoder"):
        SymbolTranslator.fit(["turn left"], [("k0",)], TrainingConfig(epochs=1), embeddings=lambda v: None,
                             encoder="minilm-ft")
    result = invoke("train", "symbols", "--demos", "nowhere", "--out", "m.pt", "--encoder", "bert")
    assert result.exit_code == 2 and "--encoder: no translator encoder 'bert'" in result.output, result.output


def test_eval_sets_two_models_side_by_side_with_each_models_misses(tiny_model, tiny_minilm_model, tmp_path):
    gru = save_symbol_model(tiny_model[1], tmp_path / "gru.pt")
    minilm, _ = tiny_minilm_model
    fine_tuned = save_symbol_model(minilm, tmp_path / "minilm.pt")
    result = invoke("ground", "--model", fine_tuned, "turn left please")
    assert result.exit_code == 0 and " -> ".join(minilm.references["turn_left"]) in result.output, result.output
    commands = tmp_path / "commands.tsv"
    commands.write_text("turn left please\tturn_left\ngo to the end of the hallway\tcorridor_end\n"
                        "spin to the right\tintersection_left\n")  # the last is labelled wrong: both models miss it
    out = tmp_path / "eval.json"
    result = invoke("eval", "symbols", "--model", gru, "--model", fine_tuned, "--commands", commands,
                    "--worlds", "corridor-unseen-2", "--drake", 0, "--json", out)
    assert result.exit_code == 0, result.output
    assert "symbol models side by side" in result.output and "commands some model mistranslates" in result.output
    data = json.loads(out.read_text())
    assert [m["encoder"] for m in data["models"]] == ["gru", "minilm-ft"]
    assert all(m["runs"] == 3 and m["translation_accuracy"] <= 2 / 3 for m in data["models"])
    wrong = [m for m in data["misses"] if m["command"] == "spin to the right"]
    assert len(wrong) == 1 and not any(wrong[0]["right"].values())
    assert wrong[0]["expected"]["minilm.pt"] == list(minilm.references["intersection_left"])
