"""The one station with the Turtlebot module: contact pushing, port contracts, planning off the tick, Context clones."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from groundplan.planning.amdp import Invocation
from groundplan.planning.motion.se2 import wrap_angle
from groundplan.planning.task_spec import parse_formula_spec, parse_goal
from groundplan.robots.turtlebot import body_pose_2d
from groundplan.bench.episode import random_starts, run_station_episode
from groundplan.bench.perturbations import BlockLift
from groundplan.robots import load_scenario
from groundplan.robots.skills import SkillEventKind
from groundplan.worlds.scenario import Perturbation, Start
from groundplan.systems.station import build_station

SCENARIO = load_scenario()


def _poses(station, context):
    plant = station.plant
    pc = plant.GetMyContextFromRoot(context)
    robot = body_pose_2d(plant.EvalBodyPoseInWorld(pc, plant.GetBodyByName("base")))
    block = body_pose_2d(plant.EvalBodyPoseInWorld(pc, plant.GetBodyByName("block")))
    return robot, block


def _drive(command, seconds, robot, block_xy):
    """Simulate the plant and servo alone with a fixed (v, omega) command (the planner has no task)."""
    world = SCENARIO.world_data
    placed = dataclasses.replace(world, blocks=[dataclasses.replace(world.blocks[0], x=block_xy[0], y=block_xy[1])])
    station = build_station(SCENARIO.replace(start=robot, world_data=placed))
    context = station.diagram.CreateDefaultContext()
    station.set_task(context, None)
    servo = station.diagram.GetSubsystemByName("servo")
    servo.GetInputPort("command").FixValue(servo.GetMyMutableContextFromRoot(context), np.asarray(command, dtype=float))
    Simulator(station.diagram, context).AdvanceTo(seconds)
    return _poses(station, context)


def test_block_moves_only_when_pushed_through_contact():
    idle_robot, idle_block = _drive((0.0, 0.0), 1.0, Start(0.7, 0.69, 0.0), (1.2, 0.69))
    assert np.allclose(idle_block[:2], [1.2, 0.69], atol=1e-3)
    robot, pushed = _drive((0.15, 0.0), 3.0, Start(0.7, 0.69, 0.0), (1.2, 0.69))
    assert pushed[0] > 1.28, "driving into the block pushes it (0.45 m of travel, 0.33 m of it free)"
    assert abs(pushed[1] - 0.69) < 0.03, "the prongs keep it in front"
    assert pushed[0] - robot[0] == pytest.approx(0.175, abs=0.02), "held against the bumper"
    missed_robot, missed = _drive((0.15, 0.0), 3.0, Start(0.7, 0.25, 0.0), (1.2, 0.69))
    assert np.allclose(missed[:2], [1.2, 0.69], atol=1e-3) and missed_robot[0] > 1.0, "driving past leaves it"


def test_port_contract_of_each_leaf_system():
    station = build_station(SCENARIO)
    planner, executor, projection = station.planner, station.executor, station.projection
    assert [planner.get_input_port(i).get_name() for i in range(planner.num_input_ports())] == ["state", "task"]
    assert [planner.get_output_port(i).get_name() for i in range(planner.num_output_ports())] == ["leaf_subtask"]
    assert [executor.get_input_port(i).get_name() for i in range(executor.num_input_ports())] == ["leaf_subtask", "state"]
    assert executor.GetOutputPort("command").size() == station.robot.command_size == 2
    assert set(executor.nodes) == {"agentToRegion", "blockToRegion", "gridStep"}
    assert projection.GetOutputPort("projected") is not None
    context = station.create_context()
    Simulator(station.diagram, context).AdvanceTo(0.99)
    assert len(station.planner.memory(context).tick_wall_s) == 10, "planner ticks at 0.025, 0.125, ..., 0.925 s (10 Hz, half a control period late)"
    commands = station.executor.memory(context)
    assert commands.plan_waits + len(commands.events) > 0


def test_planner_outputs_the_leaf_after_its_modelled_latency_and_the_robot_moves():
    station = build_station(SCENARIO)
    context = station.create_context()
    simulator = Simulator(station.diagram, context)
    simulator.AdvanceTo(0.05)
    assert station.diagram.GetOutputPort("leaf_subtask").Eval(context) is None, "the first plan is still due"
    simulator.AdvanceTo(0.45)
    assert station.diagram.GetOutputPort("leaf_subtask").Eval(context) == Invocation("agentToRegion", ("door0",))
    memory = station.planner.memory(context)
    assert memory.task_stack[0].startswith("L2 root") and "blockToRoom(block0, room2)" in memory.task_stack[1]
    simulator.AdvanceTo(1.5)
    assert np.linalg.norm(station.diagram.GetOutputPort("command").Eval(context)) > 0, "the skill moves the robot"
    assert station.executor.memory(context).plan_waits > 0, "the executor held still while OMPL planned"


def test_a_cloned_context_plans_and_moves_on_its_own():
    station = build_station(SCENARIO)
    context = station.create_context()
    simulator = Simulator(station.diagram, context)
    simulator.AdvanceTo(2.0)
    clone = context.Clone()
    station.set_task(clone, parse_goal("agentInRoom agent0 roomIsGreen"))
    Simulator(station.diagram, clone).AdvanceTo(6.0)
    simulator.AdvanceTo(6.0)
    original, copied = station.planner.memory(context), station.planner.memory(clone)
    assert original is not copied and original.task is not copied.task
    assert "blockToRoom" in " ".join(original.task_stack) and "agentToRoom" in " ".join(copied.task_stack)
    assert station.executor.memory(context).skill is not station.executor.memory(clone).skill
    assert not np.allclose(_poses(station, context)[0], _poses(station, clone)[0], atol=1e-3)


def test_episode_reaches_the_blue_room():
    report = run_station_episode(SCENARIO, seed=0)
    assert report.success and report.true_goal_holds, (report.reason, report.failures)
    visited = [stack[-1] for _, stack in report.stack_history if stack]
    assert any("blockToRegion(block0, door0)" in s for s in visited)
    assert any("blockToRegion(block0, room2)" in s for s in visited)


def test_fast_runs_are_deterministic_in_sim_time():
    short = SCENARIO.replace(max_sim_s=8.0)
    a, b = run_station_episode(short, seed=0), run_station_episode(short, seed=0)
    assert np.array_equal(a.trajectory, b.trajectory)
    assert [t for t, _ in a.stack_history] == [t for t, _ in b.stack_history]


def test_step_goal_is_a_quarter_turn_and_a_one_cell_move():
    report = run_station_episode(SCENARIO.replace(max_sim_s=30.0), seed=0, specs=[parse_goal("goWest")])
    assert report.success, (report.reason, report.failures)
    start, end = report.trajectory[0], report.trajectory[-1]
    assert end[1] - start[1] == pytest.approx(-SCENARIO.world_data.cell_size, abs=0.05), "one cell west"
    assert abs(wrap_angle(end[3] - start[3])) == pytest.approx(np.pi / 2, abs=0.1), "a quarter turn from south to west"


def test_robot_replans_when_the_block_is_taken_mid_push():
    report = run_station_episode(random_starts(SCENARIO, 1), seed=1, perturbations=[BlockLift()])
    assert report.perturbed_at is not None
    assert report.success, (report.reason, report.failures)
    pushes_after = [e.t for e in report.events if e.leaf.node == "blockToRegion"
                    and e.kind is SkillEventKind.STARTED and e.t > report.perturbed_at]
    assert pushes_after, "a new push started after the block was moved"


def test_a_second_command_runs_after_the_first_in_the_same_simulation():
    specs = [parse_goal("agentInRoom agent0 roomIsGreen"), parse_goal("agentInRoom agent0 roomIsBlue")]
    report = run_station_episode(SCENARIO.replace(max_sim_s=120.0), seed=0, specs=specs)
    assert [t.success for t in report.tasks] == [True, True], [t.reason for t in report.tasks]
    assert report.tasks[0].ended_at < report.tasks[1].ended_at


def test_a_goal_naming_a_missing_room_ends_the_episode_with_the_reason():
    report = run_station_episode(SCENARIO.replace(max_sim_s=5.0), seed=0, specs=[parse_goal("blockInRoom block0 roomIsYellow")])
    assert not report.success
    assert "roomIsYellow" in report.reason and report.sim_s < 1.0


def test_a_spec_kind_without_a_planner_is_reported():
    unlabelled = dataclasses.replace(SCENARIO.world_data, labels={})
    scenario = SCENARIO.replace(max_sim_s=5.0, world_data=unlabelled)
    assert "formula" not in build_station(scenario).planner.kinds
    report = run_station_episode(scenario, seed=0, specs=[parse_formula_spec("F B", ("B",))])
    assert not report.success and "not a formula" in report.reason


def test_a_push_that_always_fails_gives_up_after_its_tries_and_the_episode_fails_with_its_reason():
    world = SCENARIO.world_data
    cornered = dataclasses.replace(world, blocks=[dataclasses.replace(world.blocks[0], x=0.12, y=0.12)])
    report = run_station_episode(SCENARIO.replace(world_data=cornered), seed=0)
    assert not report.success and "no free pose behind the block" in report.reason and "gave up" in report.reason
    pushes = [e for e in report.events if e.skill == "push"]
    assert [e.kind for e in pushes].count(SkillEventKind.FAILED) == SCENARIO.skill_retries + 1
    assert pushes[-1].kind is SkillEventKind.GAVE_UP
    # a recovery (after failures 3, 5, 7, 9) backs the robot out of the room, so the planner sends it back
    # (another leaf) before the push again: the push's count is kept across that, or it would retry forever
    kinds = [e.kind for e in report.events]
    assert kinds.count(SkillEventKind.RECOVERING) == (SCENARIO.skill_retries - 1) // 2
    assert any(e.skill == "navigate" for e in report.events[kinds.index(SkillEventKind.RECOVERING):])
    assert report.sim_s < 60.0 < SCENARIO.max_sim_s


def test_the_block_lift_fires_from_the_skills_declared_push_and_only_once():
    station = build_station(SCENARIO)
    context = station.create_context()
    simulator = Simulator(station.diagram, context)
    lift = BlockLift()
    while station.executor.memory(context).skill is None or station.executor.memory(context).skill.pushing_since is None:
        assert context.get_time() < 60.0, "the robot never started pushing"
        assert lift.lift_if_due(station, context) is None, "no lift before a push"
        simulator.AdvanceTo(context.get_time() + 0.05)
    since = station.executor.memory(context).skill.pushing_since
    assert lift.lift_if_due(station, context) is None, "not before the scenario's after_push_s"
    simulator.AdvanceTo(since + (SCENARIO.perturbation or Perturbation()).after_push_s)
    before = _poses(station, context)[1]
    assert lift.lift_if_due(station, context) == pytest.approx(context.get_time())
    after = _poses(station, context)[1]
    assert np.hypot(*(after[:2] - before[:2])) > 0.3, "the block was put elsewhere"
    assert lift.lift_if_due(station, context) is None and len(lift.acted_at) == 1
