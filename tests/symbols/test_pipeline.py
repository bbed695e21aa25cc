"""The symbol pipeline end to end on a tiny demonstration set, the model file, and planning on another map."""

import math

import pytest
import torch

from groundplan.grounding.grounders import load_grounder
from groundplan.symbols.grounder import ALL_READERS
from groundplan.grounding.model_file import ModelFileError
from groundplan.planning.domains.corridor import BEHAVIOURS
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.symbols.model import load_symbol_model, save_symbol_model
from groundplan.symbols.pipeline import report_f1
from groundplan.symbols.planning import NoSymbolTarget, plan_sequence, symbol_regions
from groundplan.robots import load_scenario


def test_skills_symbols_and_sequences_match_the_demonstrated_structure(tiny_model):
    demos, model, report = tiny_model
    assert len(model.skills) == 3  # straight, turn left, turn right
    assert report_f1(demos, report) >= 0.8
    assert report.symbol_count == 4 and report.adjusted_rand() > 0.9
    refs = model.references
    assert len(refs["intersection_left"]) == 2 and refs["intersection_left"][0] == refs["intersection_right"][0]
    assert refs["intersection_left"][1] == refs["turn_left"][0] and refs["intersection_right"][1] == refs["turn_right"][0]
    assert refs["corridor_end"] != refs["intersection_left"][:1]


def test_model_file_round_trip_grounds_the_same(tiny_model, tmp_path):
    _, model, _ = tiny_model
    path = save_symbol_model(model, tmp_path / "symbols.pt")
    grounder = load_grounder(path, readers=ALL_READERS)
    assert grounder.kind == "symbols"
    text = "go straight and turn left at the intersection"
    assert grounder.ground(text).spec.symbols == model.ground(text).spec.symbols
    payload = torch.load(path, weights_only=True)
    payload["format_version"] = 99
    torch.save(payload, tmp_path / "old.pt")
    with pytest.raises(ModelFileError, match="format version 99"):
        load_symbol_model(tmp_path / "old.pt")


@pytest.fixture(scope="module")
def unseen():
    return load_scenario("corridor-unseen-1")


@pytest.mark.parametrize("behaviour", BEHAVIOURS)
def test_planned_to_the_behaviours_region_on_an_unseen_map(tiny_model, unseen, behaviour):
    _, model, _ = tiny_model
    scenario = unseen
    start = (scenario.start.x, scenario.start.y, math.radians(scenario.start.yaw_deg))
    targets = plan_sequence(model, model.references[behaviour], scenario.world_data.corridor_map,
                            TURTLEBOT_FOOTPRINT, start)
    assert scenario.behaviours[behaviour].region().holds(*targets[-1])


def test_a_symbol_its_skill_never_reaches_is_reported(tiny_model, unseen):
    _, model, _ = tiny_model
    corridor = unseen.world_data.corridor_map
    dead_end = model.references["corridor_end"][0]
    with pytest.raises(NoSymbolTarget, match="never enters its region"):
        plan_sequence(model, [dead_end], corridor, TURTLEBOT_FOOTPRINT, (0.0, 0.0, math.pi / 2 + 0.4))


def test_grounded_regions_are_small_parts_of_the_map(tiny_model):
    _, model, _ = tiny_model
    corridor = load_scenario("corridor-unseen-2").world_data.corridor_map
    poses, fires = symbol_regions(model, corridor, spacing=0.2, headings=12)
    for symbol, mask in fires.items():
        assert 0 < mask.sum() < 0.05 * len(poses), symbol
