"""The table-top world of the Baxter experiment as data (dissertation 5.3.2, the pick-and-place domain).

How the lead uses it::

    world = load_world("baxter-table")                # or a path to a YAML file (kind: table)
    world.table.z, world.bin, world.aside, world.reveal, world.block_size
    world.tag_colours[7]                              # "green": the tag id table
    world.camera.width, world.camera.fov_y_deg        # the wrist camera's intrinsics
    x, y = sample_free_spot(world.reveal, rng, occupied_xy, world.block_size)

A table (top at ``table.z``) carries a bin, an ``aside`` area (the domain's
side table, where blocks that stay out of the bin go) and a ``reveal`` area
where a person puts new blocks down one at a time; the blocks are cubes of
``block_size`` in the colours of ``colours``, each with its own tag36h11 id
(``tags`` maps a colour to its ids). Frames: W on the floor, z up; Baxter's
base is welded at the origin facing +x and its left arm does the work, so
the table, the bin and the areas are placed in the left arm's reach. All
rectangles are axis-aligned in W: a centre (``x``, ``y``) and a ``length``
along x and a ``width`` along y. World files (``kind: table``) are YAML 1.2 read by Drake's
``yaml_load_typed`` (unknown keys and wrong types refused), with geometric
checks on top; embedded worlds live in ``models/worlds/``.
"""

# No `from __future__ import annotations`: Drake's yaml_load_typed needs real type objects.
import functools
import math
import typing
from dataclasses import dataclass, field

import numpy as np

from ..planning.domains import pick_place
from .apriltag_textures import TAG36H11_CODES
from .files import immutable, positive
from .schema import ScenarioError

BLOCK_CONTACTS = ("hydroelastic", "corners")


@immutable
@dataclass
class Area:
    """An axis-aligned rectangle on the table top: centre (x, y) in W, ``length`` along x, ``width`` along y."""

    x: float = 0.0
    y: float = 0.0
    length: float = 0.3
    width: float = 0.3

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) in W."""
        return (self.x - self.length / 2, self.y - self.width / 2, self.x + self.length / 2, self.y + self.width / 2)

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies inside, at least ``margin`` from every edge."""
        xmin, ymin, xmax, ymax = self.bounds
        return xmin + margin <= x <= xmax - margin and ymin + margin <= y <= ymax - margin


@immutable
@dataclass
class Table:
    """The table: top face at height ``z``, a slab of ``thickness`` under it, centre (x, y) in W."""

    x: float = 0.75
    y: float = 0.2
    z: float = 0.75
    length: float = 0.6
    width: float = 1.2
    thickness: float = 0.04

    @property
    def top(self) -> Area:
        return Area(self.x, self.y, self.length, self.width)


@immutable
@dataclass
class Bin:
    """An open box on the table: inner ``length`` x ``width``, walls of ``wall_height`` and ``wall_thickness``."""

    x: float = 0.65
    y: float = 0.6
    length: float = 0.2
    width: float = 0.2
    wall_height: float = 0.08
    wall_thickness: float = 0.01
    floor_thickness: float = 0.01

    @property
    def footprint(self) -> Area:
        """The bin's outer rectangle on the table."""
        return Area(self.x, self.y, self.length + 2 * self.wall_thickness, self.width + 2 * self.wall_thickness)

    @property
    def inside(self) -> Area:
        return Area(self.x, self.y, self.length, self.width)


@immutable
@dataclass
class WristCamera:
    """The wrist camera's intrinsics: square pixels, principal point at the image centre (Drake's ``CameraInfo``).

    Baxter's hand camera streams up to 640 x 400 at up to 30 fps; 640 x 400
    with a 50 degree vertical field of view sees a 0.34 m x 0.54 m patch of
    the table from 0.36 m above the blocks' tops, a 36 mm tag about 40
    pixels wide (4 pixels per tag cell). ``depth_min``/``depth_max`` (m)
    bound the depth image; nearer or farther reads as no return. ``mode``:
    "image" (rendered, tags and depth) or "geometric" (true poses plus noise,
    for speed), as :class:`~groundplan.systems.wrist_perception.WristPerception` takes it.
    """

    mode: str = "image"
    width: int = 640
    height: int = 400
    fov_y_deg: float = 50.0
    depth_min: float = 0.1
    depth_max: float = 2.0


