"""The symbol spec planner: one driveToPose leaf per symbol in turn, success after the last; and in Drake."""

import math

import pytest

from groundplan.planning.domains.corridor import DRIVE_TO_POSE
from groundplan.planning.oomdp import ObjectInstance, OOState
from groundplan.planning.task_spec import SymbolSequenceSpec
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.robots import load_scenario
from groundplan.symbols.symbol_planner import SymbolPlanner


def at(x, y, yaw):
    return OOState([ObjectInstance("agent0", "agent", x=x, y=y, yaw=yaw)])


@pytest.fixture(scope="module")
def unseen():
    return load_scenario("corridor-unseen-1")


def test_each_symbol_in_turn_then_success(tiny_model, unseen):
    _, model, _ = tiny_model
    planner = SymbolPlanner(unseen.world_data.corridor_map, TURTLEBOT_FOOTPRINT, "agent0")
    spec = SymbolSequenceSpec(model.references["intersection_left"], model)
    task = planner.start(spec, at(0.0, 0.0, 0.0))
    first = task.act(at(0.0, 0.0, 0.0))
    assert first.node == DRIVE_TO_POSE
    (x, y, yaw), = first.args
    assert 3.3 < x < 4.3 and abs(y) < 0.2 and abs(yaw) < 0.1  # the crossing ahead
    assert task.act(at(1.0, 0.0, 0.0)) == first  # not there yet: the same leaf
    second = task.act(at(x, y, yaw))
    (x2, y2, yaw2), = second.args
    assert abs(x2 - x) < 0.1 and abs(yaw2 - math.pi / 2) < 0.3  # turned left where it stands
    assert task.act(at(x2, y2, yaw2)) is None
    assert task.status.done and task.status.success


def test_a_spec_without_model_or_symbols_is_refused(unseen):
    planner = SymbolPlanner(unseen.world_data.corridor_map, TURTLEBOT_FOOTPRINT, "agent0")
    with pytest.raises(ValueError, match="no symbol model"):
        planner.start(SymbolSequenceSpec(("k0.0",)), at(0.0, 0.0, 0.0))


def test_turn_left_in_the_drake_station(tiny_model, unseen):
    from groundplan.bench.checks import RobotInRegion
    from groundplan.bench.episode import run_station_episode

    _, model, _ = tiny_model
    spec = model.ground("turn left please").spec
    assert spec.symbols == model.references["turn_left"]
    turned_left = RobotInRegion(unseen.behaviours["turn_left"].region())
    report = run_station_episode(unseen, seed=0, specs=[spec], checks=[turned_left])
    assert report.success and report.true_goal_holds, report.reason
    final = report.trajectory[-1]
    assert not unseen.behaviours["turn_right"].region().holds(final[1], final[2], final[3])
