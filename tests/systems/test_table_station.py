"""Baxter's table on the one station: the driver, the table-top projection, the standing formula planner,
the skills, and `bench table --quick` end to end."""

import json

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.planning.domains import pick_place
from groundplan.planning.domains.pick_place import PickPlaceState
from groundplan.planning.task_spec import parse_formula_spec
from groundplan.robots.table_arm import HOME
from groundplan.robots.baxter_module import BaxterDriver, BaxterModule
from groundplan.robots.baxter_model import ARM_JOINTS, FINGER_JOINTS, FINGER_OPEN
from groundplan.robots.table_skills import COMMAND_SIZE, Phase, PhasedSkill, pick_place_skill, skill_factories
from groundplan.robots.skills import Observation, SkillEventKind, SkillStatus
from groundplan.bench.perturbations import EpisodePerturbation
from groundplan.bench.table_episode import run_table_episode
from groundplan.worlds.table_scene import block_pose, place_block
from groundplan.planning.spec_planners.pick_place import PickPlaceFormulaPlanner
from groundplan.planning.domains.pick_place import TabletopState
from groundplan.systems.tabletop_projection import TabletopProjection
from groundplan.worlds.kinds import load_world
from groundplan.systems.scan_observations import BlockObservation

PROPS = tuple(pick_place.propositions())
ORDER = [FINGER_JOINTS[1], FINGER_JOINTS[0], *ARM_JOINTS]


@pytest.fixture(scope="module")
def world():
    return load_world("baxter-table")


def test_the_driver_latches_valid_commands_holds_on_zero_and_keeps_the_last_scan_request():
    driver = BaxterDriver(ORDER)
    assert [driver.get_input_port(i).get_name() for i in range(driver.num_input_ports())] == ["command"]
    assert [driver.get_output_port(i).get_name() for i in range(driver.num_output_ports())] == \
        ["desired_state", "scan_request"]
    simulator = Simulator(driver)
    context = simulator.get_mutable_context()
    q = HOME + 0.1
    driver.get_input_port(0).FixValue(context, np.array([1.0, *q, 0.01, 7.0]))
    simulator.AdvanceTo(0.05)  # latched 1 ms after the tick at 0
    desired = driver.get_output_port(0).Eval(context)
    assert np.allclose(desired[2:9], q) and desired[1] == pytest.approx(0.01) and desired[0] == pytest.approx(-0.01)
    assert np.allclose(desired[9 + 2:], 0.1 * 10)  # feed-forward: the step over one 0.1 s period
    assert driver.get_output_port(1).Eval(context)[0] == 7.0
    driver.get_input_port(0).FixValue(context, np.zeros(COMMAND_SIZE))  # a zero command holds still
    simulator.AdvanceTo(0.15)
    held = driver.get_output_port(0).Eval(context)
    assert np.allclose(held[2:9], q) and np.allclose(held[9:], 0.0)
    assert driver.get_output_port(1).Eval(context)[0] == 7.0


def _observation(colour, p, tag_id=4, scan=1):
    return BlockObservation(tag_id, colour, np.asarray(p, float), 0.1, "fused", scan, 0.0)


class Projection:
    """The projection on its own, its inputs fixed by hand."""

    def __init__(self, world):
        self.system = TabletopProjection(world, "agent0", 7, rate_hz=10.0, rescan_s=3.0,
                                         gripper_closed=BaxterModule().gripper_closed_m)
        self.simulator = Simulator(self.system)
        self.context = self.simulator.get_mutable_context()
        self.world = world
        self.joints(FINGER_OPEN)
        self.scan([], 0)

    def joints(self, finger):
        self.system.GetInputPort("joints").FixValue(self.context, np.concatenate([HOME, [finger, -finger]]))

    def scan(self, observations, count, camera=None):
        self.system.GetInputPort("detections").FixValue(self.context, tuple(observations))
        self.system.GetInputPort("scan_count").FixValue(self.context, [count])
        self.system.GetInputPort("scan_camera").FixValue(self.context, camera)

    def update(self, t):
        """The projected state after the 10 Hz tick at ``t``."""
        self.simulator.AdvanceTo(t + 0.005)
        return self.system.GetOutputPort("projected").Eval(self.context)


