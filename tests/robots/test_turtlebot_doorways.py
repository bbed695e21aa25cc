"""A block pushed into a room through a doorway leaves the doorway passable (the soak's stuck goals, issue 17).

The goal ``blockInRoom`` holds as soon as the block's centre crosses the
wall line; the push used to stop there, leaving the block in the doorway,
and every later goal through that door timed out with "every goal is in
collision". Now the push under way runs to its end, and entering the room
from the doorway has goal poses beside a block that stands ahead.
"""

import math

import numpy as np

from groundplan.planning.task_spec import parse_goal
from groundplan.robots.turtlebot import TURTLEBOT_FOOTPRINT
from groundplan.robots.turtlebot_module import SkillTargets
from groundplan.robots.turtlebot_skills import block_obstacles
from groundplan.systems.cleanup_geometry import door_crossing, occupancy_map, region_of_point
from groundplan.systems.episode import run_episode
from groundplan.systems.scenario import load_scenario


def test_entering_a_room_has_a_free_pose_beside_a_block_pushed_in_through_its_door():
    world = load_scenario("cleanup-3room").world_data
    x, y, yaw = door_crossing(world, "door1", "room1")
    ahead = 0.8 * world.cell_size  # where a push through the doorway puts the block (SkillTargets.block_targets)
    block = np.array([x + ahead * math.cos(yaw), y + ahead * math.sin(yaw), 0.0])
    free = occupancy_map(world).with_obstacles(block_obstacles({"block0": block}, 0.11))
    poses = SkillTargets(world).region_poses("room1", "door1")
    usable = [p for p in poses if free.is_free(TURTLEBOT_FOOTPRINT, p, 0.02) and region_of_point(world, p[0], p[1]) == "room1"]
    assert usable


def test_after_pushing_the_block_into_a_room_the_robot_can_leave_and_come_back_in():
    scenario = load_scenario("cleanup-3room")
    specs = [parse_goal(g) for g in ("blockInRoom block0 roomIsGreen", "agentInRoom agent0 roomIsRed",
                                     "agentInRoom agent0 roomIsGreen")]
    report = run_episode(scenario.replace(max_sim_s=90.0), seed=0, specs=specs)
    assert report.success, (report.reason, report.failures[-3:])