TABLE, BIN_AREA, ASIDE_AREA = "table", "bin", "aside"
"""The regions of the table top a block can be in."""


@immutable
@dataclass
class TabletopWorld:
    """A table with a bin, an aside area and a reveal area; tagged blocks of four colours.

    ``block_contact``: how blocks touch (:data:`BLOCK_CONTACTS`): "hydroelastic"
    (compliant boxes) or "corners" (point contact at corner spheres, about
    half the simulation cost; see :func:`~groundplan.worlds.table_scene.add_tagged_block`).
    """

    kind: str = "table"
    name: str = ""
    table: Table = field(default_factory=Table)
    bin: Bin = field(default_factory=Bin)
    aside: Area = field(default_factory=Area)
    reveal: Area = field(default_factory=Area)
    block_size: float = 0.04
    tag_edge: float = 0.036
    block_contact: str = "hydroelastic"
    colours: typing.Dict[str, list[float]] = field(default_factory=dict)
    tags: typing.Dict[str, list[int]] = field(default_factory=dict)
    camera: WristCamera = field(default_factory=WristCamera)

    @functools.cached_property
    def tag_colours(self) -> dict[int, str]:
        """The tag id table: tag36h11 id -> colour name."""
        return {tag_id: colour for colour, ids in self.tags.items() for tag_id in ids}

    @property
    def tag_ids(self) -> tuple[int, ...]:
        return tuple(sorted(self.tag_colours))

    def rgb(self, colour: str) -> np.ndarray:
        return np.asarray(self.colours[colour], dtype=float)

    needs_task = True
    blocks_start_hidden = True
    """Blocks wait out of sight until a person puts them down (the table's perturbation)."""

    def region_of(self, x: float, y: float) -> str | None:
        """``bin``, ``aside``, ``table`` or None (off the table) for a point of the table top."""
        if self.bin.footprint.contains(x, y):
            return BIN_AREA
        if self.aside.contains(x, y):
            return ASIDE_AREA
        return TABLE if self.table.top.contains(x, y) else None

    def formula_propositions(self) -> tuple[str, ...]:
        """The pick-and-place domain's propositions (dissertation 5.3.2)."""
        return tuple(pick_place.propositions())

    def validate(self, where: str) -> None:
        validate_tabletop_world(self, where)


def _disjoint(a: Area, b: Area) -> bool:
    ax0, ay0, ax1, ay1 = a.bounds
    bx0, by0, bx1, by1 = b.bounds
    return ax1 <= bx0 or bx1 <= ax0 or ay1 <= by0 or by1 <= ay0


def _inside(inner: Area, outer: Area) -> bool:
    ix0, iy0, ix1, iy1 = inner.bounds
    ox0, oy0, ox1, oy1 = outer.bounds
    return ox0 <= ix0 and ix1 <= ox1 and oy0 <= iy0 and iy1 <= oy1


