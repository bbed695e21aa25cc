"""Bad scenario and world files (the issue-17 probe's file class): refused at load, naming the file and the key.

Every value is checked against its schema's type and range before anything is built; YAML that cannot be read,
and files that are not text, are refused with the file named; ``demo`` exits 2 before building a station.
"""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.robots import load_scenario
from groundplan.worlds.files import WORLDS
from groundplan.worlds.scenario import SCENARIOS
from groundplan.worlds.schema import ScenarioError


def invoke(*args: str):
    result = CliRunner().invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    return result


BASE = (SCENARIOS / "cleanup-3room.yaml").read_text()
WORLD = (WORLDS / "cleanup-3room.yaml").read_text()

SCENARIO_CASES = [
    ("time_step: 0.004", "time_step: 1.0e-12", "plant.time_step"),
    ("planner_rate_hz: 10", "planner_rate_hz: 1.0e+12", "planner_rate_hz"),
    ("rate_hz: 30", "rate_hz: 1.0e+12", "lidar.rate_hz"),
    ("time_step: 0.004}\nplanner_rate_hz: 10\nplanning_latency_s: 0.1\nmax_sim_s: 300",
     "time_step: 1.0e-4}\nplanner_rate_hz: 10\nplanning_latency_s: 0.1\nmax_sim_s: 80000.0", "budget of 2e+08"),
    ("enabled: true", 'enabled: "maybe"', "lidar.enabled: expected true or false"),
    ("x: 2.06", 'x: "two"', "start.x: expected a number"),
    ("max_sim_s: 300", "max_sim_s: 1e308", "max_sim_s: 1e+308 s is outside"),
    ("x: 2.06", "x: 1.0e9", "start.x: 1000000000.0 m is outside"),
    ("planner_rate_hz: 10", "planner_rate_hz: 1.0e12", "planner_rate_hz: 1000000000000.0 Hz is outside"),
    ("{goal: blockInRoom block0 roomIsBlue}", "{goal: 42}", "task.goal: expected text"),
    ("rays: 270", "rays: -5", "lidar.rays"),
    ("rays: 270", "rays: 2.5", "lidar.rays: expected a whole number"),
    ("noise_std: 0.01", "noise_std: .nan", "lidar.noise_std: expected a finite number"),
    ("lidar:", "lidar: 5\nx_lidar:", "lidar: expected a mapping"),
    ("robot: turtlebot", "robot: [turtlebot]", "robot: expected text"),
    ("max_sim_s: 300", "max_sim_s: 300\nperturbation: {after_push_s: \"soon\"}", "perturbation.after_push_s"),
    ("max_sim_s: 300", "max_sim_s: 300\ncolour_scheme: dark", "colour_scheme: unknown key"),
]


@pytest.mark.parametrize("old, new, named", SCENARIO_CASES)
def test_bad_scenario_values_are_refused_at_load_with_the_key_named(tmp_path, old, new, named):
    assert old in BASE
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace(old, new, 1))
    with pytest.raises(ScenarioError, match="bad.yaml: ") as err:
        load_scenario(str(path))
    assert named in str(err.value)


@pytest.mark.parametrize("old, new, named", [
    ("cell_size: 0.3429", "cell_size: 1000", "cell_size"),
    ("cell_size: 0.3429", 'cell_size: "big"', "cell_size: expected a number"),
    ("door_width: 0.45", "door_width: -1", "door_width"),
    ("tag_id: 1", "tag_id: 100000", "blocks[0].tag_id"),
    ("rooms:\n", "rooms: 5\nx_rooms:\n", "rooms: expected a list"),
])
def test_bad_world_values_are_refused_at_load(tmp_path, old, new, named):
    assert old in WORLD
    (tmp_path / "w.yaml").write_text(WORLD.replace(old, new, 1))
    path = tmp_path / "s.yaml"
    path.write_text(BASE.replace("world: cleanup-3room", "world: w.yaml"))
    with pytest.raises(ScenarioError, match="w.yaml: ") as err:
        load_scenario(str(path))
    assert named in str(err.value)


@pytest.mark.parametrize("content", [b"\x00\x01\xff garbage: [", b"- just\n- a list\n", b"", b"key: [unclosed"])
def test_unreadable_scenario_files_are_refused(tmp_path, content):
    path = tmp_path / "bad.yaml"
    path.write_bytes(content)
    with pytest.raises(ScenarioError, match="bad.yaml"):
        load_scenario(str(path))


def test_an_unreadable_world_file_is_refused(tmp_path):
    (tmp_path / "w.yaml").write_bytes(b"name: \xff\xfe\x00")
    path = tmp_path / "s.yaml"
    path.write_text(BASE.replace("world: cleanup-3room", "world: w.yaml"))
    with pytest.raises(ScenarioError, match="w.yaml"):
        load_scenario(str(path))


def test_demo_refuses_a_bad_scenario_before_building_anything(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace("time_step: 0.004", "time_step: 1.0e-12"))
    result = invoke("demo", "--headless", "--scenario", str(path))
    assert result.exit_code == 2 and "plant.time_step" in result.output
