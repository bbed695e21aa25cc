"""Baxter in Drake: the converted model, its servoed left arm, the arm planner, and a grasp held by friction."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.robots.table_arm import HOME, ArmPlanner, BlockObstacle, straight, top_down
from groundplan.robots.arm_model import actuated_joint_order, filter_self_collisions
from groundplan.robots.baxter_model import ARM_JOINTS, FINGER_JOINTS, FINGER_OPEN, HAND_FRAME, add_baxter
from groundplan.worlds.table_scene import add_tabletop, add_world_blocks, block_pose, place_block
from groundplan.worlds.kinds import load_world

X_WBASE = RigidTransform([0.0, 0.0, 0.93])


def scene(plant, world):
    add_tabletop(plant, world)
    return add_world_blocks(plant, world)


@pytest.fixture(scope="module")
def world():
    return load_world("baxter-table")


@pytest.fixture(scope="module")
def planner(world):
    return ArmPlanner(world)


def test_only_the_left_arm_and_its_fingers_move_and_every_one_is_servoed(world):
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002), builder)
    model = add_baxter(plant, X_WBASE)
    plant.Finalize()
    assert plant.num_positions(model.instance) == 9
    assert sorted(actuated_joint_order(plant, model)) == sorted(ARM_JOINTS + FINGER_JOINTS)
    for index in plant.GetJointActuatorIndices(model.instance):
        assert plant.get_joint_actuator(index).has_controller()


def test_ik_reaches_a_top_down_grasp_and_the_hand_is_where_it_was_asked(planner, world):
    target = np.array([world.reveal.x, world.reveal.y, world.table.z + 0.025])
    q = planner.solve_ik(target, top_down(0.4), HOME)
    assert q is not None
    X = planner.hand_pose(q)
    assert np.max(np.abs(X.translation() - target)) <= 0.002 + 1e-6  # the IK's position box
    assert X.rotation().matrix()[2, 2] < -0.99  # fingers point down


def test_an_unreachable_pose_gives_none(planner):
    assert planner.solve_ik(np.array([1.6, 0.2, 0.8]), top_down(0.0), HOME) is None


def test_a_path_over_a_block_between_start_and_goal_does_not_touch_it(planner, world):
    y0, y1 = world.reveal.y - 0.1, world.reveal.y + 0.1
    z = world.table.z + 0.03
    a = planner.solve_ik(np.array([world.reveal.x, y0, z]), top_down(0.0), HOME)
    b = planner.solve_ik(np.array([world.reveal.x, y1, z]), top_down(0.0), a)
    blocks = {"block4": BlockObstacle(np.array([world.reveal.x, world.reveal.y, world.table.z + 0.02]), 0.0)}
    assert not planner.checker.CheckEdgeCollisionFree(planner.full(a, blocks), planner.full(b, blocks))
    trajectory = planner.plan(a, b, blocks, seed=1)
    for t in np.linspace(0.0, trajectory.duration, 60):
        assert planner.checker.CheckConfigCollisionFree(planner.full(trajectory.sample(t), blocks))


def test_the_fingers_hold_a_block_by_friction_when_the_arm_lifts_it(planner, world):
    """Open, descend around the block, close, lift 10 cm: the block comes up with the hand (no weld)."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation="sap"),
                                           builder)
    model = add_baxter(plant, X_WBASE)
    blocks = scene(plant, world)
    plant.Finalize()
    filter_self_collisions(plant, scene_graph, model)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    block = blocks[0]
    x, y, yaw = world.reveal.x, world.reveal.y, 0.3
    place_block(plant, context, block, world, x, y, yaw)
    for other in blocks[1:]:
        place_block(plant, context, other, world, 0.0, 0.0, 0.0)  # out of the way: under the robot's base
        plant.GetJointByName(other.name).Lock(context)
    grasp_yaw = planner.grasp_yaw(yaw, HOME)
    top = world.table.z + world.block_size / 2
    pre = planner.solve_ik(np.array([x, y, top + 0.10]), top_down(grasp_yaw), HOME)
    grasp = planner.solve_ik(np.array([x, y, top + 0.005]), top_down(grasp_yaw), pre)
    order = actuated_joint_order(plant, model)
    port = plant.get_desired_state_input_port(model.instance)
    plant.get_actuation_input_port(model.instance).FixValue(context, np.zeros(len(order)))
    for joint, value in zip(ARM_JOINTS, pre):
        plant.GetJointByName(joint).set_angle(context, value)

    def move(trajectory, finger):
        start = simulator.get_context().get_time()
        for k in range(int(np.ceil(trajectory.duration * 10)) + 5):  # 10 Hz joint commands
            targets = dict(zip(ARM_JOINTS, trajectory.sample(k / 10)))
            targets.update({FINGER_JOINTS[0]: finger, FINGER_JOINTS[1]: -finger})
            port.FixValue(context, np.concatenate([[targets[n] for n in order], np.zeros(len(order))]))
            simulator.AdvanceTo(start + (k + 1) / 10)

    move(straight(pre, pre), FINGER_OPEN)
    move(straight(pre, grasp), FINGER_OPEN)
    move(straight(grasp, grasp), 0.0)
    move(straight(grasp, pre), 0.0)
    lifted = block_pose(plant, context, block).translation()
    hand = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(HAND_FRAME)).translation()
    assert lifted[2] > top + 0.08
    assert np.linalg.norm(lifted[:2] - hand[:2]) < 0.01
