"""The Movo in Drake: holonomic twist servo, tucked arms held, front LIDAR mount and rate, port contracts, ICP."""

import math

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.planning.motion.raycast import ScanModel
from groundplan.robots import robot_module
from groundplan.robots.movo_model import ARM_JOINTS, SIDES, TUCKED
from groundplan.robots.movo_module import LIDAR_FORWARD, LIDAR_HEIGHT, MOVO_FOOTPRINT
from groundplan.systems.lidar_localisation import ScanMatcher
from groundplan.robots import load_scenario
from groundplan.systems.station import build_station


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("corridor-unseen-1", robot="movo")


@pytest.fixture(scope="module")
def station(scenario):
    return build_station(scenario, seed=3)


def drive(scenario, command, seconds=2.0):
    """The Movo alone (module's model and drivers) under a fixed twist: the plant and its context after ``seconds``."""
    module = robot_module("movo")
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.004), builder)
    model = module.add_model(plant, scenario)
    plant.Finalize()
    port = module.add_drivers(builder, plant, model)
    builder.ExportInput(port, "command")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("command").FixValue(context, np.asarray(command, dtype=float))
    simulator = Simulator(diagram, context)
    simulator.AdvanceTo(seconds)
    return plant, model, plant.GetMyContextFromRoot(context)


@pytest.mark.parametrize("command", [(0.25, 0.0, 0.0), (0.0, -0.2, 0.0), (0.15, 0.1, 0.6), (0.0, 0.0, -1.0)])
def test_a_commanded_body_twist_gives_that_body_velocity(scenario, command):
    plant, model, context = drive(scenario, command)
    joint = model.joints["planar"]
    yaw = joint.get_rotation(context)
    v_W, omega = joint.get_translational_velocity(context), joint.get_angular_velocity(context)
    c, s = math.cos(yaw), math.sin(yaw)
    v_B = (c * v_W[0] + s * v_W[1], -s * v_W[0] + c * v_W[1])
    np.testing.assert_allclose([*v_B, omega], command, atol=0.01)


def test_the_arms_hold_their_tucked_pose_while_the_base_drives(scenario):
    plant, model, context = drive(scenario, (0.3, 0.0, 0.8))
    for side in SIDES:
        q = [model.joints[f"{side}_{name}"].get_angle(context) for name in ARM_JOINTS]
        np.testing.assert_allclose(q, TUCKED[side], atol=0.02)


def test_the_tucked_arms_stay_within_the_base_outline_and_above_the_walls(scenario):
    plant, model, context = drive(scenario, (0.0, 0.0, 0.0), seconds=0.1)
    movo = robot_module("movo")
    base = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("base_link", model.instance))
    for side in SIDES:
        arm = plant.GetModelInstanceByName(f"movo_{side}_arm")
        for index in plant.GetBodyIndices(arm):
            p_B = base.inverse() @ plant.EvalBodyPoseInWorld(context, plant.get_body(index)).translation()
            assert abs(p_B[0]) <= 0.25 and abs(p_B[1]) <= 0.22, (side, plant.get_body(index).name(), p_B)
            assert p_B[2] > scenario.world_data.wall_height + 0.1
    assert movo.footprint is MOVO_FOOTPRINT


def test_port_contracts(station):
    diagram = station.diagram
    assert diagram.GetOutputPort("command").size() == 3 == station.robot.command_size
    assert diagram.GetOutputPort("ranges").size() == station.scenario.lidar.rays
    assert {"task", } <= {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
    outputs = {diagram.get_output_port(i).get_name() for i in range(diagram.num_output_ports())}
    assert {"command", "leaf_subtask", "ranges", "localisation", "pose_estimate"} <= outputs
    assert "fiducials" not in {s.get_name() for s in diagram.GetSystems()}
    assert station.robot.control_rate_hz == 45.0


def test_the_front_lidar_scans_at_15_hz_from_its_mount_as_the_numpy_scan_model_casts(station):
    lidar = station.diagram.GetSubsystemByName("lidar_ranges")
    assert lidar.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == pytest.approx(1 / 15)
    np.testing.assert_allclose(lidar.X_BS().translation(), [LIDAR_FORWARD, 0.0, LIDAR_HEIGHT])
    context = station.create_context(None)
    simulator = Simulator(station.diagram, context)
    simulator.AdvanceTo(0.2)
    ranges = station.diagram.GetOutputPort("ranges").Eval(context)
    s = station.scenario.start
    cfg = station.scenario.lidar
    model = ScanModel(fov_deg=cfg.fov_deg, rays=cfg.rays, range_max=cfg.range_max, rate_hz=15.0)
    sensor = np.array([[s.x + LIDAR_FORWARD * math.cos(s.yaw), s.y + LIDAR_FORWARD * math.sin(s.yaw), s.yaw]])
    expected = model.true_ranges(station.world.corridor_map.segments, sensor)[0]
    hit = np.isfinite(expected)
    assert hit.sum() > 100 and np.array_equal(hit, np.isfinite(ranges))
    np.testing.assert_allclose(ranges[hit], expected[hit], atol=0.05)


def test_icp_recovers_the_pose_from_a_wrong_guess(scenario):
    corridor = scenario.world_data.corridor_map
    matcher = ScanMatcher(corridor.segments)
    model = ScanModel(rays=270)
    truth = np.array([2.0, 0.1, 0.2])
    ranges = model.scan(corridor.segments, truth[None], np.random.default_rng(0))[0]
    hit = np.isfinite(ranges)
    angles = model.angles()[hit]
    points = np.column_stack([ranges[hit] * np.cos(angles), ranges[hit] * np.sin(angles)])
    found, fitness = matcher.match(points, truth + [0.12, -0.08, math.radians(6)])
    assert fitness > 0.9
    assert math.hypot(*(found[:2] - truth[:2])) < 0.02 and abs(found[2] - truth[2]) < math.radians(1)


def test_the_localiser_tracks_the_driving_robot_and_the_planner_reads_its_estimate(station):
    context = station.create_context(None)
    station.diagram.GetInputPort("task").FixValue(context, None)
    simulator = Simulator(station.diagram, context)
    servo = station.diagram.GetSubsystemByName("servo")
    # drive by fixing the servo's command (the executor holds still without a task)
    servo_context = servo.GetMyMutableContextFromRoot(context)
    servo.GetInputPort("command").FixValue(servo_context, np.array([0.3, 0.0, 0.0]))
    simulator.AdvanceTo(6.0)
    localiser = station.diagram.GetSubsystemByName("localiser")
    log = localiser.log(context)
    assert len(log) == pytest.approx(6.0 * 15, abs=2)
    assert log[-1, 4] > 1.5  # the robot drove
    assert np.median(localiser.errors(context)) < 0.03
    projected = station.projection.GetOutputPort("projected").Eval(station.projection.GetMyContextFromRoot(context))
    np.testing.assert_allclose(projected.poses["agent0"], log[-1, 1:4], atol=1e-9)
