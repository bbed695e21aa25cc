"""Worlds and scenarios: the embedded ones load; bad files fail at load naming the file and the key or element."""

import math

import pytest

from groundplan.planning.task_spec import FormulaSpec, GoalSpec
from groundplan.robots import load_scenario
from groundplan.worlds.cleanup_geometry import cell_of_point, wall_segments
from groundplan.worlds.files import WORLDS
from groundplan.worlds.scenario import SCENARIOS, embedded_scenarios
from groundplan.worlds.schema import ScenarioError

DEFAULT = load_scenario()
WORLD = DEFAULT.world_data


def _write(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return path


def _scenario_with_world(tmp_path, world_text: str, scenario_text: str | None = None):
    _write(tmp_path, "world.yaml", world_text)
    text = (scenario_text or (SCENARIOS / "cleanup-3room.yaml").read_text()).replace("world: cleanup-3room", "world: world.yaml")
    return _write(tmp_path, "scenario.yaml", text)


def test_default_is_the_rss2017_three_room_world_of_nine_feet():
    assert math.isclose(8 * WORLD.cell_size, 9 * 0.3048, rel_tol=1e-3)
    assert {r.colour for r in WORLD.rooms} == {"red", "green", "blue"}
    assert WORLD.region_of(DEFAULT.start.x, DEFAULT.start.y) == "room2"
    block = WORLD.block("block0")
    assert cell_of_point(WORLD, block.x, block.y) == (3, 2)
    assert WORLD.region_of(6 * WORLD.cell_size, 4 * WORLD.cell_size) == "door0"
    assert isinstance(DEFAULT.task_spec(), GoalSpec) and DEFAULT.robot == "turtlebot"


def test_embedded_scenarios_load_by_name_with_their_task_kinds():
    assert {"cleanup-3room", "cleanup-4room"} <= set(embedded_scenarios())
    four = load_scenario("cleanup-4room")
    assert isinstance(four.task_spec(), FormulaSpec) and set(four.world_data.labels) == {"R", "C", "B", "Y"}


def test_doorways_are_gaps_in_the_walls():
    c = WORLD.cell_size
    middle = [s for s in wall_segments(WORLD) if s.horizontal and math.isclose(s.line, 4 * c)]
    covered = lambda x: any(s.start <= x <= s.end for s in middle)
    assert not covered(6 * c) and not covered(2 * c) and covered(4 * c)


def test_unknown_key_is_named_with_the_file(tmp_path):
    path = _write(tmp_path, "s.yaml", (SCENARIOS / "cleanup-3room.yaml").read_text() + "colour_scheme: dark\n")
    with pytest.raises(ScenarioError, match=r"s.yaml: colour_scheme: unknown key"):
        load_scenario(path)


def test_wrong_type_is_refused(tmp_path):
    text = (SCENARIOS / "cleanup-3room.yaml").read_text().replace("lidar: {enabled: true,", "lidar: {enabled: maybe,")
    with pytest.raises(ScenarioError, match="enabled"):
        load_scenario(_write(tmp_path, "s.yaml", text))


def test_unknown_scenario_name_lists_the_embedded_ones():
    with pytest.raises(ScenarioError, match="known: .*cleanup-3room"):
        load_scenario("cleanup-99room")


def test_unknown_robot_is_refused():
    with pytest.raises(ScenarioError, match="robot: no robot 'r2d2'"):
        load_scenario("cleanup-3room", robot="r2d2")


def test_block_inside_a_wall_is_refused(tmp_path):
    world = (WORLDS / "cleanup-3room.yaml").read_text().replace("{name: block0, x: 1.03, y: 0.69", "{name: block0, x: 1.03, y: 1.3716")
    with pytest.raises(ScenarioError, match=r"blocks\[0\]: block 'block0' at .* inside a wall"):
        load_scenario(_scenario_with_world(tmp_path, world))


def test_robot_outside_the_map_is_refused(tmp_path):
    text = (SCENARIOS / "cleanup-3room.yaml").read_text().replace("start: {x: 2.06, y: 2.06", "start: {x: 5.0, y: 2.06")
    with pytest.raises(ScenarioError, match=r"start: robot at \(5.0, 2.06\) is outside the map"):
        load_scenario(_write(tmp_path, "s.yaml", text))


def test_bad_layout_names_the_element(tmp_path):
    world = (WORLDS / "cleanup-3room.yaml").read_text().replace("{name: door1, x: 2, y: 4}", "{name: door1, x: 2, y: 2}")
    with pytest.raises(ScenarioError, match="door 'door1'"):
        load_scenario(_scenario_with_world(tmp_path, world))


def test_task_needs_exactly_one_kind_and_a_valid_formula(tmp_path):
    base = (SCENARIOS / "cleanup-4room.yaml").read_text()
    with pytest.raises(ScenarioError, match="exactly one of goal or ltl"):
        load_scenario(_write(tmp_path, "a.yaml", base.replace('task: {ltl: "& F B G ! R"}', "task: {}")))
    with pytest.raises(ScenarioError, match="task"):
        load_scenario(_write(tmp_path, "b.yaml", base.replace('"& F B G ! R"', '"& F B"')))


def test_non_positive_time_step_is_refused(tmp_path):
    text = (SCENARIOS / "cleanup-3room.yaml").read_text().replace("time_step: 0.004", "time_step: -1")
    with pytest.raises(ScenarioError, match=r"plant.time_step: -1.0 s is outside \[1e-05, 0.1\] s"):
        load_scenario(_write(tmp_path, "s.yaml", text))


def test_a_world_file_declares_its_kind(tmp_path):
    text = (WORLDS / "cleanup-3room.yaml").read_text()
    with pytest.raises(ScenarioError, match=r"world\.yaml: no 'kind' key: a world file declares its kind, one of "
                                            r"cleanup, corridor, table"):
        load_scenario(_scenario_with_world(tmp_path, text.replace("kind: cleanup\n", "")))
    with pytest.raises(ScenarioError, match=r"kind 'moon'"):
        load_scenario(_scenario_with_world(tmp_path, text.replace("kind: cleanup", "kind: moon")))
    with pytest.raises(ScenarioError, match=r"world\.yaml: cell_size: unknown key \(known: kind, name, table, bin"):
        load_scenario(_scenario_with_world(tmp_path, text.replace("kind: cleanup", "kind: table")))


def test_files_are_yaml_1_2(tmp_path):
    """``1.0e9`` and ``1e2`` are numbers (YAML 1.1 read them as text), ``yes`` is text."""
    base = (SCENARIOS / "cleanup-3room.yaml").read_text()
    assert load_scenario(_write(tmp_path, "a.yaml", base.replace("max_sim_s: 300", "max_sim_s: 3e2"))).max_sim_s == 300
    with pytest.raises(ScenarioError, match=r"start.x: 1000000000.0 m is outside"):
        load_scenario(_write(tmp_path, "b.yaml", base.replace("start: {x: 2.06", "start: {x: 1.0e9")))
    with pytest.raises(ScenarioError, match=r"lidar.enabled: expected true or false, got 'yes'"):
        load_scenario(_write(tmp_path, "c.yaml", base.replace("enabled: true", "enabled: yes")))


def test_robots_declare_the_world_kinds_they_fit():
    with pytest.raises(ScenarioError, match=r"robot 'baxter' does not fit world 'cleanup-3room': it works in table "
                                            r"worlds, and 'cleanup-3room' is a cleanup world"):
        load_scenario("cleanup-3room", robot="baxter")
