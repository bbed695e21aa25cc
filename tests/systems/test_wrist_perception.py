"""The wrist camera's perception: one render per scan request, ids and poses in W from a moving camera, a hidden tag
found by depth with its colour from its pixels, touching blocks split, the geometric mode, the port contract."""

import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import FixedOffsetFrame, PrismaticJoint, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, PortDataType
from pydrake.systems.sensors import CameraInfo

from groundplan.systems.block_clusters import fit_table_plane, min_area_rectangle, wrap_quarter_turn
from groundplan.worlds.table_scene import (
    add_tabletop,
    add_tagged_block,
    add_world_blocks,
    block_pose,
    park_block,
    place_block,
)
from groundplan.worlds.kinds import load_world
from groundplan.systems.scan_observations import BlockObservation
from groundplan.systems.wrist_perception import WristPerception

WORLD = load_world("baxter-table")
R = WORLD.reveal
# The wrist frame B sits 0.45 m above the reveal area's centre, turned a quarter turn about z; the camera C
# hangs 5 cm below it looking down, so C's image right is W's +y: X_WC = X_WF X_FB(slide) X_BC.
X_WF = RigidTransform(RotationMatrix.MakeZRotation(math.pi / 2), [R.x, R.y, WORLD.table.z + 0.45])
X_BC = RigidTransform(RotationMatrix.MakeXRotation(math.pi), [0.0, 0.0, -0.05])
YAW = 0.2
PLACED = {  # block name -> (x, y, yaw) in W: four tagged, two of them touching, and a red block without a tag
    "block0": (R.x - 0.06, R.y - 0.07, 0.3),
    "block5": (R.x + 0.05, R.y - 0.06, -0.6),
    "block9": (R.x - 0.01, R.y + 0.05, YAW),
    "block13": (R.x - 0.01 + 0.041 * math.cos(YAW), R.y + 0.05 + 0.041 * math.sin(YAW), YAW),
    "untagged": (R.x - 0.07, R.y + 0.02, 0.5),
}


def _build(mode: str):
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation="sap"),
                                           builder)
    add_tabletop(plant, WORLD)
    blocks = add_world_blocks(plant, WORLD) + [add_tagged_block(plant, "untagged", 0.04, WORLD.rgb("red"), None)]
    covered = add_tagged_block(plant, "covered", 0.04, WORLD.rgb("red"), 3)  # a grey plate 2 mm over its tag
    plant.RegisterVisualGeometry(plant.get_body(covered.body), RigidTransform([0.0, 0.0, 0.021]),
                                 Box(0.04, 0.04, 0.002), "plate", np.array([0.6, 0.6, 0.6, 1.0]))
    blocks.append(covered)
    arm = plant.AddModelInstance("arm")
    wrist = plant.AddRigidBody("wrist", arm, SpatialInertia.SolidBoxWithMass(0.5, 0.05, 0.05, 0.05))
    mount = plant.AddFrame(FixedOffsetFrame("mount", plant.world_frame(), X_WF))
    plant.AddJoint(PrismaticJoint("slide", mount, wrist.body_frame(), [1.0, 0.0, 0.0]))
    plant.Finalize()
    perception = builder.AddSystem(WristPerception(plant, scene_graph, "wrist", X_BC, WORLD, model_instance="arm",
                                                   mode=mode, seed=4, blocks=blocks))
    builder.Connect(scene_graph.get_query_output_port(), perception.GetInputPort("geometry_query"))
    builder.ExportInput(perception.GetInputPort("scan_request"), "scan_request")
    diagram = builder.Build()
    return diagram, plant, perception, {block.name: block for block in blocks}


@pytest.fixture(scope="module")
def image_station():
    return _build("image")


def _scene(station, placed=PLACED):
    diagram, plant, perception, blocks = station
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    context = plant.GetMyMutableContextFromRoot(root)
    for slot, block in enumerate(blocks.values()):
        park_block(plant, context, block, WORLD, slot)
    for name, (x, y, yaw) in placed.items():
        place_block(plant, context, blocks[name], WORLD, x, y, yaw, drop=0.0)
    diagram.GetInputPort("scan_request").FixValue(root, [0.0])
    return simulator, root, context


def _outputs(station, root):
    perception = station[2]
    context = perception.GetMyContextFromRoot(root)
    return (perception.GetOutputPort("detections").Eval(context),
            int(perception.GetOutputPort("scan_count").Eval(context)[0]))


def _check_against_truth(station, context, detections, position_tol=0.003, yaw_tol_deg=3.0):
    _, plant, _, blocks = station
    assert len(detections) == len(PLACED)
    by_id = {d.tag_id: d for d in detections}
    assert set(by_id) == {0, 5, 9, 13, None}
    for name in PLACED:
        block = blocks[name]
        found = by_id[block.tag_id]
        X_WB = block_pose(plant, context, block)
        assert np.linalg.norm(found.p_W - X_WB.translation()) < position_tol, (name, found.p_W, X_WB.translation())
        truth_yaw = X_WB.rotation().ToRollPitchYaw().yaw_angle()
        assert abs(math.degrees(wrap_quarter_turn(found.yaw - truth_yaw))) < yaw_tol_deg
        assert -math.pi / 4 < found.yaw <= math.pi / 4
    return by_id


