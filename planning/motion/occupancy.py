"""Planar occupancy: rectangles, robot footprints and a Euclidean distance field.

A signed distance field is precomputed once on a grid: exact distances to
rectangles at the cell centres (``from_rectangles``), or the Euclidean distance
transform of a boolean grid (``from_grid``, scipy.ndimage.distance_transform_edt).
Clearance queries then cost one array lookup per point.  ``clearance``
returns a *lower bound* on the true distance to the nearest obstacle (the
cell-centre value minus half a cell diagonal, since distance is 1-Lipschitz),
so a footprint declared free really is free.

The footprint is checked as a set of covering circles (each circle contains
one cell of a subdivided rectangle), so ``is_free`` is conservative too: a
pose is free when every covering circle keeps ``margin`` from every obstacle.
This is the distance-field collision test of LaValle 2006, Sec. 5.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy import ndimage

Circle = tuple[float, float, float]


@dataclass(frozen=True)
class Rectangle:
    """An oriented rectangle: centre (cx, cy), yaw (rad), half extents (m).

    The frame is the caller's: world frame W for obstacles, body frame B
    (x forward, y left) for footprint parts.
    """

    cx: float
    cy: float
    yaw: float
    half_length: float
    half_width: float

    def corners(self) -> np.ndarray:
        """The four corners, counter-clockwise, as a (4, 2) array."""
        local = np.array(
            [
                [self.half_length, self.half_width],
                [-self.half_length, self.half_width],
                [-self.half_length, -self.half_width],
                [self.half_length, -self.half_width],
            ]
        )
        return local @ _rotation(self.yaw).T + (self.cx, self.cy)

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Exact signed distance from (N, 2) points (negative inside)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx = points[:, 0] - self.cx
        dy = points[:, 1] - self.cy
        qx = np.abs(c * dx + s * dy) - self.half_length
        qy = np.abs(-s * dx + c * dy) - self.half_width
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        inside = np.minimum(np.maximum(qx, qy), 0.0)
        return outside + inside

    def covering_circles(self, spacing: float) -> np.ndarray:
        """Circles (K, 3) whose union contains the rectangle.

        The rectangle is cut into cells no longer than ``spacing`` on either
        side; each cell gets the circle through its corners.
        """
        n_long = max(1, math.ceil(2.0 * self.half_length / spacing))
        n_wide = max(1, math.ceil(2.0 * self.half_width / spacing))
        cell_long = 2.0 * self.half_length / n_long
        cell_wide = 2.0 * self.half_width / n_wide
        u = -self.half_length + cell_long * (np.arange(n_long) + 0.5)
        w = -self.half_width + cell_wide * (np.arange(n_wide) + 0.5)
        local = np.stack(np.meshgrid(u, w, indexing="ij"), axis=-1).reshape(-1, 2)
        centres = local @ _rotation(self.yaw).T + (self.cx, self.cy)
        radius = 0.5 * math.hypot(cell_long, cell_wide)
        return np.column_stack([centres, np.full(len(centres), radius)])


@dataclass(frozen=True)
class Footprint:
    """A robot outline in the body frame B: union of rectangles and circles.

    ``circles`` holds (cx, cy, r) tuples.  ``check_spacing`` is the cell size
    used to cover rectangles with circles for collision checks.
    """

    rectangles: tuple[Rectangle, ...] = ()
    circles: tuple[Circle, ...] = ()
    check_spacing: float = 0.02
    _covering: np.ndarray = field(init=False, repr=False, compare=False)
    _columns: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        parts = [np.asarray(self.circles, dtype=float).reshape(-1, 3)]
        parts += [r.covering_circles(self.check_spacing) for r in self.rectangles]
        covering = np.concatenate(parts)
        if len(covering) == 0:
            raise ValueError("a Footprint needs at least one rectangle or circle")
        covering.setflags(write=False)
        object.__setattr__(self, "_covering", covering)
        object.__setattr__(self, "_columns", tuple(np.ascontiguousarray(covering[:, k]) for k in range(3)))

    @property
    def covering(self) -> np.ndarray:
        """Body-frame covering circles (K, 3): cx, cy, r."""
        return self._covering

    @property
    def covering_columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Covering-circle x, y and r as three contiguous arrays."""
        return self._columns

    @property
    def reach(self) -> float:
        """Largest distance from the body origin to a covering-circle centre."""
        return float(np.max(np.hypot(self._covering[:, 0], self._covering[:, 1])))

    def with_parts(
        self, rectangles: Sequence[Rectangle] = (), circles: Sequence[Circle] = ()
    ) -> "Footprint":
        """This footprint plus extra parts (e.g. a block held at the front)."""
        return Footprint(
            self.rectangles + tuple(rectangles),
            self.circles + tuple(circles),
            self.check_spacing,
        )

    def points(self, spacing: float) -> np.ndarray:
        """Points (N, 2) in B on the boundary and interior of every part."""
        clouds = []
        for cx, cy, r in self.circles:
            for radius in np.arange(r, 0.0, -spacing):
                n = max(1, math.ceil(2.0 * math.pi * radius / spacing))
                a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
                clouds.append(np.column_stack([cx + radius * np.cos(a), cy + radius * np.sin(a)]))
            clouds.append(np.array([[cx, cy]]))
        for rect in self.rectangles:
            n_long = max(1, math.ceil(2.0 * rect.half_length / spacing)) + 1
            n_wide = max(1, math.ceil(2.0 * rect.half_width / spacing)) + 1
            u = np.linspace(-rect.half_length, rect.half_length, n_long)
            w = np.linspace(-rect.half_width, rect.half_width, n_wide)
            local = np.stack(np.meshgrid(u, w, indexing="ij"), axis=-1).reshape(-1, 2)
            clouds.append(local @ _rotation(rect.yaw).T + (rect.cx, rect.cy))
        return np.concatenate(clouds)


