"""A Turtlebot scenario built from a real ICRA 2018 state runs logical goals in the station (AMDP and A*)."""

from __future__ import annotations

import json

import pytest

from groundplan.datasets import ICRA2018_CORPUS
from groundplan.planning.task_spec import parse_logical_spec
from groundplan.bench.episode import run_station_episode
from groundplan.worlds.state_world import scenario_from_state
from groundplan.worlds.schema import ScenarioError

PRE = json.loads(ICRA2018_CORPUS.read_text().splitlines()[0])["demos"][0]["pre"]


@pytest.fixture()
def state_file(tmp_path):
    path = tmp_path / "state.json"
    path.write_text(json.dumps(PRE) + "\n")
    return path


def test_the_world_is_the_state_laid_out_in_metres(state_file):
    scenario = scenario_from_state(state_file)
    world = scenario.world_data
    assert {r.name for r in world.rooms} == {"room0", "room1", "room2"}
    block = world.block("block0")
    assert (block.x, block.y) == pytest.approx((2 * world.cell_size, 2 * world.cell_size))
    assert (scenario.start.x, scenario.start.y, scenario.start.yaw_deg) == pytest.approx(
        (5 * world.cell_size, 2 * world.cell_size, -90.0))


@pytest.mark.parametrize("form, leaf", [
    ("(in agent (the (lambda $0 e (and (room $0) (green $0)))))", "agentToRegion"),  # reduced to the AMDP
    ("(near agent (the chair))", "gridStep"),  # A* on the grid
])
def test_a_logical_goal_runs_to_success_in_the_station(state_file, form, leaf):
    report = run_station_episode(scenario_from_state(state_file), specs=[parse_logical_spec(form)])
    assert report.success, report.reason
    assert any(leaf in " ".join(stack) for _, stack in report.stack_history)


def test_a_malformed_state_names_the_line_and_key(tmp_path):
    path = tmp_path / "bad.json"
    broken = json.loads(json.dumps(PRE))
    del broken["objects"]["door0"]["left"]
    path.write_text(json.dumps(broken) + "\n")
    with pytest.raises(ScenarioError, match="line 1.*door0.*'left'"):
        scenario_from_state(path)
