"""The table-top scene in a MultibodyPlant: table, bin, floor and free, tagged 4 cm blocks (dissertation 5.3.2).

How the lead uses it (before ``plant.Finalize()``)::

    tabletop = add_tabletop(plant, world)               # table, bin (real walls), floor, area markings
    blocks = add_world_blocks(plant, world)             # one free block per tag id of world.tags
    plant.Finalize()
    blocks = world_blocks(plant, world)                 # the same records, found again by name
    ...
    park_block(plant, plant_context, block, world, slot)  # out of sight under the table, locked
    place_block(plant, plant_context, block, world, x, y, yaw)  # a person puts it down (unlocked)
    block_pose(plant, plant_context, block)            # X_WB, the block's centre frame

Every block is a free body (a ``QuaternionFloatingJoint`` to W named after
it): a box collision shape with Coulomb friction 1.0 (static and dynamic),
compliant hydroelastic (or, the world's ``block_contact: corners``, with
corner spheres for point contact), a coloured visual box, and a
tag36h11 tile on its top face: the textured mesh of
:mod:`groundplan.worlds.apriltag_textures`, registered with illustration
and perception roles (as the fiducial camera's image mode does), its
printed face ``TILE_LIFT`` above the top face. The table top and the bin (a
floor and four walls) are rigid hydroelastic boxes welded to W, so a
dropped block lands in the bin or on the table. Under Drake's default
contact model (``hydroelastic_with_fallback``) block-table, block-bin and
block-block contacts are hydroelastic, and a block against a shape without
hydroelastic properties (fingers, the floor) falls back to point contact;
with ``contact_model="point"`` all of it is point contact. Both discrete
approximations (``sap``, ``lagged``) are tested. The floor is a 4 m slab
with its top at z = 0 (a half-space would make Drake warn about deformable
contact). The aside and reveal areas are marked by thin plates with the
illustration role only (Meshcat shows them, the wrist camera does not).
Parked blocks wait a millimetre above the floor under the table with their
joints locked (Drake's joint locking needs a discrete plant), so they cost
no contact and cannot be seen from above.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddRigidHydroelasticProperties,
    Box,
    GeometryInstance,
    IllustrationProperties,
    Mesh,
    PerceptionProperties,
    ProximityProperties,
    RenderLabel,
    Rgba,
    Sphere,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import (
    BodyIndex,
    ModelInstanceIndex,
    QuaternionFloatingJoint,
    RigidBody,
    SpatialInertia,
    WeldJoint,
)

from .apriltag_textures import tag_mesh_path
from .table import BLOCK_CONTACTS, Area, TabletopWorld

BLOCK_FRICTION = CoulombFriction(1.0, 1.0)
SURFACE_FRICTION = CoulombFriction(0.6, 0.6)
BLOCK_HYDROELASTIC_MODULUS = 2.0e6
"""Pa: a stiff plastic-like block (softer than real, as Drake's examples do, for a well-conditioned contact)."""
CORNER_RADIUS = 0.001
"""m: the contact spheres inside a "corners" block's corners (their surfaces touch its faces)."""
TILE_LIFT = 0.0005
"""The tag tile's printed face floats this far above the block's top face (m), so it never z-fights with it."""
TABLE_RGBA = np.array([0.62, 0.5, 0.38, 1.0])
BIN_RGBA = np.array([0.55, 0.55, 0.58, 1.0])
FLOOR_RGBA = np.array([0.85, 0.85, 0.82, 1.0])
ASIDE_RGBA = np.array([0.3, 0.3, 0.3, 0.5])
REVEAL_RGBA = np.array([1.0, 1.0, 1.0, 0.5])
_MARK_THICKNESS = 0.001
_FLOOR_THICKNESS = 0.1
_PARK_SPACING = 0.08


@dataclass(frozen=True)
class Tabletop:
    """The table-top's model instance and its two welded bodies."""

    instance: ModelInstanceIndex
    table: BodyIndex
    bin: BodyIndex


@dataclass(frozen=True)
class TaggedBlock:
    """A free block: its body (its floating joint has its name), tag id (None: no tag), edge (m) and colour."""

    name: str
    body: BodyIndex
    instance: ModelInstanceIndex
    tag_id: int | None
    size: float
    rgb: tuple[float, float, float]

    def __deepcopy__(self, memo) -> "TaggedBlock":
        return self


def _visual(plant: MultibodyPlant, body: RigidBody, X_BG: RigidTransform, shape, name: str, rgba=None,
            perception: bool = True) -> None:
    """A visual geometry; ``rgba=None`` keeps the mesh's own material; ``perception=False``: Meshcat only."""
    instance = GeometryInstance(X_BG, shape, name)
    rgba = None if rgba is None else Rgba(*(float(v) for v in rgba))
    illustration = IllustrationProperties()
    if rgba is not None:
        illustration.AddProperty("phong", "diffuse", rgba)
    instance.set_illustration_properties(illustration)
    if perception:
        properties = PerceptionProperties()
        properties.AddProperty("label", "id", RenderLabel(int(body.index())))
        if rgba is not None:
            properties.AddProperty("phong", "diffuse", rgba)
        instance.set_perception_properties(properties)
    plant.RegisterVisualGeometry(body, instance)


def _rigid_box(plant: MultibodyPlant, body: RigidBody, X_BG: RigidTransform, size, name: str, rgba) -> None:
    properties = ProximityProperties()
    properties.AddProperty("material", "coulomb_friction", SURFACE_FRICTION)
    AddRigidHydroelasticProperties(properties)
    plant.RegisterCollisionGeometry(body, X_BG, Box(*size), name, properties)
    _visual(plant, body, X_BG, Box(*size), name, rgba)


def _area_mark(plant: MultibodyPlant, body: RigidBody, area: Area, z: float, name: str, rgba) -> None:
    X = RigidTransform([area.x, area.y, z + _MARK_THICKNESS / 2])
    _visual(plant, body, X, Box(area.length, area.width, _MARK_THICKNESS), name, rgba, perception=False)


def add_tabletop(plant: MultibodyPlant, world: TabletopWorld, name: str = "tabletop") -> Tabletop:
    """The table (top slab and legs), the bin, the floor and the aside/reveal markings of ``world``."""
    instance = plant.AddModelInstance(name)
    inertia = SpatialInertia.SolidBoxWithMass(10.0, 0.1, 0.1, 0.1)
    table = plant.AddRigidBody("table", instance, inertia)
    bin_body = plant.AddRigidBody("bin", instance, inertia)
    plant.AddJoint(WeldJoint("table_weld", plant.world_frame(), table.body_frame(), RigidTransform()))
    plant.AddJoint(WeldJoint("bin_weld", plant.world_frame(), bin_body.body_frame(), RigidTransform()))
    t = world.table
    _rigid_box(plant, table, RigidTransform([t.x, t.y, t.z - t.thickness / 2]), (t.length, t.width, t.thickness),
               "table_top", TABLE_RGBA)
    leg = 0.05
    for i, (sx, sy) in enumerate(((-1, -1), (-1, 1), (1, -1), (1, 1))):
        p = [t.x + sx * (t.length / 2 - leg), t.y + sy * (t.width / 2 - leg), (t.z - t.thickness) / 2]
        _visual(plant, table, RigidTransform(p), Box(leg, leg, t.z - t.thickness), f"table_leg{i}", TABLE_RGBA)
    _area_mark(plant, table, world.aside, t.z, "aside_mark", ASIDE_RGBA)
    _area_mark(plant, table, world.reveal, t.z, "reveal_mark", REVEAL_RGBA)
    b = world.bin
    outer = b.footprint
    _rigid_box(plant, bin_body, RigidTransform([b.x, b.y, t.z + b.floor_thickness / 2]),
               (outer.length, outer.width, b.floor_thickness), "bin_floor", BIN_RGBA)
    wall_z = t.z + b.wall_height / 2
    for side in (-1, 1):
        x = b.x + side * (b.length + b.wall_thickness) / 2
        _rigid_box(plant, bin_body, RigidTransform([x, b.y, wall_z]), (b.wall_thickness, outer.width, b.wall_height),
                   f"bin_wall_x{'+' if side > 0 else '-'}", BIN_RGBA)
        y = b.y + side * (b.width + b.wall_thickness) / 2
        _rigid_box(plant, bin_body, RigidTransform([b.x, y, wall_z]), (b.length, b.wall_thickness, b.wall_height),
                   f"bin_wall_y{'+' if side > 0 else '-'}", BIN_RGBA)
    floor = plant.world_body()
    properties = ProximityProperties()
    properties.AddProperty("material", "coulomb_friction", SURFACE_FRICTION)
    X_WF = RigidTransform([t.x, t.y, -_FLOOR_THICKNESS / 2])
    plant.RegisterCollisionGeometry(floor, X_WF, Box(4.0, 4.0, _FLOOR_THICKNESS), "floor", properties)
    _visual(plant, floor, X_WF, Box(4.0, 4.0, _FLOOR_THICKNESS), "floor", FLOOR_RGBA)
    return Tabletop(instance, table.index(), bin_body.index())


def add_tagged_block(plant: MultibodyPlant, name: str, size: float, rgb, tag_id: int | None, mass: float = 0.05,
                     tag_edge: float = 0.036, contact: str = "hydroelastic") -> TaggedBlock:
    """A free cube of edge ``size`` (m) and colour ``rgb`` with tag ``tag_id`` (None: no tag) on its top face.

    The body frame B is at the cube's centre, its faces normal to B's axes;
    the tag's image right is B's +x and image up B's +y. Inertia: a solid
    cube of ``mass``. Its own model instance is named ``name``. ``contact``:
    "hydroelastic" (a compliant box) or "corners" (a box without hydroelastic
    properties plus eight ``CORNER_RADIUS`` spheres inside its corners, which
    give a resting block four point contacts: about half the simulation cost
    of hydroelastic blocks; a lone point-contact box spins and sinks).
    """
    if contact not in BLOCK_CONTACTS:
        raise ValueError(f"block contact {contact!r} is not one of {BLOCK_CONTACTS}")
    instance = plant.AddModelInstance(name)
    body = plant.AddRigidBody(name, instance, SpatialInertia.SolidBoxWithMass(mass, size, size, size))
    plant.AddJoint(QuaternionFloatingJoint(name, plant.world_frame(), body.body_frame()))
    properties = ProximityProperties()
    properties.AddProperty("material", "coulomb_friction", BLOCK_FRICTION)
    if contact == "hydroelastic":
        AddCompliantHydroelasticProperties(size / 4, BLOCK_HYDROELASTIC_MODULUS, properties)
    else:
        inset = size / 2 - CORNER_RADIUS
        for i, signs in enumerate(itertools.product((-1.0, 1.0), repeat=3)):
            plant.RegisterCollisionGeometry(body, RigidTransform(inset * np.array(signs)), Sphere(CORNER_RADIUS),
                                            f"{name}_corner{i}", properties)
    plant.RegisterCollisionGeometry(body, RigidTransform(), Box(size, size, size), f"{name}_box", properties)
    _visual(plant, body, RigidTransform(), Box(size, size, size), f"{name}_box", np.append(np.asarray(rgb, float), 1.0))
    if tag_id is not None:
        X_BT = RigidTransform([0.0, 0.0, size / 2 + TILE_LIFT])
        _visual(plant, body, X_BT, Mesh(str(tag_mesh_path(tag_id)), tag_edge), f"{name}_tag{tag_id}")
    return TaggedBlock(name, body.index(), instance, tag_id, size, tuple(float(v) for v in rgb))


def add_world_blocks(plant: MultibodyPlant, world: TabletopWorld) -> list[TaggedBlock]:
    """One block per tag id of ``world.tags`` (named ``block<id>``), in the colour of its id, in id order.

    Their contact is the world's ``block_contact``.
    """
    return [add_tagged_block(plant, f"block{tag_id}", world.block_size, world.rgb(world.tag_colours[tag_id]), tag_id,
                             tag_edge=world.tag_edge, contact=world.block_contact) for tag_id in world.tag_ids]


def world_blocks(plant: MultibodyPlant, world: TabletopWorld) -> list[TaggedBlock]:
    """The blocks :func:`add_world_blocks` put into ``plant``, looked up by their names."""
    return [TaggedBlock(f"block{i}", plant.GetBodyByName(f"block{i}").index(),
                        plant.GetModelInstanceByName(f"block{i}"), i, world.block_size,
                        tuple(float(v) for v in world.rgb(world.tag_colours[i]))) for i in world.tag_ids]


def _joint(plant: MultibodyPlant, block: TaggedBlock) -> QuaternionFloatingJoint:
    return plant.GetJointByName(block.name, block.instance)


def set_block_pose(plant: MultibodyPlant, plant_context, block: TaggedBlock, X_WB: RigidTransform) -> None:
    """Put ``block`` at X_WB at rest (velocity zero) and free to move."""
    joint = _joint(plant, block)
    joint.Unlock(plant_context)
    joint.SetPose(plant_context, X_WB)
    joint.set_angular_velocity(plant_context, np.zeros(3))
    joint.set_translational_velocity(plant_context, np.zeros(3))


def place_block(plant: MultibodyPlant, plant_context, block: TaggedBlock, world: TabletopWorld, x: float, y: float,
                yaw: float, drop: float = 0.0005) -> None:
    """A person puts ``block`` down on the table at (x, y) with ``yaw`` (rad about z), ``drop`` m above the top."""
    X_WB = RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, world.table.z + block.size / 2 + drop])
    set_block_pose(plant, plant_context, block, X_WB)


