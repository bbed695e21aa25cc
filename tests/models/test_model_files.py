"""Every model file parses through package://groundplan/... and simulates 0.1 s."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.models import PACKAGE_XML
from groundplan.robots.turtlebot import groundplan_parser
from groundplan.worlds.cleanup_scene import world_sdf
from groundplan.robots import load_scenario

MODELS = PACKAGE_XML.parent
MODEL_FILES = sorted(p for p in MODELS.rglob("*") if p.suffix in (".sdf", ".urdf"))


def _simulate(add) -> None:
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=0.004)
    add(plant)
    plant.Finalize()
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.1)
    assert np.all(np.isfinite(plant.GetPositions(plant.GetMyContextFromRoot(simulator.get_context()))))


def test_there_are_model_files():
    names = {p.name for p in MODEL_FILES}
    assert {"turtlebot.sdf", "block.sdf"} <= names


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: str(p.relative_to(MODELS)))
def test_model_file_parses_by_package_url_and_simulates(path: Path):
    url = f"package://groundplan/{path.relative_to(MODELS).as_posix()}"

    def add(plant):
        instances = groundplan_parser(plant).AddModels(url=url)
        assert instances, url
    _simulate(add)


def test_generated_world_parses_and_simulates():
    scenario = load_scenario()
    _simulate(lambda plant: groundplan_parser(plant).AddModelsFromString(world_sdf(scenario.world_data), "sdf"))