def test_the_ports_and_their_types(image_station):
    perception = image_station[2]
    query, request = perception.GetInputPort("geometry_query"), perception.GetInputPort("scan_request")
    assert query.get_data_type() == PortDataType.kAbstractValued
    assert request.get_data_type() == PortDataType.kVectorValued and request.size() == 1
    detections, count = perception.GetOutputPort("detections"), perception.GetOutputPort("scan_count")
    assert detections.get_data_type() == PortDataType.kAbstractValued
    assert count.get_data_type() == PortDataType.kVectorValued and count.size() == 1
    assert isinstance(detections.Allocate(), AbstractValue)
    assert isinstance(count.Allocate().get_value(), BasicVector)
    assert perception.GetOutputPort("scan_camera").get_data_type() == PortDataType.kAbstractValued
    info = CameraInfo(WORLD.camera.width, WORLD.camera.height, math.radians(WORLD.camera.fov_y_deg))
    k = perception.intrinsics
    assert (k.fx, k.fy, k.cx, k.cy) == pytest.approx((info.focal_x(), info.focal_y(), info.center_x(), info.center_y()))
    context = perception.CreateDefaultContext()
    assert detections.Eval(context) == () and count.Eval(context)[0] == 0
    assert perception.GetOutputPort("scan_camera").Eval(context) is None


def test_one_render_per_scan_request_finds_every_block_and_reads_an_untagged_ones_colour(image_station):
    diagram, plant, perception, _ = image_station
    simulator, root, context = _scene(image_station)
    renders = perception.render_count
    simulator.AdvanceTo(0.2)
    assert perception.render_count == renders and _outputs(image_station, root) == ((), 0)
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.28)  # rendered at the tick of 0.21, published two ticks later
    detections, count = _outputs(image_station, root)
    assert perception.render_count == renders + 1 and count == 1
    by_id = _check_against_truth(image_station, context, detections)
    assert all(isinstance(d, BlockObservation) and d.scan == 1 and 0.2 < d.time <= 0.25 for d in detections)
    assert {by_id[i].colour for i in (0, 5, 9, 13)} == {"red", "green", "blue", "yellow"}
    assert by_id[9].source == by_id[13].source == "fused"  # the touching pair was split into two blocks
    assert by_id[None].source == "depth" and by_id[None].colour == "red"
    rgb, depth = perception.last_scan.rgb, perception.last_scan.depth
    assert rgb.shape == (WORLD.camera.height, WORLD.camera.width, 3) and depth.shape == rgb.shape[:2]
    simulator.AdvanceTo(0.4)
    assert perception.render_count == renders + 1 and _outputs(image_station, root)[1] == 1


def test_a_scan_is_rendered_at_one_tick_and_published_two_ticks_later_with_the_images_of_the_render(image_station):
    """The images are read off the control loop's path: published two camera periods after the render, they
    show the scene as it was at the render."""
    diagram, plant, perception, _ = image_station
    simulator, root, context = _scene(image_station)
    slide = plant.GetJointByName("slide")
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.05)  # the tick at 0.01 rendered, the one at 0.0433 waited
    renders = perception.render_count
    assert _outputs(image_station, root)[1] == 0
    slide.set_translation(context, 0.03)  # the wrist moves before the images are read
    simulator.AdvanceTo(0.08)  # the tick at 0.0767 published
    detections, count = _outputs(image_station, root)
    assert count == 1 and perception.render_count == renders
    slide.set_translation(context, 0.0)
    _check_against_truth(image_station, context, detections)
    camera = perception.GetOutputPort("scan_camera").Eval(perception.GetMyContextFromRoot(root))
    assert np.allclose(camera.GetAsMatrix4(), (X_WF @ X_BC).GetAsMatrix4(), atol=1e-9)


def test_the_camera_is_where_the_wrist_is_at_the_scan(image_station):
    diagram, plant, perception, _ = image_station
    simulator, root, context = _scene(image_station)
    slide = plant.GetJointByName("slide")
    poses = []
    for request, offset in ((1.0, 0.0), (2.0, 0.03)):
        slide.set_translation(context, offset)
        diagram.GetInputPort("scan_request").FixValue(root, [request])
        simulator.AdvanceTo(simulator.get_context().get_time() + 0.1)  # rendered at a tick, published two later
        detections, count = _outputs(image_station, root)
        assert count == int(request)
        _check_against_truth(image_station, context, detections)
        poses.append(perception.GetOutputPort("scan_camera").Eval(perception.GetMyContextFromRoot(root)))
    assert np.allclose(poses[1].translation() - poses[0].translation(), [0.0, 0.03, 0.0], atol=1e-6)
    assert np.allclose(poses[0].GetAsMatrix4(), (X_WF @ X_BC).GetAsMatrix4(), atol=1e-9)


