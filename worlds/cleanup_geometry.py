"""Metric geometry of a continuous Cleanup World: walls, regions, targets (W frame).

Walls run along the centre lines of the rooms' boundary cells; shared walls
are built once and doorway gaps are cut out of them. A point belongs to a
room when it lies between the room's wall lines, and to a doorway when it
lies in the gap within half a cell of the wall line (so the doorway region
is the door cell, as in the grid domain).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from ..planning.motion.occupancy import Footprint, OccupancyMap, Rectangle, merge_spans
from .world import PlanarWorld

"""The one region of a corridor world (its free floor)."""


@dataclass(frozen=True)
class WallSegment:
    """A wall slab along a grid line: ``horizontal`` walls lie at y = ``line``, from ``start`` to ``end`` (m)."""

    horizontal: bool
    line: float
    start: float
    end: float

    def rectangle(self, thickness: float) -> Rectangle:
        centre, half = (self.start + self.end) / 2, (self.end - self.start) / 2 + thickness / 2
        if self.horizontal:
            return Rectangle(centre, self.line, 0.0, half, thickness / 2)
        return Rectangle(self.line, centre, 0.0, thickness / 2, half)


def _cut(intervals: list[tuple[float, float]], gap: tuple[float, float]) -> list[tuple[float, float]]:
    out = []
    for a, b in intervals:
        if gap[1] <= a or gap[0] >= b:
            out.append((a, b))
            continue
        if gap[0] > a:
            out.append((a, gap[0]))
        if gap[1] < b:
            out.append((gap[1], b))
    return out


def wall_segments(world: PlanarWorld) -> list[WallSegment]:
    """Every wall of the layout once, doorway gaps removed."""
    c = world.cell_size
    lines: dict[tuple[bool, float], list[tuple[float, float]]] = defaultdict(list)
    for r in world.rooms:
        lines[(True, r.bottom * c)].append((r.left * c, r.right * c))
        lines[(True, r.top * c)].append((r.left * c, r.right * c))
        lines[(False, r.left * c)].append((r.bottom * c, r.top * c))
        lines[(False, r.right * c)].append((r.bottom * c, r.top * c))
    segments = []
    for (horizontal, line), intervals in sorted(lines.items()):
        spans = merge_spans(intervals)
        for door in world.doors:
            along, across = (door.x * c, door.y * c) if horizontal else (door.y * c, door.x * c)
            if math.isclose(across, line):
                spans = _cut(spans, (along - world.door_width / 2, along + world.door_width / 2))
        segments.extend(WallSegment(horizontal, line, a, b) for a, b in spans if b - a > 1e-6)
    return segments


def room_wall_visuals(world: PlanarWorld) -> Iterator[tuple[str, str, Rectangle]]:
    """(room, colour, rectangle) facings: each room's walls painted its colour on the inside."""
    t, c = world.wall_thickness, world.cell_size
    segments = wall_segments(world)
    for r in world.rooms:
        x0, y0, x1, y1 = r.left * c, r.bottom * c, r.right * c, r.top * c
        for seg in segments:
            if seg.horizontal and seg.line in (y0, y1):
                a, b = max(seg.start, x0), min(seg.end, x1)
                inward = t / 4 if seg.line == y0 else -t / 4
                if b > a:
                    yield r.name, r.colour, Rectangle((a + b) / 2, seg.line + inward, 0.0, (b - a) / 2, t / 4 + 0.002)
            elif not seg.horizontal and seg.line in (x0, x1):
                a, b = max(seg.start, y0), min(seg.end, y1)
                inward = t / 4 if seg.line == x0 else -t / 4
                if b > a:
                    yield r.name, r.colour, Rectangle(seg.line + inward, (a + b) / 2, 0.0, t / 4 + 0.002, (b - a) / 2)


def occupancy_map(world: PlanarWorld, resolution: float = 0.01) -> OccupancyMap:
    """The walls as an occupancy map with a distance field, for motion planning."""
    return OccupancyMap.from_rectangles(world.bounds, world.wall_rectangles(), resolution=resolution)


