"""Corridor worlds as geometry: free space as a union of boxes, its walls as segments (dissertation ch. 7).

The symbol-learning experiments run in office corridors: straight stretches,
T and L intersections, crossings and dead ends. A :class:`CorridorMap` is
the union of axis-aligned free boxes (x0, y0, x1, y1 in W, metres); its
walls are the parts of the boxes' edges with no free space on their outer
side (:func:`wall_segments`), so two boxes that touch or overlap open into
each other. The segments are the walls' inner faces: the LIDAR's ray caster
(:mod:`groundplan.planning.motion.raycast`) casts against them, and the
Drake world builds each as a slab of ``wall_thickness`` just outside them,
so a scan is the same in the recorder, the grounding and the simulator.
:class:`GoalRegion` is a behaviour's ground truth: where the robot must end
(a box, and a heading within a tolerance).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..motion.occupancy import OccupancyMap, Rectangle, merge_spans
from ..motion.se2 import wrap_angle

BEHAVIOURS = ("turn_right", "turn_left", "corridor_end", "intersection_left", "intersection_right")
"""The Turtlebot's five demonstrated behaviours (dissertation 7.4): turn right or left on the spot, go straight
to the end of the corridor, go straight and turn left or right at the intersection."""
ALL_BEHAVIOURS = BEHAVIOURS + ("inplace_left", "inplace_right", "intersection")
"""Every behaviour a corridor scenario may write down and a demonstration may be labelled with: the Turtlebot's
five, a holonomic turn left or right in place and going to the intersection (the Movo's, dissertation 7.4)."""

YAW = "yaw"
"""The agent's heading attribute in a corridor world's state (rad, W frame; ``x``/``y`` as in Cleanup)."""
DRIVE_TO_POSE = "driveToPose"
"""The leaf subtask of a corridor world: ``driveToPose((x, y, yaw), ...)``, reach any of the poses (W)."""


@dataclass(frozen=True)
class Box:
    """An axis-aligned box of free floor, corners (x0, y0) and (x1, y1) in W."""

    x0: float
    y0: float
    x1: float
    y1: float

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return (x >= self.x0) & (x <= self.x1) & (y >= self.y0) & (y <= self.y1)


@dataclass(frozen=True)
class GoalRegion:
    """Where a behaviour must leave the robot: inside ``box``, heading within ``yaw_tol_deg`` of ``yaw_deg``."""

    box: Box
    yaw_deg: float
    yaw_tol_deg: float = 30.0

    def holds(self, x: float, y: float, yaw: float) -> bool:
        inside = bool(self.box.contains(np.asarray(x), np.asarray(y)))
        return inside and bool(abs(wrap_angle(yaw - math.radians(self.yaw_deg))) <= math.radians(self.yaw_tol_deg))

    @property
    def centre(self) -> tuple[float, float]:
        return ((self.box.x0 + self.box.x1) / 2, (self.box.y0 + self.box.y1) / 2)


def _subtract(span: tuple[float, float], cuts: list[tuple[float, float]]) -> list[tuple[float, float]]:
    pieces = [span]
    for c0, c1 in cuts:
        pieces = [p for a, b in pieces for p in ((a, min(b, c0)), (max(a, c1), b)) if p[1] - p[0] > 1e-9]
    return pieces


def wall_segments(boxes: tuple[Box, ...]) -> list[tuple[bool, float, int, float, float]]:
    """The walls of the union of ``boxes``: (horizontal, line, outward side +1/-1, start, end), merged per line.

    A box's bottom edge (line y0, outward -1) is wall where no other box holds
    free floor just below it; likewise for the other three edges.
    """
    lines: dict[tuple[bool, float, int], list[tuple[float, float]]] = defaultdict(list)
    for i, b in enumerate(boxes):
        others = [o for j, o in enumerate(boxes) if j != i]
        edges = ((True, b.y0, -1, (b.x0, b.x1)), (True, b.y1, +1, (b.x0, b.x1)),
                 (False, b.x0, -1, (b.y0, b.y1)), (False, b.x1, +1, (b.y0, b.y1)))
        for horizontal, line, side, span in edges:
            cuts = []
            for o in others:
                lo, hi = (o.y0, o.y1) if horizontal else (o.x0, o.x1)
                beyond = (lo < line <= hi) if side < 0 else (lo <= line < hi)
                if beyond:
                    a, b_ = (o.x0, o.x1) if horizontal else (o.y0, o.y1)
                    cuts.append((a, b_))
            lines[(horizontal, line, side)].extend(_subtract(span, cuts))
    return [(h, line, side, a, b) for (h, line, side), spans in sorted(lines.items()) for a, b in merge_spans(spans)]


@dataclass(frozen=True)
class CorridorMap:
    """A corridor world: free ``boxes`` (W, m), walls ``wall_thickness`` thick just outside their boundary."""

    name: str
    boxes: tuple[Box, ...]
    wall_thickness: float = 0.05

    def __post_init__(self) -> None:
        if not self.boxes:
            raise ValueError(f"corridor map {self.name!r} has no corridors")
        for i, b in enumerate(self.boxes):
            if not (b.x1 > b.x0 and b.y1 > b.y0):
                raise ValueError(f"corridor map {self.name!r}: corridors[{i}] is empty ({b})")

    def __deepcopy__(self, memo) -> "CorridorMap":
        return self

    @cached_property
    def walls(self) -> list[tuple[bool, float, int, float, float]]:
        return wall_segments(self.boxes)

    @cached_property
    def segments(self) -> np.ndarray:
        """(S, 4) wall faces [x0, y0, x1, y1] for the ray caster."""
        rows = [(a, line, b, line) if h else (line, a, line, b) for h, line, _, a, b in self.walls]
        segments = np.array(rows, dtype=float)
        segments.setflags(write=False)
        return segments

    def wall_rectangles(self) -> list[Rectangle]:
        """Each wall as a slab just outside its face (for the Drake world and the occupancy map)."""
        t = self.wall_thickness
        out = []
        for horizontal, line, side, a, b in self.walls:
            mid, half = (a + b) / 2, (b - a) / 2
            across = line + side * t / 2
            out.append(Rectangle(mid, across, 0.0, half, t / 2) if horizontal else Rectangle(across, mid, 0.0, t / 2, half))
        return out

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax): the free boxes with their walls."""
        t = self.wall_thickness
        return (min(b.x0 for b in self.boxes) - t, min(b.y0 for b in self.boxes) - t,
                max(b.x1 for b in self.boxes) + t, max(b.y1 for b in self.boxes) + t)

    def is_free(self, x, y) -> np.ndarray:
        """Whether each point lies on free floor (inside some box)."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return np.logical_or.reduce([b.contains(x, y) for b in self.boxes])

    @cached_property
    def occupancy(self) -> OccupancyMap:
        """The walls as an occupancy map with a distance field (1 cm), for motion planning and rollouts."""
        return OccupancyMap.from_rectangles(self.bounds, self.wall_rectangles(), resolution=0.01)

    def free_poses(self, spacing: float, headings: int, clearance: float) -> np.ndarray:
        """(N, 3) poses on a ``spacing`` grid of free floor at least ``clearance`` from every wall, each
        with ``headings`` evenly spread yaws."""
        xmin, ymin, xmax, ymax = self.bounds
        xs, ys = np.arange(xmin + spacing / 2, xmax, spacing), np.arange(ymin + spacing / 2, ymax, spacing)
        gx, gy = (g.ravel() for g in np.meshgrid(xs, ys, indexing="ij"))
        keep = self.is_free(gx, gy) & (self.occupancy.clearance(np.column_stack([gx, gy])) >= clearance)
        yaws = np.arange(headings) * 2 * math.pi / headings - math.pi
        points = np.column_stack([gx[keep], gy[keep]])
        return np.column_stack([np.repeat(points, len(yaws), axis=0), np.tile(yaws, len(points))])
