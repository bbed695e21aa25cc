"""The Cleanup World kind: rooms, doorways and pushable tagged blocks, robot-independent (dissertation 3.3.3, 4.4.5).

A world is a grid Cleanup layout (rooms with walls-inclusive extents and
one-cell doorways, as in :mod:`groundplan.planning.domains.cleanup`) laid
out in metres: cell ``(i, j)`` has its centre at ``(i, j) * cell_size`` in
W, walls are slabs of ``wall_thickness`` along the centre lines of the rooms'
boundary cells, and each doorway is a gap of ``door_width`` centred on its
cell. Its blocks carry tag36h11 tags; the overhead fiducial camera stands in
for motion capture; ``labels`` gives the letters LTL formulas use for rooms.
World files (``kind: cleanup``) are YAML 1.2 read by Drake's
``yaml_load_typed`` (:mod:`.files`: unknown keys and wrong types refused),
with geometric checks on top; embedded worlds live in ``models/worlds/`` and
are addressed by name (:mod:`.kinds`). Any robot whose module says it fits
can work in one. The world's symbolic projection (its OO-MDP state from
poses: each position to its cell of the level-1 grid, the doorway cell in a
doorway, else the nearest interior cell of its room; the robot's yaw to the
nearest of the four bearings) is :meth:`CleanupWorld.ground_state`.
"""

# No `from __future__ import annotations`: Drake's yaml_load_typed needs real type objects.
import functools
import math
import typing
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.sensors import CameraConfig

from ..planning.domains.cleanup import (AGENT, BLOCK, DIRECTION, EAST, NORTH, SOUTH, WEST, X, Y, AgentSpec, CleanupConfig,
                                        CleanupLayout, ConfigurationError, DoorSpec, ObjectSpec, RoomSpec)
from ..planning.motion.occupancy import Rectangle
from ..planning.oomdp import OOState
from .cleanup_geometry import cell_of_point, check_block_placement, region_of_point, room_wall_visuals, wall_segments
from .files import immutable, positive
from .schema import ScenarioError, check_world_extent


@immutable
@dataclass
class Room:
    name: str = ""
    colour: str = ""
    left: int = 0
    bottom: int = 0
    right: int = 0
    top: int = 0


@immutable
@dataclass
class Door:
    name: str = ""
    x: int = 0
    y: int = 0


@immutable
@dataclass
class Block:
    """A pushable block with a tag36h11 tag on top (W frame pose; ``yaw_deg`` about z)."""

    name: str = "block0"
    x: float = 1.0
    y: float = 0.7
    yaw_deg: float = 0.0
    size: float = 0.11
    shape: str = "chair"
    colour: str = "yellow"
    tag_id: int = 1

    @property
    def yaw(self) -> float:
        return math.radians(self.yaw_deg)


@immutable
@dataclass
class OverheadCamera:
    """The motion-capture stand-in above the map's centre, looking down; intrinsics in Drake's ``CameraConfig``.

    ``camera_mode``: "geometric" (visibility from the scene, seeded noise) or
    "image" (rendered tags, AprilTag detection).
    """

    camera_mode: str = "geometric"
    height_m: float = 3.5
    camera: CameraConfig = field(default_factory=lambda: CameraConfig(width=640, height=480, fps=30.0))
    focal_px: float = 420.0
    position_noise_std: float = 0.003
    yaw_noise_std: float = 0.01


