"""FiducialDetector image mode: VTK-rendered tag36h11 textures, detected by pupil-apriltags."""

import math
import time

import numpy as np
import pupil_apriltags
import pytest
from pydrake.geometry import Box, HalfSpace
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.multibody.tree import FixedOffsetFrame, PlanarJoint, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.worlds.apriltag_textures import tag36h11_image
from groundplan.systems.fiducials import CameraSpec, FiducialDetector, FiducialTag

FRICTION = CoulombFriction(0.5, 0.5)
BLOCK_HALF = 0.1
GREY, YELLOW = np.array([0.5, 0.5, 0.5, 1.0]), np.array([0.95, 0.8, 0.1, 1.0])
# Overhead camera 1.5 m above the floor looking straight down (C's x is W's x,
# C's y is -W's y): an 8 cm tag on the block spans about 30 pixels.
X_WC = RigidTransform(RotationMatrix.MakeXRotation(math.pi), [0.0, 0.0, 1.5])
CAMERA = CameraSpec.from_vertical_fov(X_WC, 640, 480, 50.0)
TOP = RigidTransform([0.0, 0.0, BLOCK_HALF])
SHELF = (Box(0.4, 0.4, 0.05), RigidTransform([0.3, 0.2, 0.8]))


def build(tags, block_pose, occluders=()):
    """A floor, a yellow block on a planar joint at block_pose (x, y, yaw) and an image-mode detector."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    world = plant.world_body()
    plant.RegisterCollisionGeometry(world, RigidTransform(), HalfSpace(), "floor", FRICTION)
    plant.RegisterVisualGeometry(world, RigidTransform([0.0, 0.0, -0.05]), Box(4.0, 4.0, 0.1), "floor", GREY)
    for index, (shape, X_WG) in enumerate(occluders):
        plant.RegisterCollisionGeometry(world, X_WG, shape, f"occluder{index}", FRICTION)
        plant.RegisterVisualGeometry(world, X_WG, shape, f"occluder{index}", GREY)
    block = plant.AddRigidBody("block", SpatialInertia.SolidBoxWithMass(1.0, *[2 * BLOCK_HALF] * 3))
    plant.RegisterCollisionGeometry(block, RigidTransform(), Box(*[2 * BLOCK_HALF] * 3), "block_box", FRICTION)
    plant.RegisterVisualGeometry(block, RigidTransform(), Box(*[2 * BLOCK_HALF] * 3), "block_box", YELLOW)
    floor_level = plant.AddFrame(
        FixedOffsetFrame("floor_level", plant.world_frame(), RigidTransform([0.0, 0.0, BLOCK_HALF]))
    )
    joint = plant.AddJoint(PlanarJoint("block_planar", floor_level, block.body_frame(), [0.0, 0.0, 0.0]))
    plant.Finalize()
    detector = builder.AddSystem(FiducialDetector(plant, scene_graph, tags, CAMERA, mode="image"))
    builder.Connect(scene_graph.get_query_output_port(), detector.GetInputPort("geometry_query"))
    simulator = Simulator(builder.Build())
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    joint.set_pose(plant_context, block_pose[:2], block_pose[2])
    return simulator, detector


def first_sample(simulator, detector):
    simulator.AdvanceTo(0.5 / detector.camera.rate_hz)
    return detector.GetOutputPort("detections").Eval(detector.GetMyContextFromRoot(simulator.get_context()))


def yaw_of(R):
    return math.atan2(R.matrix()[1, 0], R.matrix()[0, 0])


def test_the_generated_textures_decode_to_their_ids():
    detector = pupil_apriltags.Detector("tag36h11", quad_decimate=1.0)
    for tag_id in range(16):
        (result,) = detector.detect(np.pad(tag36h11_image(tag_id, 4), 12, constant_values=255))
        assert (result.tag_id, result.hamming) == (tag_id, 0)


@pytest.mark.parametrize("block_pose", [(0.3, 0.2, math.radians(30)), (-0.25, 0.1, math.radians(-100))])
def test_a_rendered_tag_is_detected_with_its_id_and_pose(block_pose):
    simulator, detector = build([FiducialTag(7, "block", TOP, 0.08)], block_pose)
    (detection,) = first_sample(simulator, detector)
    x, y, yaw = block_pose
    assert detection.tag_id == 7 and detection.time == 0.0
    error = detection.X_WT.translation() - [x, y, 2 * BLOCK_HALF]
    assert np.linalg.norm(error) < 0.015, error
    yaw_error = math.remainder(yaw_of(detection.X_WT.rotation()) - yaw, 2 * math.pi)
    assert abs(yaw_error) < math.radians(3.0)
    assert (X_WC @ detection.X_CT).IsNearlyEqualTo(detection.X_WT, 1e-12)
    p_CT = (X_WC.inverse() @ RigidTransform([x, y, 2 * BLOCK_HALF])).translation()
    np.testing.assert_allclose(detection.pixel_center, CAMERA.project(p_CT[None, :])[0], atol=1.0)


def test_an_occluded_tag_is_not_detected_and_tags_come_in_the_order_given():
    block_tag = FiducialTag(7, "block", TOP, 0.08)
    shelf_tag = FiducialTag(3, "world", RigidTransform([0.3, 0.2, 0.825]), 0.08)
    simulator, detector = build([block_tag, shelf_tag], (0.3, 0.2, 0.0), occluders=[SHELF])
    assert [d.tag_id for d in first_sample(simulator, detector)] == [3]
    simulator, detector = build([shelf_tag, block_tag], (-0.3, 0.1, 0.0), occluders=[SHELF])
    assert [d.tag_id for d in first_sample(simulator, detector)] == [3, 7]


def test_per_frame_cost_of_render_and_detect():
    simulator, detector = build([FiducialTag(7, "block", TOP, 0.08)], (0.3, 0.2, 0.5))
    query = detector.GetInputPort("geometry_query").Eval(detector.GetMyContextFromRoot(simulator.get_context()))
    detector.detect(query, 0.0)  # the renderer's first frame includes its set-up
    render_s, frame_s = [], []
    for _ in range(5):
        start = time.perf_counter()
        detector.render_image(query)
        rendered = time.perf_counter()
        assert len(detector.detect(query, 0.0)) == 1
        render_s.append(rendered - start)
        frame_s.append(time.perf_counter() - rendered)
    render_ms, frame_ms = 1e3 * np.median(render_s), 1e3 * np.median(frame_s)
    detect_ms = frame_ms - render_ms
    print(f"\nimage mode {CAMERA.width}x{CAMERA.height}: {frame_ms:.1f} ms per frame (render {render_ms:.1f} ms, detect {detect_ms:.1f} ms)")
    assert frame_ms < 1000.0


def test_modes_are_checked():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    plant.Finalize()
    tags = [FiducialTag(0, "world", RigidTransform(), 0.08)]
    with pytest.raises(ValueError, match="'sonar'"):
        FiducialDetector(plant, scene_graph, tags, CAMERA, mode="sonar")
    with pytest.raises(TypeError, match="SceneGraph"):
        FiducialDetector(plant, scene_graph.model_inspector(), tags, CAMERA, mode="image")
