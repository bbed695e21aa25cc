"""The issue's targets on the full 150-demonstration set (slow: about two minutes)."""

import math

import numpy as np
import pytest
import torch

from groundplan.commands.symbols import TRAINING_WORLDS, UNSEEN_WORLDS, corridor_scenarios, record_set, start_of
from groundplan.planning.domains.corridor import BEHAVIOURS
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.symbols.demos import load_demos
from groundplan.symbols.evaluation import map_success, success_table, unseen_phrasing_accuracy
from groundplan.symbols.language import InstructionGenerator
from groundplan.symbols.pipeline import report_f1, train_symbol_model


@pytest.mark.slow
def test_150_demonstrations_translate_unseen_phrasings_and_succeed_on_unseen_maps(tmp_path):
    torch.set_num_threads(1)
    record_set(corridor_scenarios(TRAINING_WORLDS), 30, tmp_path, seed=0)
    demos = load_demos(tmp_path)
    model, report = train_symbol_model(demos)
    assert report_f1(demos, report) >= 0.9
    assert report.symbol_count == 4 and report.adjusted_rand() >= 0.9
    generator, rng = InstructionGenerator(seed=0), np.random.default_rng(1)
    pairs = [(c, b) for b in BEHAVIOURS for c in generator.draw_distinct(b, "test", 6, rng)]
    for behaviour in BEHAVIOURS:
        split = generator.split[behaviour]
        assert len(split["train"]) >= 20 and not set(split["train"]) & set(split["test"])
    accuracy, _ = unseen_phrasing_accuracy(model.translator.translate, pairs, model.references)
    assert accuracy >= 0.9
    unseen = corridor_scenarios(UNSEEN_WORLDS)
    worlds = {s.name: (s.world_data.corridor_map, start_of(s), {b: g.region() for b, g in s.behaviours.items()})
              for s in unseen}
    runs = map_success(model, pairs, worlds, TURTLEBOT_FOOTPRINT, model.references)
    assert len(runs) == 90 and success_table(runs)["success_rate"] >= 0.9
    assert not math.isnan(success_table(runs)["per_world"]["corridor-unseen-3"])