@immutable
@dataclass
class CleanupWorld:
    """A continuous Cleanup World: ``rooms`` and ``doors`` on a grid of ``cell_size`` m, pushable ``blocks``;
    ``labels`` maps an LTL proposition (``B``) to the room it means."""

    kind: str = "cleanup"
    name: str = ""
    cell_size: float = 0.3429
    wall_thickness: float = 0.04
    wall_height: float = 0.25
    door_width: float = 0.45
    rooms: typing.List[Room] = field(default_factory=list)
    doors: typing.List[Door] = field(default_factory=list)
    blocks: typing.List[Block] = field(default_factory=list)
    labels: typing.Dict[str, str] = field(default_factory=dict)
    overhead_camera: OverheadCamera = field(default_factory=OverheadCamera)

    needs_task = True
    """A scenario in a Cleanup World gives its task (a goal or a formula)."""

    @functools.cached_property
    def layout(self) -> CleanupLayout:
        """The grid Cleanup layout of the rooms and doors; raises ``ConfigurationError`` for a bad one."""
        first = self.rooms[0]
        return CleanupLayout(CleanupConfig(rooms=self.room_specs(), doors=self.door_specs(), objects=(),
                                           agent=AgentSpec(first.left + 1, first.bottom + 1)))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the map in W: the outer walls' outer faces."""
        c, h = self.cell_size, self.wall_thickness / 2
        return (min(r.left for r in self.rooms) * c - h, min(r.bottom for r in self.rooms) * c - h,
                max(r.right for r in self.rooms) * c + h, max(r.top for r in self.rooms) * c + h)

    def room_specs(self) -> tuple[RoomSpec, ...]:
        return tuple(RoomSpec(r.name, r.colour, r.left, r.bottom, r.right, r.top) for r in self.rooms)

    def door_specs(self) -> tuple[DoorSpec, ...]:
        return tuple(DoorSpec(d.name, d.x, d.y) for d in self.doors)

    def block(self, name: str) -> Block:
        return next(b for b in self.blocks if b.name == name)

    def wall_rectangles(self) -> list[Rectangle]:
        """Every wall slab once (W frame), doorway gaps left open."""
        return [s.rectangle(self.wall_thickness) for s in wall_segments(self)]

    def floor_patches(self) -> list[tuple[str, Rectangle]]:
        """(colour, rectangle) of each room's floor, for pictures (W frame)."""
        c = self.cell_size
        return [(r.colour, Rectangle((r.left + r.right) * c / 2, (r.bottom + r.top) * c / 2, 0.0,
                                     (r.right - r.left) * c / 2, (r.top - r.bottom) * c / 2)) for r in self.rooms]

    def wall_facings(self) -> typing.Iterator[tuple[str, str, Rectangle]]:
        """(room, colour, rectangle): each room's walls painted its colour on the inside."""
        return room_wall_visuals(self)

    def region_of(self, x: float, y: float) -> str | None:
        """The doorway or room containing (x, y) in W, or None (inside a wall or outside the map)."""
        return region_of_point(self, x, y)

    def formula_propositions(self) -> tuple[str, ...] | None:
        """The room letters formulas over this world use (declared, they win over operator letters)."""
        return tuple(self.labels) or None

    def state_template(self, agent: str = "agent0", at: tuple[float, float, float] | None = None) -> OOState:
        return cleanup_state_template(self, agent, at)

    def ground_state(self, agent: str, poses: typing.Mapping[str, np.ndarray], template: OOState) -> OOState | None:
        return cleanup_ground_state(self, agent, poses, template)

    def validate(self, where: str) -> None:
        """Grid layout, sizes, labels and block placement."""
        positive(where, cell_size=self.cell_size, wall_thickness=self.wall_thickness, wall_height=self.wall_height,
                  door_width=self.door_width)
        check_overhead_camera(self.overhead_camera, where)
        if self.door_width >= 2 * self.cell_size:
            raise ScenarioError(f"{where}: door_width {self.door_width} m is wider than two cells")
        if not self.rooms:
            raise ScenarioError(f"{where}: rooms: a Cleanup World needs at least one room")
        try:
            check_world_extent(self)
        except ScenarioError as err:
            raise ScenarioError(f"{where}: {err}") from None
        try:
            self.layout
        except ConfigurationError as err:
            raise ScenarioError(f"{where}: layout: {err}") from None
        for letter, room in self.labels.items():
            if room not in self.layout.rooms:
                raise ScenarioError(f"{where}: labels: {letter!r} names no room ({room!r})")
        names = [b.name for b in self.blocks]
        if len(set(names)) != len(names):
            raise ScenarioError(f"{where}: blocks: two blocks share a name")
        for i, block in enumerate(self.blocks):
            problem = check_block_placement(self, block)
            if problem:
                raise ScenarioError(f"{where}: blocks[{i}]: {problem}")


def check_overhead_camera(camera: OverheadCamera, where: str) -> None:
    if camera.camera_mode not in ("geometric", "image"):
        raise ScenarioError(f"{where}: overhead_camera: camera_mode must be 'geometric' or 'image', "
                            f"got {camera.camera_mode!r}")


BEARINGS = (EAST, NORTH, WEST, SOUTH)


def bearing_of(yaw: float) -> str:
    """The nearest of the four grid headings to ``yaw`` (rad, 0 = east)."""
    return BEARINGS[int(round(yaw / (math.pi / 2))) % 4]


def cleanup_ground_state(world: CleanupWorld, agent: str, poses: typing.Mapping[str, np.ndarray],
                         template: OOState) -> OOState | None:
    """The Cleanup grid state for continuous poses; None until every entity is seen, or if one is inside a wall."""
    objects = []
    for obj in template.objects_of_class(AGENT) + template.objects_of_class(BLOCK):
        pose = poses.get(obj.name)
        if pose is None:
            return None
        cell = cell_of_point(world, pose[0], pose[1])
        if cell is None:
            return None
        changes = {X: cell[0], Y: cell[1]}
        if obj.cls == AGENT:
            changes[DIRECTION] = bearing_of(pose[2])
        objects.append(obj.with_values(**changes))
    return template.replace(*objects)


def cleanup_state_template(world: CleanupWorld, agent: str = "agent0",
                           at: tuple[float, float, float] | None = None) -> OOState:
    """Rooms, doors, the agent and every block of ``world``: the blocks in their cells, the agent in the cell of
    ``at`` (x, y, yaw in W) when given, else in a free room cell (positions the projection replaces)."""
    cells = [c for c in world.layout.region_at if world.layout.region_at[c] in world.layout.rooms]
    objects = []
    for block in world.blocks:
        cell = cell_of_point(world, block.x, block.y) or cells[0]
        objects.append(ObjectSpec(block.name, cell[0], cell[1], block.shape, block.colour))
    taken = {(o.x, o.y) for o in objects}
    agent_cell = (cell_of_point(world, at[0], at[1]) if at is not None else None) or next(c for c in cells if c not in taken)
    heading = bearing_of(at[2]) if at is not None else EAST
    placed = CleanupConfig(rooms=world.room_specs(), doors=world.door_specs(), objects=tuple(objects),
                           agent=AgentSpec(agent_cell[0], agent_cell[1], heading, agent), move_noise=0.0)
    return CleanupLayout(placed).initial_state()
