"""The Franka Emika Panda at the table: the converted model, its servoed joints, IK to the scan views, bin and
aside, OMPL paths under the collision checker, and a short episode under "all but red"."""

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.robots import robot_module
from groundplan.robots.table_arm import ArmPlanner, BlockObstacle, top_down
from groundplan.robots.arm_model import actuated_joint_order
from groundplan.robots.table_arm_module import SCAN_HEIGHT, table_geometry
from groundplan.robots.table_skills import CARRY_HEIGHT, arm_poses
from groundplan.robots.skills import Observation
from groundplan.robots.panda_model import (ARM_JOINTS, FINGER_FRICTION, FINGER_JOINTS, FINGER_OPEN, HOME, PANDA,
                                           X_HC, X_WBASE, add_panda)
from groundplan.robots import load_scenario
from groundplan.worlds.kinds import load_world


@pytest.fixture(scope="module")
def world():
    return load_world("baxter-table")


@pytest.fixture(scope="module")
def planner(world):
    return ArmPlanner(world, PANDA)


def test_the_panda_loads_every_joint_is_servoed_and_it_holds_home_for_a_tenth_of_a_second():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation="sap"),
                                           builder)
    model = add_panda(plant, X_WBASE)
    plant.Finalize()
    assert plant.num_positions(model.instance) == 9
    assert sorted(actuated_joint_order(plant, model)) == sorted(ARM_JOINTS + FINGER_JOINTS)
    assert all(plant.get_joint_actuator(i).has_controller() for i in plant.GetJointActuatorIndices(model.instance))
    inspector = scene_graph.model_inspector()
    finger = plant.GetBodyByName("panda_leftfinger", model.instance)
    for geometry in plant.GetCollisionGeometriesForBody(finger):
        friction = inspector.GetProperties(geometry, Role.kProximity).GetProperty("material", "coulomb_friction")
        assert friction.static_friction() == friction.dynamic_friction() == FINGER_FRICTION
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    q = np.array([*HOME, FINGER_OPEN, FINGER_OPEN])
    plant.SetPositions(context, model.instance, q)
    plant.get_desired_state_input_port(model.instance).FixValue(context, np.concatenate([q, np.zeros(9)]))
    simulator.AdvanceTo(0.1)
    assert np.max(np.abs(plant.GetPositions(context, model.instance) - q)) < 1e-3


def test_ik_puts_the_wrist_camera_over_each_scan_view_looking_down(planner, world):
    geometry = table_geometry(world, planner)
    top = world.table.z + world.block_size
    (rx0, ry0, rx1, ry1), (ax0, ay0, ax1, ay1) = world.reveal.bounds, world.aside.bounds
    centres = [((min(rx0, ax0) + max(rx1, ax1)) / 2, (min(ry0, ay0) + max(ry1, ay1)) / 2), (world.bin.x, world.bin.y)]
    plant = planner.plant
    context = plant.CreateDefaultContext()
    for view, (x, y) in zip(geometry.scan_views, centres):
        plant.SetPositions(context, planner.full(view, {}))
        X_WC = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("panda_hand")) @ X_HC
        assert np.allclose(X_WC.translation(), [x, y, top + SCAN_HEIGHT], atol=0.003)
        assert X_WC.rotation().matrix()[2, 2] < -0.99  # the camera's z (its view axis) points down


@pytest.mark.parametrize("area", ["reveal", "aside"])
def test_ik_reaches_top_down_grasps_over_the_reveal_and_aside_areas(planner, world, area):
    xmin, ymin, xmax, ymax = getattr(world, area).bounds
    top = world.table.z + world.block_size / 2
    for x in (xmin + 0.03, xmax - 0.03):
        for y in (ymin + 0.03, ymax - 0.03):
            reached = [planner.solve_ik(np.array([x, y, top + 0.005]), top_down(yaw), np.array(HOME))
                       for yaw in (0.0, np.pi / 2)]  # a cube is grasped at one of its quarter turns
            q = next(q for q in reached if q is not None)
            assert np.allclose(planner.hand_pose(q).translation(), [x, y, top + 0.005], atol=0.002 + 1e-6)


def _seen(planner, geometry, objects):
    """What a pick's skill sees as it starts: the blocks, the arm at the scan view over the bin (a scan's last)."""
    arm = planner.arm
    return Observation(0.0, np.zeros(3), objects, np.concatenate([geometry.scan_views[-1], 2 * [arm.finger_open]]))


