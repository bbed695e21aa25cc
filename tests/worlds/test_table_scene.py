"""The table-top scene: free tagged blocks rest on the table by contact, land in the bin, park out of sight."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from groundplan.worlds.table_scene import (
    add_tabletop,
    add_tagged_block,
    add_world_blocks,
    block_pose,
    is_parked,
    park_block,
    place_block,
    set_block_pose,
    world_blocks,
)
from groundplan.worlds.kinds import load_world

WORLD = load_world("baxter-table")


def _simulator(approximation: str = "sap", contact: str = "hydroelastic"):
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation=approximation), builder)
    add_tabletop(plant, WORLD)
    blocks = add_world_blocks(plant, dataclasses.replace(WORLD, block_contact=contact))
    plant.Finalize()
    simulator = Simulator(builder.Build())
    return simulator, plant, scene_graph, blocks


@pytest.mark.parametrize("approximation, contact", [("sap", "hydroelastic"), ("lagged", "hydroelastic"),
                                                    ("sap", "corners")])
def test_a_placed_block_rests_on_the_table_and_one_dropped_over_the_bin_lands_in_it(approximation, contact):
    simulator, plant, _, blocks = _simulator(approximation, contact)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    for slot, block in enumerate(blocks):
        park_block(plant, context, block, WORLD, slot)
    r, b = WORLD.reveal, WORLD.bin
    place_block(plant, context, blocks[0], WORLD, r.x, r.y, 0.4, drop=0.005)
    set_block_pose(plant, context, blocks[1], RigidTransform(RotationMatrix.MakeXRotation(0.5), [b.x, b.y, 0.95]))
    simulator.AdvanceTo(0.5)
    rest = block_pose(plant, context, blocks[0])
    assert np.allclose(rest.translation(), [r.x, r.y, WORLD.table.z + WORLD.block_size / 2], atol=1.5e-3)
    assert abs(math.remainder(rest.rotation().ToRollPitchYaw().yaw_angle() - 0.4, 2 * math.pi)) < 0.01
    assert np.linalg.norm(plant.EvalBodySpatialVelocityInWorld(context, plant.get_body(blocks[0].body))
                          .translational()) < 0.01
    landed = block_pose(plant, context, blocks[1]).translation()
    assert WORLD.bin.inside.contains(landed[0], landed[1], margin=WORLD.block_size / 2 - 0.005)
    assert landed[2] < WORLD.table.z + WORLD.bin.floor_thickness + WORLD.block_size
    parked = block_pose(plant, context, blocks[5]).translation()
    assert is_parked(plant, context, blocks[5]) and not is_parked(plant, context, blocks[0])
    assert parked[2] < WORLD.table.z and WORLD.table.top.contains(parked[0], parked[1])


def test_a_block_has_box_collision_friction_and_its_tag_tile_on_top_for_the_camera():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002), builder)
    tagged = add_tagged_block(plant, "cube", 0.04, (0.9, 0.1, 0.1), 7)
    plain = add_tagged_block(plant, "plain", 0.04, (0.9, 0.1, 0.1), None)
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    body = plant.get_body(tagged.body)
    assert body.default_mass() == pytest.approx(0.05) and plant.GetJointByName("cube").num_velocities() == 6
    (collision,) = plant.GetCollisionGeometriesForBody(body)
    friction = inspector.GetProximityProperties(collision).GetProperty("material", "coulomb_friction")
    assert friction.static_friction() == pytest.approx(1.0)
    frame = plant.GetBodyFrameIdOrThrow(body.index())
    perceived = [inspector.GetName(g) for g in inspector.GetGeometries(frame, Role.kPerception)]
    assert sorted(perceived) == ["cube::cube_box", "cube::cube_tag7"]
    (tile,) = [g for g in inspector.GetGeometries(frame, Role.kPerception) if inspector.GetName(g).endswith("tag7")]
    assert inspector.GetPoseInFrame(tile).translation()[2] > 0.02
    plain_frame = plant.GetBodyFrameIdOrThrow(plant.get_body(plain.body).index())
    assert len(inspector.GetGeometries(plain_frame, Role.kPerception)) == 1


def test_the_area_markings_are_for_meshcat_only():
    _, plant, scene_graph, _ = _simulator()
    inspector = scene_graph.model_inspector()
    named = [(inspector.GetName(g), g) for g in inspector.GetAllGeometryIds()]
    (mark,) = [g for name, g in named if name.endswith("reveal_mark")]
    assert inspector.GetIllustrationProperties(mark) is not None
    assert inspector.GetPerceptionProperties(mark) is None and inspector.GetProximityProperties(mark) is None
    bin_walls = [name for name, g in named if "bin_wall" in name and inspector.GetProximityProperties(g)]
    assert len(bin_walls) == 4


def test_the_world_blocks_are_found_again_in_a_finalized_plant():
    _, plant, _, blocks = _simulator()
    assert world_blocks(plant, WORLD) == blocks