def test_projection_reads_workspace_bin_and_aside_and_rescans_after_moving_a_block(world):
    p = Projection(world)
    first = p.update(0.1).state.symbolic
    assert first.pending and first.workspace is None  # never looked yet
    table_z = world.table.z + world.block_size / 2
    p.scan([_observation("green", [world.reveal.x, world.reveal.y, table_z])], 1)
    seen = p.update(0.2)
    assert seen.state == TabletopState(PickPlaceState(workspace="green"), "block4")
    assert seen.joints is not None and len(seen.joints) == 9
    p.joints(0.0)  # the gripper closed: a block was moved
    moved = p.update(0.3).state
    assert moved.symbolic.pending and moved.workspace_block is None
    p.joints(FINGER_OPEN)
    p.scan([_observation("green", [world.bin.x, world.bin.y, table_z]),
            _observation("red", [world.aside.x, world.aside.y, table_z], tag_id=0)], 2)
    after = p.update(0.4).state.symbolic
    assert after == PickPlaceState(pending=False, workspace=None, aside=frozenset({"red"}), just_binned="green")
    assert p.update(3.5).state.symbolic.pending  # 3 s after the last scan a new block may be there


def test_a_block_of_unreadable_colour_counts_as_red_and_a_vanished_table_block_is_forgotten(world):
    p = Projection(world)
    z = world.table.z + world.block_size / 2
    p.scan([BlockObservation(None, None, np.array([world.reveal.x, world.reveal.y, z]), 0.0, "depth", 1, 0.0)], 1)
    assert p.update(0.1).state.symbolic.workspace == "red"
    camera = RigidTransform(RotationMatrix.MakeXRotation(np.pi), [world.reveal.x, world.reveal.y, z + 0.4])
    p.scan([], 2, camera)  # looked at the same spot: nothing there any more
    assert p.update(0.2).state.symbolic.workspace is None


def test_a_scan_forgets_a_vanished_block_anywhere_its_image_shows_whole_and_keeps_one_it_cannot_see(world):
    """The scan view over the reveal and aside areas' box: a block gone from the reveal area's far corner is
    forgotten (the image shows that corner whole), one past the image's edge is kept."""
    p = Projection(world)
    z = world.table.z + world.block_size / 2
    (rx0, ry0, rx1, ry1), (ax0, ay0, ax1, ay1) = world.reveal.bounds, world.aside.bounds
    corner = [rx1 - 0.03, ry1 - 0.03, z]
    beyond = [rx0 + 0.03, ry1 + 0.20, z]  # on the table, out of the picture
    p.scan([_observation("green", corner, tag_id=4), _observation("blue", beyond, tag_id=8)], 1)
    assert {"block4", "block8"} <= set(p.update(0.1).poses)
    centre = [(min(rx0, ax0) + max(rx1, ax1)) / 2, (min(ry0, ay0) + max(ry1, ay1)) / 2, z + 0.02 + 0.4]
    camera = RigidTransform(RotationMatrix.MakeZRotation(np.pi / 2) @ RotationMatrix.MakeXRotation(np.pi), centre)
    p.scan([], 2, camera)  # the scan sees neither
    poses = p.update(0.2).poses
    assert "block4" not in poses and "block8" in poses


def test_a_grip_on_a_block_counts_as_closed_a_held_block_is_off_the_table_and_a_reveal_ends_just_binned(world):
    p = Projection(world)
    z = world.table.z + world.block_size / 2
    p.scan([_observation("green", [world.reveal.x, world.reveal.y, z])], 1)
    assert p.update(0.1).state.workspace_block == "block4"
    p.joints(0.0167)  # the fingers closed on a 4 cm block (not on nothing)
    assert p.update(0.2).state.symbolic.pending
    p.joints(FINGER_OPEN)
    p.scan([_observation("green", [world.bin.x, world.bin.y, z + 0.2])], 2)  # seen over the bin, still in the hand
    held = p.update(0.3).state.symbolic
    assert held.workspace is None and held.just_binned is None and "block4" not in p.update(0.4).poses
    p.scan([_observation("green", [world.bin.x, world.bin.y, z], tag_id=4),
            _observation("blue", [world.reveal.x, world.reveal.y, z], tag_id=5)], 3)
    revealed = p.update(0.5).state.symbolic  # binned and a new block revealed in one look: a domain state
    assert revealed == PickPlaceState(workspace="blue")


