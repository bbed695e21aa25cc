"""The LTL spec planner in the continuous four-room world: product plans on the grid state, keep-out
regions for OMPL, and two Drake episodes checked on the true trajectory (footprint and region trace)."""

import copy
import dataclasses
import math

import numpy as np
import pytest

from groundplan.planning.amdp import Invocation
from groundplan.planning.domains.cleanup import X, Y
from groundplan.planning.task_spec import parse_formula_spec
from groundplan.robots.skills import Observation, SkillStatus
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.robots.turtlebot_module import TurtlebotModule, keep_out_rectangle, turtlebot_skill_table
from groundplan.worlds.cleanup_geometry import region_centre
from groundplan.bench.episode import random_starts, run_station_episode
from groundplan.bench.formulas import (globally_forbidden, region_trace, trace_satisfies,
                                              trajectory_violations)
from groundplan.planning.spec_planners.region_formula import formula_planner
from groundplan.robots import load_scenario

SCENARIO = load_scenario("cleanup-4room")
WORLD = SCENARIO.world_data
TEMPLATE = WORLD.state_template("agent0")
RED = "room_red"


def spec(text, semantics="exact"):
    return parse_formula_spec(text, tuple(WORLD.labels), semantics)


def at(region):
    """The grid state with the agent in ``region``."""
    x, y = WORLD.layout.region_cells[region][0]
    return TEMPLATE.replace(TEMPLATE.object("agent0").with_values(**{X: x, Y: y}))


def leaves(text, start):
    """Follow the planner's leaves region to region from ``start`` until it stops; the task and its leaves."""
    planner = formula_planner(WORLD, "agent0")
    task, here, seen = planner.start(spec(text), at(start)), start, []
    while (leaf := task.act(at(here))) is not None and len(seen) < 20:
        seen.append(leaf)
        here = leaf.args[0]
    return task, seen


def test_sequence_from_red_goes_to_green_then_blue():
    task, seen = leaves("F & C F B", RED)
    route = [leaf.args[0] for leaf in seen]
    assert route[:2] == ["door_red_green", "room_green"] and route[-1] == "room_blue" and len(route) == 6
    assert all(leaf.node == "agentToRegion" and len(leaf.args) == 1 for leaf in seen), "nothing to keep out of"
    assert task.status.done and task.status.success


def test_avoidance_routes_around_red_and_names_it_in_every_leaf():
    task, seen = leaves("& F B G ! R", "room_green")
    assert seen == [Invocation("agentToRegion", (r, RED)) for r in
                    ("door_green_yellow", "room_yellow", "door_blue_yellow", "room_blue")]
    assert task.status.success


def test_a_doorway_into_a_forbidden_room_is_never_chosen():
    _, seen = leaves("& F B G ! R", "door_red_green")
    assert [leaf.args[0] for leaf in seen][:1] == ["room_green"], "leave the red doorway, not through red"
    assert not {"door_red_blue", "door_red_green", RED} & {leaf.args[0] for leaf in seen}


@pytest.mark.parametrize("text, start, reason", [
    ("& F R G ! R", "room_green", "unsatisfiable"),
    ("& F B G & ! R ! Y", "room_green", "no region path"),
    ("& F B G ! R", RED, "violates"),
])
def test_failures_say_why(text, start, reason):
    task, seen = leaves(text, start)
    assert seen == [] and task.status.done and not task.status.success and reason in task.status.reason


def test_automaton_advances_on_region_changes_and_copies_are_independent():
    planner = formula_planner(WORLD, "agent0")
    task = planner.start(spec("F & C F B"), at("room_yellow"))
    task.act(at("room_yellow"))
    q_yellow = task.q
    assert task.act(at("door_green_yellow")).args == ("room_green",) and task.q == q_yellow
    twin = copy.deepcopy(task)
    twin.act(at("room_green"))
    assert twin.q != q_yellow and task.q == q_yellow and task.visited == ["room_yellow", "door_green_yellow"]
    assert twin.act(at("room_green")).args == ("door_green_yellow",), "same region: no second C step"
    assert twin.act(at("room_blue")) is None and twin.status.success and not task.status.done


def test_refusals():
    planner = formula_planner(WORLD, "agent0")
    with pytest.raises(ValueError, match="GLTL"):
        planner.start(spec("F B", "gltl"), at(RED))
    with pytest.raises(ValueError, match="Z: no room"):
        planner.start(parse_formula_spec("F Z"), at(RED))
    assert formula_planner(dataclasses.replace(WORLD, labels={}), "agent0") is None