def region_of_point(world: PlanarWorld, x: float, y: float) -> str | None:
    """The doorway or room containing (x, y) in W, or None (inside a wall or outside the map); in a corridor
    use ``world.region_of``, which every kind of world answers."""
    c, h = world.cell_size, world.wall_thickness / 2
    for d in world.doors:
        horizontal_wall = (d.x - 1, d.y) not in world.layout.region_at or (d.x + 1, d.y) not in world.layout.region_at
        along, across = (x - d.x * c, y - d.y * c) if horizontal_wall else (y - d.y * c, x - d.x * c)
        if abs(along) < world.door_width / 2 and abs(across) < c / 2:
            return d.name
    for r in world.rooms:
        if r.left * c + h < x < r.right * c - h and r.bottom * c + h < y < r.top * c - h:
            return r.name
    return None


def cell_of_point(world: PlanarWorld, x: float, y: float) -> tuple[int, int] | None:
    """The grid cell of (x, y): the door cell in a doorway, else the nearest interior cell of its room."""
    region = region_of_point(world, x, y)
    if region is None:
        return None
    if region in world.layout.door_at.values():
        return world.layout.region_cells[region][0]
    r = world.layout.rooms[region]
    c = world.cell_size
    return (int(np.clip(round(x / c), r.left + 1, r.right - 1)), int(np.clip(round(y / c), r.bottom + 1, r.top - 1)))


def region_centre(world: PlanarWorld, region: str) -> tuple[float, float]:
    c = world.cell_size
    if region in world.layout.rooms:
        r = world.layout.rooms[region]
        return ((r.left + r.right) / 2 * c, (r.bottom + r.top) / 2 * c)
    (x, y), = world.layout.region_cells[region]
    return (x * c, y * c)


def door_crossing(world: PlanarWorld, door: str, room: str) -> tuple[float, float, float]:
    """A point ``room``-side of ``door``, one cell in from its wall, and the yaw pointing into the room."""
    c = world.cell_size
    (dx, dy), = world.layout.region_cells[door]
    for ox, oy in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        if world.layout.region_at.get((dx + ox, dy + oy)) == room:
            return ((dx + ox) * c, (dy + oy) * c, math.atan2(oy, ox))
    raise ValueError(f"door {door!r} does not open into {room!r}")


def check_block_placement(world: PlanarWorld, block) -> str | None:
    """Why ``block`` cannot stand where it is (inside a wall, outside every room), or None."""
    walls = occupancy_map(world, resolution=0.01)
    shape = Footprint(rectangles=(Rectangle(0.0, 0.0, 0.0, block.size / 2, block.size / 2),), circles=())
    if region_of_point(world, block.x, block.y) is None or not walls.is_free(shape, (block.x, block.y, block.yaw), 0.0):
        return f"block {block.name!r} at ({block.x}, {block.y}) is inside a wall or outside every room"
    return None


def check_base_start(world: PlanarWorld, footprint: Footprint, x: float, y: float, yaw: float, radius: float,
                     margin: float = 0.0) -> str | None:
    """Why a mobile base with ``footprint`` (bounding radius ``radius``) cannot start at (x, y, yaw) with
    ``margin`` m to spare from the walls, or None."""
    xmin, ymin, xmax, ymax = world.bounds
    if not (xmin < x < xmax and ymin < y < ymax):
        return f"robot at ({x}, {y}) is outside the map x {xmin:.2f}..{xmax:.2f}, y {ymin:.2f}..{ymax:.2f}"
    if not occupancy_map(world, resolution=0.01).is_free(footprint, (x, y, yaw), margin):
        return f"robot at ({x}, {y}, yaw {yaw:.2f}) overlaps a wall"
    if world.region_of(x, y) is None:
        return f"robot at ({x}, {y}) is outside every room"
    for block in world.blocks:
        if math.hypot(x - block.x, y - block.y) < radius + block.size * 0.71:
            return f"robot at ({x}, {y}) overlaps block {block.name!r}"
    return None
