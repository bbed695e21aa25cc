"""Worlds as data: a continuous Cleanup World, robot-independent (dissertation 3.3.3, 4.4.5).

A world is a grid Cleanup layout (rooms with walls-inclusive extents and
one-cell doorways, as in :mod:`groundplan.planning.domains.cleanup`) laid
out in metres: cell ``(i, j)`` has its centre at ``(i, j) * cell_size`` in
W, walls are slabs of ``wall_thickness`` along the centre lines of the rooms'
boundary cells, and each doorway is a gap of ``door_width`` centred on its
cell. Its blocks carry tag36h11 tags; the overhead fiducial camera stands in
for motion capture; ``labels`` gives the letters LTL formulas use for rooms.
World files are YAML read by Drake's ``yaml_load_typed`` (unknown keys and
wrong types refused), with geometric checks on top; embedded worlds live in
``models/worlds/`` and are addressed by name. Any robot whose module says it
fits can work in one.
"""

# No `from __future__ import annotations`: Drake's yaml_load_typed needs real type objects.
import functools
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed
from pydrake.systems.sensors import CameraConfig

from ..planning.domains.corridor import Box, CorridorMap
from ..planning.domains.cleanup import AgentSpec, CleanupConfig, CleanupLayout, ConfigurationError, DoorSpec, RoomSpec
from .cleanup_geometry import check_block_placement
from .schema import ScenarioError, check_ranges, check_types, check_world_extent

MODELS = Path(__file__).resolve().parent.parent / "models"
WORLDS = MODELS / "worlds"


def immutable(cls):
    """Scenario values are never mutated after loading: share them instead of copying (Context clones)."""
    cls.__deepcopy__ = lambda self, memo: self
    return cls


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
class Corridor:
    """A box of free floor in a corridor world (W, m); touching or overlapping corridors open into each other."""

    x0: float = 0.0
    y0: float = 0.0
    x1: float = 0.0
    y1: float = 0.0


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
class World:
    """A continuous Cleanup World (``rooms``, ``doors``), or a corridor world (``corridors``: dissertation
    ch. 7, :mod:`groundplan.planning.domains.corridor`); ``labels`` maps an LTL proposition (``B``) to the
    room it means."""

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
    corridors: typing.List[Corridor] = field(default_factory=list)

    @functools.cached_property
    def corridor_map(self) -> CorridorMap | None:
        """The corridor geometry of a corridor world (its walls as segments), or None for a Cleanup World."""
        if not self.corridors:
            return None
        return CorridorMap(self.name, tuple(Box(c.x0, c.y0, c.x1, c.y1) for c in self.corridors), self.wall_thickness)

    @functools.cached_property
    def layout(self) -> CleanupLayout:
        """The grid Cleanup layout of the rooms and doors; raises ``ConfigurationError`` for a bad one."""
        first = self.rooms[0]
        return CleanupLayout(CleanupConfig(rooms=self.room_specs(), doors=self.door_specs(), objects=(),
                                           agent=AgentSpec(first.left + 1, first.bottom + 1)))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the map in W: the outer walls' outer faces."""
        if self.corridor_map is not None:
            return self.corridor_map.bounds
        c, h = self.cell_size, self.wall_thickness / 2
        return (min(r.left for r in self.rooms) * c - h, min(r.bottom for r in self.rooms) * c - h,
                max(r.right for r in self.rooms) * c + h, max(r.top for r in self.rooms) * c + h)

    def room_specs(self) -> tuple[RoomSpec, ...]:
        return tuple(RoomSpec(r.name, r.colour, r.left, r.bottom, r.right, r.top) for r in self.rooms)

    def door_specs(self) -> tuple[DoorSpec, ...]:
        return tuple(DoorSpec(d.name, d.x, d.y) for d in self.doors)

    def block(self, name: str) -> Block:
        return next(b for b in self.blocks if b.name == name)


def read_yaml(path: Path, schema, what: str):
    """``path`` read into dataclass ``schema`` by Drake's typed YAML loader, its types checked before and its
    ranges after (:mod:`.scenario_schema`); errors name the file and the key."""
    try:
        text = path.read_text()
    except OSError as err:
        raise ScenarioError(f"cannot read {what} {path}: {err.strerror}") from None
    except UnicodeDecodeError as err:
        raise ScenarioError(f"cannot read {what} {path}: not UTF-8 text (byte {err.start})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ScenarioError(f"cannot read {what} {path}: {err}") from None
    try:
        check_types(data, schema)
        loaded = yaml_load_typed(schema=schema, data=text)
        check_ranges(loaded)
    except ScenarioError as err:
        raise ScenarioError(f"{path}: {err}") from None
    except (RuntimeError, ValueError, TypeError) as err:
        raise ScenarioError(f"{path}: {err}") from None
    return loaded


def resolve_embedded(name_or_path: str | Path, folder: Path, what: str) -> Path:
    """A YAML file given by path, or the embedded one of that name in ``folder``."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    embedded = folder / f"{name_or_path}.yaml"
    if not embedded.exists():
        known = ", ".join(sorted(p.stem for p in folder.glob("*.yaml")))
        raise ScenarioError(f"no embedded {what} {str(name_or_path)!r} (known: {known}) and no such file")
    return embedded


def load_world(name_or_path: str | Path) -> World:
    """An embedded world by name (``cleanup-4room``) or a world YAML file, validated."""
    path = resolve_embedded(name_or_path, WORLDS, "world")
    world = read_yaml(path, World, "world")
    validate_world(world, str(path))
    return world


def positive(where: str, **values: float) -> None:
    """Refuse any value that is not a finite positive number, naming its key."""
    for key, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ScenarioError(f"{where}: {key} must be a positive number, got {value!r}")


def validate_world(world: World, where: str) -> None:
    """Grid layout, sizes, labels and block placement."""
    positive(where, cell_size=world.cell_size, wall_thickness=world.wall_thickness, wall_height=world.wall_height,
              door_width=world.door_width)
    if world.overhead_camera.camera_mode not in ("geometric", "image"):
        raise ScenarioError(f"{where}: overhead_camera: camera_mode must be 'geometric' or 'image', "
                            f"got {world.overhead_camera.camera_mode!r}")
    if world.door_width >= 2 * world.cell_size:
        raise ScenarioError(f"{where}: door_width {world.door_width} m is wider than two cells")
    if world.corridors:
        if world.rooms or world.doors:
            raise ScenarioError(f"{where}: a world has rooms and doors or corridors, not both")
        try:
            world.corridor_map
        except ValueError as err:
            raise ScenarioError(f"{where}: corridors: {err}") from None
        return
    if not world.rooms:
        raise ScenarioError(f"{where}: rooms: a world needs at least one room (or corridors)")
    try:
        check_world_extent(world)
    except ScenarioError as err:
        raise ScenarioError(f"{where}: {err}") from None
    try:
        world.layout
    except ConfigurationError as err:
        raise ScenarioError(f"{where}: layout: {err}") from None
    for letter, room in world.labels.items():
        if room not in world.layout.rooms:
            raise ScenarioError(f"{where}: labels: {letter!r} names no room ({room!r})")
    names = [b.name for b in world.blocks]
    if len(set(names)) != len(names):
        raise ScenarioError(f"{where}: blocks: two blocks share a name")
    for i, block in enumerate(world.blocks):
        problem = check_block_placement(world, block)
        if problem:
            raise ScenarioError(f"{where}: blocks[{i}]: {problem}")