def test_keep_out_rooms_of_a_formula():
    assert globally_forbidden(WORLD, spec("& F B G ! R").formula) == (RED,)
    assert globally_forbidden(WORLD, spec("F & C F B").formula) == ()


def test_footprint_check_sees_prongs_through_a_doorway():
    centre_in_red = (*region_centre(WORLD, RED), 0.0)
    prongs_through_the_door = (1.62, 0.60, 0.9 * math.pi)   # centre in green, prong tips past red's wall face
    clear = (2.06, 0.69, 0.0)
    hits = trajectory_violations(WORLD, [clear, centre_in_red, prongs_through_the_door], [RED])
    assert hits == [(1, RED), (2, RED)]


def test_region_trace_satisfaction():
    through_red = [(*region_centre(WORLD, r), 0.0) for r in
                   ("room_green", "room_green", "door_red_green", RED, "door_red_blue", "room_blue")]
    assert region_trace(WORLD, through_red) == ["room_green", "door_red_green", RED, "door_red_blue", "room_blue"]
    assert trace_satisfies(WORLD, spec("F & C F B").formula, through_red)
    assert not trace_satisfies(WORLD, spec("& F B G ! R").formula, through_red)


def test_keep_out_shrinks_to_the_floor_and_then_gives_up():
    far = keep_out_rectangle(WORLD, RED, TURTLEBOT_FOOTPRINT, (2.2, 0.69, 0.0), 0.02, 0.02)
    assert far.half_length == pytest.approx(2 * WORLD.cell_size + 0.02)
    near = keep_out_rectangle(WORLD, RED, TURTLEBOT_FOOTPRINT, (1.645, 0.69, math.pi), 0.02, 0.02)
    assert 2 * WORLD.cell_size - WORLD.wall_thickness / 2 < near.half_length < 2 * WORLD.cell_size
    assert keep_out_rectangle(WORLD, RED, TURTLEBOT_FOOTPRINT, (1.62, 0.60, 0.9 * math.pi), 0.02, 0.02) is None


def test_navigation_keeps_the_footprint_out_of_named_rooms():
    """From beside the red doorway, some OMPL paths to the green-yellow door swing the prongs into red;
    naming red in the leaf keeps every one out."""
    navigate = turtlebot_skill_table(WORLD)["agentToRegion"]
    obs = Observation(0.0, np.array([1.515, 0.802, 1.23]), {})

    def touching(args, seed):
        skill = navigate(Invocation("agentToRegion", args), obs, seed)
        skill.step(obs)
        return bool(trajectory_violations(WORLD, skill.path.poses, [RED]))

    assert any(touching(("door_green_yellow",), seed) for seed in range(16))
    assert not any(touching(("door_green_yellow", RED), seed) for seed in range(16))


@pytest.mark.parametrize("text", ["& F B G ! R", "F & C F B"])
def test_episode_satisfies_the_formula_on_the_continuous_trajectory(text):
    scenario = random_starts(SCENARIO, 0, robot_outside=(RED,))
    s = scenario.start
    assert not trajectory_violations(WORLD, [(s.x, s.y, s.yaw)], [RED])
    report = run_station_episode(scenario, seed=0, specs=[spec(text)])
    assert report.success, report.reason
    poses = np.vstack([[s.x, s.y, s.yaw], report.trajectory[:, 1:4]])
    assert trace_satisfies(WORLD, spec(text).formula, poses), region_trace(WORLD, poses)
    assert trajectory_violations(WORLD, poses, globally_forbidden(WORLD, spec(text).formula)) == []


def test_backing_away_never_reverses_into_a_kept_out_room():
    recovery = TurtlebotModule().recovery_skill(load_scenario("cleanup-4room"))
    c = WORLD.cell_size
    beside_red = np.array([4 * c + 0.16, 2 * c, 0.0])  # in the red-green doorway's green side, facing east
    obs = Observation(0.0, beside_red, {})
    free = recovery(Invocation("agentToRegion", ("room_yellow",)), obs, 0)
    command, status = free.step(obs)
    assert status is SkillStatus.RUNNING and command[0] < 0, "nothing forbidden behind: it reverses"
    kept_out = recovery(Invocation("agentToRegion", ("room_yellow", "room_red")), obs, 0)
    command, status = kept_out.step(obs)
    assert status is SkillStatus.DONE and command == (0.0, 0.0), "reversing would enter red: it stays"