def park_position(world: TabletopWorld, slot: int, size: float) -> np.ndarray:
    """Where parked block number ``slot`` waits: on the floor under the table, in rows along y."""
    t = world.table
    per_row = max(1, int((t.width - 0.2) // _PARK_SPACING))
    row, column = divmod(slot, per_row)
    return np.array([t.x - t.length / 4 + row * _PARK_SPACING, t.y - (per_row - 1) * _PARK_SPACING / 2
                     + column * _PARK_SPACING, size / 2 + 0.001])


def park_block(plant: MultibodyPlant, plant_context, block: TaggedBlock, world: TabletopWorld, slot: int) -> None:
    """Put ``block`` out of sight under the table (a millimetre above the floor) and lock its joint."""
    set_block_pose(plant, plant_context, block, RigidTransform(park_position(world, slot, block.size)))
    _joint(plant, block).Lock(plant_context)


def is_parked(plant: MultibodyPlant, plant_context, block: TaggedBlock) -> bool:
    return _joint(plant, block).is_locked(plant_context)


def block_pose(plant: MultibodyPlant, plant_context, block: TaggedBlock) -> RigidTransform:
    """X_WB of ``block``'s centre frame."""
    return plant.EvalBodyPoseInWorld(plant_context, plant.get_body(block.body))