class OccupancyMap:
    """A bounded planar world with a precomputed signed distance field.

    Everything outside ``bounds`` = (xmin, ymin, xmax, ymax) is occupied.
    Extra rectangles added with ``with_obstacles`` are kept exact (analytic
    distance) so adding a block for one query costs no rasterisation.
    """

    def __init__(
        self,
        bounds: tuple[float, float, float, float],
        resolution: float,
        signed_distance: np.ndarray,
        extra_obstacles: tuple[Rectangle, ...] = (),
    ) -> None:
        self.bounds = tuple(float(b) for b in bounds)
        self.resolution = float(resolution)
        self._field = signed_distance
        self._shape = np.array(signed_distance.shape) - 1
        self._origin = np.array(self.bounds[:2]) - resolution
        self.extra_obstacles = extra_obstacles

    def __deepcopy__(self, memo) -> "OccupancyMap":
        """A map is never changed after construction (``with_obstacles`` makes a new one): share it."""
        return self

    @classmethod
    def from_rectangles(
        cls,
        bounds: tuple[float, float, float, float],
        obstacles: Sequence[Rectangle],
        resolution: float = 0.01,
    ) -> "OccupancyMap":
        """Exact signed distance to world-frame rectangles and the bounds, sampled
        at cell centres (a one-cell rim outside the bounds included)."""
        centres, shape = _cell_centres(bounds, resolution)
        xmin, ymin, xmax, ymax = bounds
        distance = np.minimum.reduce(
            [centres[:, 0] - xmin, xmax - centres[:, 0], centres[:, 1] - ymin, ymax - centres[:, 1]]
        )
        for rect in obstacles:
            np.minimum(distance, rect.distance(centres), out=distance)
        lower_bound = distance.reshape(shape) - resolution * math.sqrt(0.5)
        return cls(bounds, resolution, lower_bound)

    @classmethod
    def from_grid(
        cls,
        bounds: tuple[float, float, float, float],
        occupied: np.ndarray,
        resolution: float,
    ) -> "OccupancyMap":
        """A map from a boolean grid (cell [i, j] covers x = xmin + i*res ...),
        via the Euclidean distance transform (scipy.ndimage.distance_transform_edt)."""
        _, shape = _cell_centres(bounds, resolution)
        padded = np.ones(shape, dtype=bool)
        inner = np.asarray(occupied, dtype=bool)
        if inner.shape != (shape[0] - 2, shape[1] - 2):
            raise ValueError(f"occupied grid {inner.shape} does not match bounds and resolution {shape}")
        padded[1:-1, 1:-1] = inner
        outside = ndimage.distance_transform_edt(~padded)
        inside = ndimage.distance_transform_edt(padded)
        lower_bound = (outside - inside) * resolution - resolution * math.sqrt(2.0)
        return cls(bounds, resolution, lower_bound)

    def with_obstacles(self, obstacles: Sequence[Rectangle]) -> "OccupancyMap":
        """A copy sharing the distance field, with extra exact obstacles."""
        return OccupancyMap(
            self.bounds,
            self.resolution,
            self._field,
            self.extra_obstacles + tuple(obstacles),
        )

    def clearance(self, points_world: np.ndarray) -> np.ndarray:
        """Lower bound (N,) on the distance from world points to any obstacle.

        Negative inside obstacles and outside the bounds.
        """
        points = np.asarray(points_world, dtype=float).reshape(-1, 2)
        return self._clearance_xy(points[:, 0], points[:, 1])

    def _clearance_xy(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        inverse = 1.0 / self.resolution
        i = ((x - self._origin[0]) * inverse).astype(np.intp)
        j = ((y - self._origin[1]) * inverse).astype(np.intp)
        np.maximum(i, 0, out=i)
        np.minimum(i, self._shape[0], out=i)
        np.maximum(j, 0, out=j)
        np.minimum(j, self._shape[1], out=j)
        result = self._field[i, j]
        if self.extra_obstacles:
            points = np.column_stack([x.ravel(), y.ravel()])
            for rect in self.extra_obstacles:
                result = np.minimum(result, rect.distance(points).reshape(result.shape))
        return result

    def slack(self, footprint: Footprint, poses: np.ndarray, margin: float) -> np.ndarray:
        """Per pose (M,), the smallest clearance of any covering circle minus margin.

        ``poses`` are (M, 3) world-frame x, y, theta; a pose is free iff its
        slack is >= 0.
        """
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        bx, by, radius = footprint.covering_columns
        c = np.cos(poses[:, 2:3])
        s = np.sin(poses[:, 2:3])
        wx = poses[:, 0:1] + c * bx - s * by
        wy = poses[:, 1:2] + s * bx + c * by
        free_distance = self._clearance_xy(wx, wy) - radius
        return free_distance.min(axis=1) - margin

    def free_mask(self, footprint: Footprint, poses: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Vectorised ``is_free`` over (M, 3) poses."""
        return self.slack(footprint, poses, margin) >= 0.0

    def is_free(self, footprint: Footprint, pose: Sequence[float], margin: float = 0.0) -> bool:
        """True if ``footprint`` at world pose (x, y, theta) keeps ``margin`` clear."""
        return self.pose_slack(footprint, pose, margin) >= 0.0

    def pose_slack(self, footprint: Footprint, pose: Sequence[float], margin: float = 0.0) -> float:
        """``slack`` for one pose, with fewer numpy calls (the planner's hot path)."""
        x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
        c, s = math.cos(theta), math.sin(theta)
        if self.extra_obstacles:
            return float(self.slack(footprint, np.array([x, y, theta]), margin)[0])
        cells = footprint.covering[:, :2] @ np.array([[c, s], [-s, c]])
        cells += (x - self._origin[0], y - self._origin[1])
        cells *= 1.0 / self.resolution
        index = cells.astype(np.intp)
        np.maximum(index, 0, out=index)
        np.minimum(index, self._shape, out=index)
        values = self._field[index[:, 0], index[:, 1]]
        values -= footprint.covering[:, 2]
        return float(values.min()) - margin


def merge_spans(spans: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """The union of 1-D spans [a, b] along one wall line, as sorted disjoint spans (touching ones joined,
    empty ones dropped): walls shared by two rooms or corridors are built once."""
    merged: list[list[float]] = []
    for a, b in sorted(spans):
        if merged and a <= merged[-1][1] + 1e-9:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged if b - a > 1e-6]


def _cell_centres(bounds, resolution) -> tuple[np.ndarray, tuple[int, int]]:
    """Centres (N, 2) of a grid over ``bounds`` padded by one cell, and its shape."""
    xmin, ymin, xmax, ymax = bounds
    if not (xmax > xmin and ymax > ymin):
        raise ValueError(f"empty bounds {bounds}")
    nx = math.ceil((xmax - xmin) / resolution - 1e-9) + 2
    ny = math.ceil((ymax - ymin) / resolution - 1e-9) + 2
    xs = xmin + resolution * (np.arange(nx) - 0.5)
    ys = ymin + resolution * (np.arange(ny) - 0.5)
    centres = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    return centres, (nx, ny)


def _rotation(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])