def test_a_block_cut_by_the_image_border_is_not_reported_off_its_place(image_station):
    diagram, plant, perception, blocks = image_station
    simulator, root, context = _scene(image_station)
    edge = blocks["block2"]  # three quarters of its top in view, past the image's top border (image down: W's +x)
    half_view = (0.40 - WORLD.block_size) * math.tan(math.radians(WORLD.camera.fov_y_deg / 2))
    place_block(plant, context, edge, WORLD, R.x - half_view + 0.01, R.y, 0.0, drop=0.0)
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.08)
    detections, _ = _outputs(image_station, root)
    truths = [block_pose(plant, context, blocks[name]).translation() for name in [*PLACED, "block2"]]
    for detection in detections:
        assert min(np.linalg.norm(detection.p_W - p) for p in truths) < 0.003, detection
    assert not [d for d in perception.last_scan.scene.blocks if abs(d.p_W[0] - truths[-1][0]) < 0.03]


def test_a_block_whose_tag_is_covered_is_found_by_depth_with_its_colour_from_its_sides(image_station):
    diagram, plant, perception, blocks = image_station
    simulator, root, context = _scene(image_station)
    place_block(plant, context, blocks["covered"], WORLD, R.x + 0.07, R.y, 0.3, drop=0.0)
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.08)
    detections, _ = _outputs(image_station, root)
    truth = block_pose(plant, context, blocks["covered"]).translation()
    (found,) = [d for d in detections if np.linalg.norm(d.p_W[:2] - truth[:2]) < 0.02]
    assert found.tag_id is None and found.source == "depth" and found.colour == "red"
    assert np.linalg.norm(found.p_W[:2] - truth[:2]) < 0.003
    assert 3 not in {d.tag_id for d in detections}


def test_a_covered_tag_seen_from_straight_above_leaves_the_colour_unknown(image_station):
    diagram, plant, perception, blocks = image_station
    simulator, root, context = _scene(image_station, {"covered": (R.x, R.y, 0.3), "block5": PLACED["block5"]})
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.08)
    covered, green = sorted(_outputs(image_station, root)[0], key=lambda d: d.tag_id is not None)
    assert covered.tag_id is None and covered.colour is None and np.linalg.norm(covered.p_W[:2] - [R.x, R.y]) < 0.003
    assert green.tag_id == 5 and green.colour == "green"


def test_geometric_mode_reports_blocks_in_view_with_seeded_noise_and_never_renders():
    station = _build("geometric")
    diagram, plant, perception, _ = station
    simulator, root, context = _scene(station)
    diagram.GetInputPort("scan_request").FixValue(root, [1.0])
    simulator.AdvanceTo(0.08)
    detections, count = _outputs(station, root)
    assert count == 1 and perception.render_count == 0
    by_id = _check_against_truth(station, context, detections, position_tol=0.006)
    assert by_id[None].colour == "red" and by_id[5].colour == "green"
    again = _scene(station)
    diagram.GetInputPort("scan_request").FixValue(again[1], [1.0])
    again[0].AdvanceTo(0.08)
    assert [d.p_W.tolist() for d in _outputs(station, again[1])[0]] == [d.p_W.tolist() for d in detections]


def test_min_area_rectangle_and_the_quarter_turn():
    grid = np.stack(np.meshgrid(np.linspace(-0.02, 0.02, 25), np.linspace(-0.02, 0.02, 25)), axis=-1).reshape(-1, 2)
    c, s = math.cos(0.7), math.sin(0.7)
    angle, sides, centre = min_area_rectangle(grid @ np.array([[c, s], [-s, c]]) + [0.5, 0.2])
    assert angle == pytest.approx(0.7, abs=1e-6) and sides == pytest.approx((0.04, 0.04))
    assert centre == pytest.approx([0.5, 0.2])
    assert wrap_quarter_turn(math.radians(100)) == pytest.approx(math.radians(10))
    assert wrap_quarter_turn(math.radians(-45)) == pytest.approx(math.radians(45))


def test_the_table_plane_is_the_same_on_every_run_though_open3ds_ransac_is_threaded():
    rng = np.random.default_rng(0)
    points = np.c_[rng.uniform(0.0, 0.5, (64000, 2)), 0.75 + rng.normal(0.0, 0.001, 64000)]
    points[:5000, 2] += 0.03  # blocks' tops: not the plane
    planes = {tuple(fit_table_plane(points, 0.75, seed=3)) for _ in range(20)}
    assert len(planes) == 1
    normal_z, offset = next(iter(planes))[2:]
    assert normal_z > 0.9999 and -offset / normal_z == pytest.approx(0.75, abs=1e-4)
    assert fit_table_plane(points, 0.70, seed=3) is None  # not near the expected height