def test_the_standing_planner_bins_green_sets_red_aside_and_refuses_an_unsatisfiable_formula():
    planner = PickPlaceFormulaPlanner()
    spec = parse_formula_spec(pick_place.ALL_BUT_RED, PROPS)
    green = TabletopState(PickPlaceState(workspace="green"), "block4")
    task = planner.start(spec, green)
    assert str(task.act(green)) == "bin(block4)"
    red = TabletopState(PickPlaceState(pending=True, workspace="red"), "block0")
    assert str(task.act(red)) == "aside(block0)"
    empty = TabletopState(PickPlaceState(pending=True))
    assert str(task.act(empty)) == "scan()"
    with pytest.raises(ValueError, match="cannot be planned"):
        planner.start(parse_formula_spec(pick_place.CORPUS_ALL_BUT_RED), green)  # LTLf-unsatisfiable


def test_the_pick_place_corpus_formulas_are_over_the_domain_propositions():
    from groundplan.grounding.ltl_corpus_gen import generate_pick_place
    from groundplan.planning.ltl.formula import atoms
    from groundplan.planning.ltl.planner import parse_formula

    pairs = generate_pick_place(200, seed=0)
    for pair in pairs:
        assert atoms(pick_place.from_corpus_letters(parse_formula(pair.formula, PROPS))) <= set(PROPS)
    all_but_red = next(p for p in pairs if "except the red" in p.command or "but the red" in p.command)
    planner = PickPlaceFormulaPlanner()
    task = planner.start(parse_formula_spec(all_but_red.formula, PROPS),
                         TabletopState(PickPlaceState(workspace="red"), "block0"))
    assert task.act(TabletopState(PickPlaceState(pending=True, workspace="red"), "block0")).node == "aside"


def _obs(world, joints, objects, t=0.0):
    return Observation(t, np.zeros(3), objects, np.asarray(joints, float))


def test_skills_scan_requests_an_image_per_view_and_pick_place_fails_on_an_unseen_block_or_an_empty_grip(world):
    from groundplan.robots.table_arm import arm_planner_for
    from groundplan.robots.table_arm_module import table_geometry

    geometry = table_geometry(world, arm_planner_for(world))
    skills = skill_factories(world, geometry)
    assert set(skills) == {"scan", "bin", "aside", "wait"}
    joints = np.concatenate([HOME, [FINGER_OPEN, -FINGER_OPEN]])
    scan = skills["scan"](None, _obs(world, joints, {}), 0)
    requests, t, status = [], 0.0, SkillStatus.RUNNING
    while status is SkillStatus.RUNNING and t < 60:
        command, status = scan.step(_obs(world, joints, {}, t))
        requests.append(command[-1])
        joints = np.concatenate([command[1:8], [command[8], -command[8]]])  # a perfect servo
        t += 0.1
    assert status is SkillStatus.DONE and len({r for r in requests if r}) == len(geometry.scan_views) == 2
    unseen = pick_place_skill(world, geometry, 0, "block9", to_bin=True)
    assert unseen.step(_obs(world, joints, {}))[1] is SkillStatus.FAILED and "has not been seen" in unseen.failure
    closed = np.concatenate([HOME, [0.0, 0.0]])
    check = PhasedSkill(world, geometry, 0, [Phase("check")], block="block4")
    assert check.step(_obs(world, closed, {}))[1] is SkillStatus.GRASP_EMPTY