@pytest.mark.parametrize("to_bin", [True, False], ids=["bin", "aside"])
def test_a_block_at_any_corner_of_the_reveal_area_is_picked_and_placed_from_the_scan_pose(planner, world, to_bin):
    """The skill's own IK (pre-grasp, grasp, release or set-down), from where the arm is when a pick starts, at
    the four corners of where the person puts blocks (three quarters of a block in from the sides), the block
    turned either way, a neighbour put down the person's 7 cm away towards the area's centre."""
    geometry = table_geometry(world, planner)
    xmin, ymin, xmax, ymax = world.reveal.bounds
    m = 0.75 * world.block_size
    for x in (xmin + m, xmax - m):
        for y in (ymin + m, ymax - m):
            for yaw in (-np.pi / 4, np.pi / 4):
                towards = np.array([world.reveal.x - x, world.reveal.y - y])
                nx, ny = np.array([x, y]) + 0.07 * towards / np.linalg.norm(towards)
                obs = _seen(planner, geometry, {"block4": np.array([x, y, yaw]), "block5": np.array([nx, ny, 0.3])})
                poses = arm_poses(world, geometry, obs, "block4", to_bin, PANDA)
                p = planner.hand_pose(poses["grasp"]).translation()
                assert np.allclose(p[:2], [x, y], atol=0.002 + 1e-6)


def test_four_blocks_set_aside_one_after_another_each_find_a_free_reachable_spot(planner, world):
    """Every red block of the 16 set aside (the aside area's 2 x 2), each from the reveal area's far corner."""
    geometry = table_geometry(world, planner)
    xmin, ymin, xmax, ymax = world.reveal.bounds
    aside = {}
    for k in range(4):
        obs = _seen(planner, geometry, {"block9": np.array([xmax - 0.03, ymax - 0.03, 0.5]), **aside})
        X = planner.hand_pose(arm_poses(world, geometry, obs, "block9", False, PANDA)["set-down"])
        assert world.region_of(*X.translation()[:2]) == "aside"
        assert all(np.linalg.norm(X.translation()[:2] - p[:2]) > 1.5 * world.block_size for p in aside.values())
        aside[f"block{k}"] = np.array([*X.translation()[:2], 0.4])


def test_ik_reaches_the_release_pose_over_the_bin_holding_a_block(planner, world):
    held = world.block_size / 2
    p = np.array([world.bin.x, world.bin.y, world.table.z + CARRY_HEIGHT])
    q = planner.solve_ik(p, top_down(0.0), np.array(HOME), finger=held)
    assert q is not None
    assert np.allclose(planner.hand_pose(q).translation(), p, atol=0.002 + 1e-6)


def test_an_ompl_path_over_a_block_is_collision_free_all_along(planner, world):
    y0, y1 = world.reveal.y - 0.1, world.reveal.y + 0.1
    z = world.table.z + 0.03
    a = planner.solve_ik(np.array([world.reveal.x, y0, z]), top_down(np.pi / 2), np.array(HOME))
    b = planner.solve_ik(np.array([world.reveal.x, y1, z]), top_down(np.pi / 2), a)
    blocks = {"block4": BlockObstacle(np.array([world.reveal.x, world.reveal.y, world.table.z + 0.02]), 0.0)}
    assert not planner.checker.CheckEdgeCollisionFree(planner.full(a, blocks), planner.full(b, blocks))
    trajectory = planner.plan(a, b, blocks, seed=1)
    for t in np.linspace(0.0, trajectory.duration, 60):
        assert planner.checker.CheckConfigCollisionFree(planner.full(trajectory.sample(t), blocks))
    assert np.allclose(trajectory.sample(trajectory.duration), b)


def test_the_panda_is_a_table_robot_at_20_hz_and_its_scenario_names_the_baxter_table_world(world):
    robot = robot_module("panda")
    assert robot.fits(world) is None and robot.control_rate_hz == 20.0 and robot.hand == "panda_hand"
    scenario = load_scenario("panda-table")
    assert scenario.robot == "panda" and scenario.world_data.name == "baxter-table"


def test_a_short_episode_bins_the_blue_block_sets_the_red_one_aside_and_grasps_by_friction_alone():
    """Seed 0 puts down a red and a blue block: "all but red" bins the blue one, never the red one."""
    from groundplan.commands.table_bench import condition_spec
    from groundplan.systems.station import build_station
    from groundplan.bench.table_episode import run_table_episode

    station = build_station(load_scenario("panda-table"), seed=0)
    assert station.plant.num_constraints() == 0  # no weld or attachment: a held block is held by friction
    episode = run_table_episode(station, condition_spec("all_but_red", 0.99), seed=0, blocks=2, max_sim_s=60.0)
    assert episode.finished
    assert sorted(episode.colours.values()) == ["blue", "red"]
    assert episode.binned("red") == 0 and episode.binned(exclude="red") == 1
    assert episode.grasp_attempts == episode.grasp_successes == 2
