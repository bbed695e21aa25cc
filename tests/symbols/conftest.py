"""A small symbol model trained once per session on 25 demonstrations recorded in the five training maps."""

import pytest
import torch

from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.commands.symbols import TRAINING_WORLDS, corridor_scenarios, record_set
from groundplan.planning.domains.corridor import Box, CorridorMap
from groundplan.symbols.demos import load_demos
from groundplan.symbols.hmm import StickyHmmConfig
from groundplan.symbols.pipeline import PipelineConfig, train_symbol_model

CROSS = CorridorMap("cross", (Box(-2.0, -0.5, 6.0, 0.5), Box(-0.5, -3.0, 0.5, 3.0), Box(3.5, -3.0, 4.5, 3.0)))
ROUTES = {"turn_left": (0.0, 90.0), "turn_right": (0.0, -90.0), "corridor_end": (5.5, 0.0),
          "intersection_left": (4.0, 90.0), "intersection_right": (4.0, -90.0)}


@pytest.fixture(scope="session")
def tiny_demos(tmp_path_factory):
    folder = tmp_path_factory.mktemp("demos")
    record_set(corridor_scenarios(TRAINING_WORLDS), 5, folder, seed=0)
    return folder


@pytest.fixture(scope="session")
def tiny_model(tiny_demos):
    torch.set_num_threads(1)
    demos = load_demos(tiny_demos)
    config = PipelineConfig(hmm=StickyHmmConfig(sweeps=40), training=TrainingConfig(epochs=40, batch_size=8))
    model, report = train_symbol_model(demos, config)
    return demos, model, report


@pytest.fixture(scope="session")
def tiny_minilm_model(tiny_demos, tiny_model):
    """``tiny_model`` with its translator trained again on the fine-tuned MiniLM encoder (10 epochs)."""
    import dataclasses

    from groundplan.symbols.translator import SymbolTranslator

    demos, model, report = tiny_model
    usable = [i for i, s in enumerate(report.sequences) if s]
    translator = SymbolTranslator.fit([demos[i].instruction for i in usable], [report.sequences[i] for i in usable],
                                      TrainingConfig(epochs=10, batch_size=8), encoder="minilm-ft")
    return dataclasses.replace(model, translator=translator), [(demos[i].instruction, report.sequences[i]) for i in usable]