def test_bench_table_quick_runs_an_episode_the_tag_test_and_the_paced_test(tmp_path):
    out = tmp_path / "table.json"
    result = CliRunner().invoke(app, ["bench", "table", "--robot", "baxter", "--quick", "--json", str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    (condition,) = data["conditions"]
    assert condition["condition"] == "all_but_red" and condition["episodes"] == 1
    assert condition["red_binned"] == 0 and condition["finished"] == 1
    assert condition["grasp_attempts"] >= 1 and condition["grasp_success_rate"] > 0
    assert condition["episode_wall_s_median"] > 0 and condition["realtime_factor_median"] > 0
    assert {"nonred_binned_rate", "all_binned_rate"} <= set(condition)
    assert "position_error_mm_median" in data["tags"] and "deadline_misses" in data["rate_test"]
    assert data["tags"]["id_accuracy"] >= 0.9
    assert data["rate_test"]["commands"] >= 45  # 5 s of 10 Hz commands
    assert "provenance" in data


def test_bench_table_refuses_an_unknown_condition():
    result = CliRunner().invoke(app, ["bench", "table", "--conditions", "some"])
    assert result.exit_code == 2 and "unknown" in result.output


def test_a_block_is_released_over_the_emptiest_part_of_the_bin(world):
    from groundplan.robots.table_arm import arm_planner_for
    from groundplan.robots.table_arm_module import table_geometry
    from groundplan.robots.table_skills import arm_poses, free_spots

    geometry = table_geometry(world, arm_planner_for(world))
    xmin, ymin, xmax, ymax = geometry.bin_bounds
    centre = ((xmin + xmax) / 2, (ymin + ymax) / 2)
    assert free_spots(geometry.bin_bounds, _obs(world, np.zeros(9), {}), "block1", 0.04)[0] == centre
    z = world.table.z + world.block_size / 2
    binned = {"block5": np.array([xmin + 0.04, ymin + 0.04, 0.0])}
    first = free_spots(geometry.bin_bounds, _obs(world, np.zeros(9), binned), "block1", 0.04)[0]
    assert first == pytest.approx((xmax - 0.04, ymax - 0.04))  # opposite the block in a corner
    joints = np.concatenate([HOME, [FINGER_OPEN, -FINGER_OPEN]])
    objects = {**binned, "block1": np.array([world.reveal.x, world.reveal.y, 0.0])}
    poses = arm_poses(world, geometry, _obs(world, joints, objects), "block1", to_bin=True)
    assert set(poses) == {"pre-grasp", "grasp", "release"}
    p_release = arm_planner_for(world).hand_pose(poses["release"]).translation()
    assert p_release[:2] == pytest.approx(first, abs=0.01) and p_release[2] > z + 0.08  # above the walls


class Snatch(EpisodePerturbation):
    """Takes the block from under the gripper once, as its fingers start to close: the grasp closes on nothing."""

    def __init__(self, station):
        self.station, self.acted_at = station, []

    def step(self, episode):
        skill = episode.skill
        if self.acted_at or skill is None or not skill.grasps:
            return
        plant = self.station.plant
        plant_context = plant.GetMyMutableContextFromRoot(episode.context)
        if plant.GetJointByName(FINGER_JOINTS[0]).get_translation(plant_context) > 0.8 * FINGER_OPEN:
            return
        world = self.station.world
        block = next(b for b in self.station.parts.blocks if b.name == skill.block)
        xmin, ymin, xmax, ymax = world.reveal.bounds
        p = block_pose(plant, plant_context, block).translation()
        x = xmin + 0.03 if p[0] > (xmin + xmax) / 2 else xmax - 0.03
        y = ymin + 0.03 if p[1] > (ymin + ymax) / 2 else ymax - 0.03
        place_block(plant, plant_context, block, world, x, y, 0.0)
        self.acted_at.append(episode.now)


def test_a_grasp_that_closes_on_nothing_is_counted_from_the_events_as_a_missed_attempt():
    from groundplan.robots import load_scenario
    from groundplan.systems.station import build_station

    station = build_station(load_scenario("baxter-table"), seed=0)
    snatch = Snatch(station)
    episode = run_table_episode(station, parse_formula_spec(pick_place.ALL_BUT_RED, PROPS), seed=0, blocks=1,
                                max_sim_s=120.0, perturbations=[snatch])
    assert snatch.acted_at, "the block was taken from under the closing gripper"
    kinds = [e.kind for e in episode.events if e.grasps]
    assert SkillEventKind.GRASP_EMPTY in kinds and kinds[-1] is SkillEventKind.FINISHED, kinds
    assert episode.finished and (episode.grasp_attempts, episode.grasp_successes) == (2, 1)
    assert episode.final_area[episode.revealed[0]] in ("bin", "aside"), "the next scan found it and it was moved"