def validate_tabletop_world(world: TabletopWorld, where: str) -> None:
    """Sizes, colours, the tag table, and the bin and areas inside the table and apart from each other."""
    t, b, c = world.table, world.bin, world.camera
    positive(f"{where}: table", z=t.z, length=t.length, width=t.width, thickness=t.thickness)
    positive(f"{where}: bin", length=b.length, width=b.width, wall_height=b.wall_height,
             wall_thickness=b.wall_thickness, floor_thickness=b.floor_thickness)
    positive(where, block_size=world.block_size, tag_edge=world.tag_edge)
    positive(f"{where}: camera", width=c.width, height=c.height, fov_y_deg=c.fov_y_deg, depth_min=c.depth_min,
             depth_max=c.depth_max)
    for key, area in (("aside", world.aside), ("reveal", world.reveal)):
        positive(f"{where}: {key}", length=area.length, width=area.width)
    if world.tag_edge > world.block_size:
        raise ScenarioError(f"{where}: tag_edge {world.tag_edge} m is wider than the block's top "
                            f"({world.block_size} m)")
    if world.block_contact not in BLOCK_CONTACTS:
        raise ScenarioError(f"{where}: block_contact must be one of {', '.join(BLOCK_CONTACTS)}, "
                            f"got {world.block_contact!r}")
    if c.mode not in ("image", "geometric"):
        raise ScenarioError(f"{where}: camera: mode must be 'image' or 'geometric', got {c.mode!r}")
    if not c.fov_y_deg < 180 or c.depth_min >= c.depth_max:
        raise ScenarioError(f"{where}: camera: needs fov_y_deg < 180 and depth_min < depth_max")
    if min(b.length, b.width) <= world.block_size:
        raise ScenarioError(f"{where}: bin: inner length and width must exceed block_size {world.block_size} m")
    areas = {"bin": b.footprint, "aside": world.aside, "reveal": world.reveal}
    for key, area in areas.items():
        if not _inside(area, t.top):
            raise ScenarioError(f"{where}: {key}: {area.bounds} (xmin, ymin, xmax, ymax) is not inside the table "
                                f"{t.top.bounds}")
    keys = list(areas)
    for i, first in enumerate(keys):
        for second in keys[i + 1:]:
            if not _disjoint(areas[first], areas[second]):
                raise ScenarioError(f"{where}: {first} and {second} overlap on the table")
    for name, rgb in world.colours.items():
        if len(rgb) != 3 or not all(0.0 <= v <= 1.0 for v in rgb):
            raise ScenarioError(f"{where}: colours: {name}: needs three values in [0, 1], got {rgb}")
    if not world.colours:
        raise ScenarioError(f"{where}: colours: a world needs at least one colour")
    seen: set[int] = set()
    for colour, ids in world.tags.items():
        if colour not in world.colours:
            raise ScenarioError(f"{where}: tags: {colour!r} is not one of the colours ({', '.join(world.colours)})")
        for tag_id in ids:
            if not 0 <= tag_id < len(TAG36H11_CODES):
                raise ScenarioError(f"{where}: tags: {colour}: tag36h11 id {tag_id} has no texture "
                                    f"(ids 0..{len(TAG36H11_CODES) - 1})")
            if tag_id in seen:
                raise ScenarioError(f"{where}: tags: {colour}: id {tag_id} is given twice (every block has its own id)")
            seen.add(tag_id)


def sample_free_spot(area: Area, rng: np.random.Generator, occupied_xy, block_size: float,
                     clearance: float = 0.01, attempts: int = 200) -> tuple[float, float] | None:
    """A uniformly random (x, y) in ``area`` for a block of ``block_size`` at any yaw, or None if none is found.

    The spot keeps the block's whole footprint inside the area and its
    centre at least a block diagonal plus ``clearance`` from every centre in
    ``occupied_xy`` (so blocks never touch, whatever their yaws).
    """
    half_diagonal = block_size / math.sqrt(2)
    spacing = 2 * half_diagonal + clearance
    xmin, ymin, xmax, ymax = area.bounds
    occupied = np.asarray(list(occupied_xy), dtype=float).reshape(-1, 2)
    for _ in range(attempts):
        x = rng.uniform(xmin + half_diagonal, xmax - half_diagonal)
        y = rng.uniform(ymin + half_diagonal, ymax - half_diagonal)
        if not len(occupied) or np.min(np.hypot(occupied[:, 0] - x, occupied[:, 1] - y)) >= spacing:
            return float(x), float(y)
    return None
