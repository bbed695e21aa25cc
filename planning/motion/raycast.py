"""A planar LIDAR against line segments, in pure numpy (the scan model shared by demos, grounding and the robot).

The scanner of :class:`ScanModel` sits at a planar pose (x, y, yaw in W);
ray i leaves it at angle ``yaw + a_i``, with the a_i spread evenly over
[-fov/2, +fov/2] (a = 0 straight ahead), exactly as the Drake LIDAR
(:class:`groundplan.systems.lidar.PlanarLidar`) spreads them. Each ray's
range is its distance to the nearest segment it crosses (the world's wall
faces); a ray that hits nothing within ``range_max`` reports ``miss_range``
(inf, ROS REP 117), and range noise is Gaussian with ``noise_std``, clipped
to [range_min, range_max], as on the Drake sensor. The demonstration
recorder and the symbol grounding cast here; :func:`clip_misses` gives the
features symbols are learned on (misses at the range limit, in metres).
The intersection test is the usual 2-D cross-product form (O'Rourke,
*Computational Geometry in C*, 7.2), vectorised over poses x rays x segments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

CHUNK = 64
"""Poses cast at once (bounds the poses x rays x segments temporaries to a few MB)."""


@dataclass(frozen=True)
class ScanModel:
    """A Hokuyo-like 270-degree scanner (the Turtlebot's: 270 rays, 5.6 m, 1 cm noise, 30 Hz), ``offset_x`` m ahead
    of the pose it is cast from (the robot's base pose; the Movo's LIDAR sits on its front edge)."""

    fov_deg: float = 270.0
    rays: int = 270
    range_min: float = 0.06
    range_max: float = 5.6
    noise_std: float = 0.01
    rate_hz: float = 30.0
    miss_range: float = math.inf
    offset_x: float = 0.0

    def angles(self) -> np.ndarray:
        """Ray angles relative to the heading (rad), first to last, endpoints included."""
        half = math.radians(self.fov_deg) / 2
        return np.linspace(-half, half, self.rays)

    def true_ranges(self, segments: np.ndarray, poses: np.ndarray) -> np.ndarray:
        """Noise-free ranges (N, rays) from (N, 3) poses against (S, 4) segments [x0, y0, x1, y1]; misses inf."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        if self.offset_x:
            poses = poses + self.offset_x * np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2]), np.zeros(len(poses))])
        out = np.empty((len(poses), self.rays))
        for begin in range(0, len(poses), CHUNK):
            out[begin:begin + CHUNK] = _cast(segments, poses[begin:begin + CHUNK], self.angles(), self.range_max)
        return out

    def scan(self, segments: np.ndarray, poses: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """Measured ranges (N, rays): true ranges plus noise (when ``rng`` is given), misses ``miss_range``."""
        return self.measured(self.true_ranges(segments, poses), rng)

    def measured(self, true: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """What the sensor reports for ``true`` ranges: Gaussian noise (when ``rng`` is given) clipped to
        [range_min, range_max]; rays with no return (inf, or closer than ``range_min``) report ``miss_range``.
        The Drake LIDAR (:class:`groundplan.systems.lidar.PlanarLidar`) measures through this too."""
        noisy = true if rng is None else true + rng.normal(0.0, self.noise_std, true.shape)
        returned = np.isfinite(true) & (true >= self.range_min)
        return np.where(returned, np.clip(noisy, self.range_min, self.range_max), self.miss_range)


def _cast(segments: np.ndarray, poses: np.ndarray, angles: np.ndarray, range_max: float) -> np.ndarray:
    """Nearest hit distance per (pose, ray) within ``range_max``, inf for none."""
    seg = np.asarray(segments, dtype=float).reshape(-1, 4)
    heading = poses[:, 2:3] + angles[None, :]
    dx, dy = np.cos(heading)[..., None], np.sin(heading)[..., None]          # (N, R, 1)
    ex, ey = (seg[:, 2] - seg[:, 0])[None, None], (seg[:, 3] - seg[:, 1])[None, None]  # (1, 1, S)
    wx = (seg[:, 0][None, :] - poses[:, 0:1])[:, None, :]                    # (N, 1, S)
    wy = (seg[:, 1][None, :] - poses[:, 1:2])[:, None, :]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wx * ey - wy * ex) / denom
        u = (wx * dy - wy * dx) / denom
    hit = (np.abs(denom) > 1e-12) & (t > 0.0) & (u >= 0.0) & (u <= 1.0) & (t <= range_max)
    return np.where(hit, t, np.inf).min(axis=2, initial=np.inf)


def clip_misses(ranges: np.ndarray, range_max: float) -> np.ndarray:
    """Scan features: ranges in metres with every miss (inf, NaN or beyond the limit) at ``range_max``."""
    ranges = np.asarray(ranges, dtype=float)
    return np.where(np.isfinite(ranges), np.minimum(ranges, range_max), range_max)
