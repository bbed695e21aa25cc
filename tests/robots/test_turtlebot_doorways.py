"""A block pushed into a room through a doorway leaves the doorway passable (the soak's stuck goals, issue 17).

The goal ``blockInRoom`` holds as soon as the block's centre crosses the
wall line; the push used to stop there, leaving the block in the doorway,
and every later goal through that door timed out with "every goal is in
collision". Now the push under way runs to its end, and entering the room
from the doorway has goal poses beside a block that stands ahead.
"""

import math

import numpy as np

from groundplan.planning.amdp import Invocation
from groundplan.planning.domains.cleanup_amdp import AGENT_TO_REGION
from groundplan.planning.task_spec import parse_goal
from groundplan.robots.skills import Observation
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.robots.turtlebot_module import turtlebot_skill_table
from groundplan.robots.turtlebot_skills import block_obstacles
from groundplan.worlds.cleanup_geometry import door_crossing, occupancy_map, region_centre
from groundplan.bench.episode import run_station_episode
from groundplan.robots import load_scenario


def _entering_room1(block_ahead_cells: float | None):
    """The free goals of the navigation skill for ``agentToRegion(room1)`` from the middle of door1, facing in;
    the block (if any) ``block_ahead_cells`` past door1's crossing point, on the way straight in."""
    world = load_scenario("cleanup-3room").world_data
    x, y, yaw = door_crossing(world, "door1", "room1")
    blocks = {}
    if block_ahead_cells is not None:
        ahead = block_ahead_cells * world.cell_size
        blocks["block0"] = np.array([x + ahead * math.cos(yaw), y + ahead * math.sin(yaw), 0.0])
    dx, dy = region_centre(world, "door1")
    obs = Observation(0.0, np.array([dx, dy, yaw]), blocks, {})
    skill = turtlebot_skill_table(world)[AGENT_TO_REGION](Invocation(AGENT_TO_REGION, ("room1",)), obs, 0)
    free = occupancy_map(world).with_obstacles(block_obstacles(blocks, 0.11))
    return world, [g for g in skill.goals if free.is_free(TURTLEBOT_FOOTPRINT, g, 0.02)]


def test_entering_a_room_has_a_free_goal_beside_a_block_pushed_in_through_its_door():
    world, free_goals = _entering_room1(0.8)  # where a push through the doorway leaves the block
    assert free_goals and all(world.region_of(g[0], g[1]) == "room1" for g in free_goals)


def test_with_the_way_in_clear_the_goals_are_straight_in():
    world, free_goals = _entering_room1(None)
    x, _, _ = door_crossing(world, "door1", "room1")
    assert free_goals and all(abs(g[0] - x) < 1e-9 for g in free_goals)  # door1 opens north: straight in keeps x


def test_after_pushing_the_block_into_a_room_the_robot_can_leave_and_come_back_in():
    scenario = load_scenario("cleanup-3room")
    specs = [parse_goal(g) for g in ("blockInRoom block0 roomIsGreen", "agentInRoom agent0 roomIsRed",
                                     "agentInRoom agent0 roomIsGreen")]
    report = run_station_episode(scenario.replace(max_sim_s=90.0), seed=0, specs=specs)
    assert report.success, (report.reason, report.failures[-3:])
