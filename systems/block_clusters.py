"""Blocks on a table from a depth image: RANSAC table plane, DBSCAN clusters, top faces (open3d, numpy).

How the lead (and :mod:`groundplan.systems.wrist_perception`) uses it::

    intrinsics = Intrinsics.from_fov(width, height, fov_y_deg)
    points_W, pixels = depth_to_cloud(depth, intrinsics, X_WC)     # X_WC: 4 x 4 pose of the camera in W
    scene = find_blocks(points_W, pixels, block_size, table_z, seed)
    scene.table_plane, scene.blocks                               # BlockCluster: p_W, yaw, top_z, pixels
    colour = nearest_colour(rgb_image, block.pixels, colours)

The pipeline follows the usual table-top segmentation (Rusu 2009; open3d's
tutorials): the depth image is back-projected to a point cloud in W (camera
frame C as in Drake: z forward, x right, y down); the dominant plane is
found by RANSAC (Fischler & Bolles 1981) on a thinned cloud and refined by
least squares on its inliers, three times over, which makes it independent
of RANSAC's random draws (open3d's RANSAC runs threaded and differs from run
to run even seeded); points between half a block and 1.75 blocks above that
plane are the blocks' upper halves (the bin's floor and the tag tiles are
below that band, a gripper above it); DBSCAN (Ester et al. 1996) groups
them. A cluster's top face is its points within ``TOP_BAND`` below its 90th
height percentile (the top face is most of a block's upper half seen from
above); the block's centre is the top face's centroid half a block below the
face's median height, its yaw (modulo 90 degrees, in (-45, 45]) the angle of
the top face's minimal-area rectangle (rotating calipers on the convex hull,
Freeman & Shapira 1975). A cluster whose top face is two to four blocks
large (blocks touching) is split by k-means; one cut by the image's border
is left out. Nothing here imports ``pydrake``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.spatial import ConvexHull, QhullError, cKDTree

TOP_BAND = 0.004
"""Points within this height (m) below a cluster's 90th height percentile form its top face."""
PLANE_THRESHOLD = 0.003
PLANE_MAX_TILT_DEG = 10.0
PLANE_MAX_OFFSET = 0.03
"""The plane found must be level within 10 degrees and within 3 cm of the expected table height."""
CLUSTER_EPS = 0.006
CLOUD_STRIDE = 2
"""The cloud takes every second pixel of every second row: a 4 cm top face 0.36 m away is about 24 x 24 points."""
MIN_COLOUR_PIXELS = 40
MAX_CHROMA_DISTANCE = 0.12
"""A block's colour is read from at least 40 pixels with a hue within this chromaticity distance of a colour's."""
FOOTPRINT_MARGIN = 0.003
_RANSAC_STRIDE = 4
_REFINEMENTS = 3


@dataclass(frozen=True)
class Intrinsics:
    """A pinhole camera: pixel (u, v) = (fx x / z + cx, fy y / z + cy) of p_C = (x, y, z); pixel centres at integers."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, fov_y_deg: float) -> "Intrinsics":
        """Square pixels, principal point at the image centre (Drake's ``CameraInfo(width, height, fov_y)``)."""
        focal = height / 2 / math.tan(math.radians(fov_y_deg) / 2)
        return cls(width, height, focal, focal, width / 2 - 0.5, height / 2 - 0.5)

    def rays_C(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Directions (n, 3) in C, scaled to z = 1, through pixel coordinates (u, v)."""
        return np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy, np.ones_like(u, dtype=float)], axis=1)


@dataclass(frozen=True, eq=False)
class BlockCluster:
    """A block seen in depth: centre p_W (3,), yaw (rad, in (-pi/4, pi/4]), its top face's height and size.

    ``top_z`` is the median height in W of the top face's points (a tag
    tile's, on a tagged block); ``p_W`` is their centroid, half a block down.

    ``pixels`` (n, 2) are the (row, column) image pixels of the cloud's
    points inside its footprint (its top and sides), for reading its colour; ``top_extent`` the sides (m) of its top face's
    minimal-area rectangle.
    """

    p_W: np.ndarray
    yaw: float
    top_z: float
    top_extent: tuple[float, float]
    pixels: np.ndarray


@dataclass(frozen=True, eq=False)
class TableScene:
    """The table plane (unit normal n up, offset d: n . p + d = 0 on it; None if not found) and the blocks on it."""

    table_plane: np.ndarray | None
    blocks: tuple[BlockCluster, ...]


def wrap_quarter_turn(yaw: float) -> float:
    """``yaw`` modulo 90 degrees, in (-45, 45] degrees (a cube's yaw), in radians."""
    quarter = math.pi / 2
    wrapped = yaw - quarter * math.floor(yaw / quarter + 0.5)
    return quarter / 2 if wrapped <= -quarter / 2 + 1e-12 else wrapped


def depth_to_cloud(depth: np.ndarray, intrinsics: Intrinsics, X_WC: np.ndarray,
                   stride: int = CLOUD_STRIDE) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 3) in W of every ``stride``-th valid pixel of ``depth`` (h, w) (z in C, m), and their pixels.

    ``pixels`` are (row, column) in the full image. Drake's depth images
    hold 0 (too close) and inf (too far) where there is no return.
    """
    depth = np.asarray(depth, dtype=float).reshape(intrinsics.height, intrinsics.width)[::stride, ::stride]
    rows, cols = np.nonzero(np.isfinite(depth) & (depth > 0))
    z = depth[rows, cols]
    rows, cols = rows * stride, cols * stride
    p_C = intrinsics.rays_C(cols.astype(float), rows.astype(float)) * z[:, None]
    points_W = p_C @ X_WC[:3, :3].T + X_WC[:3, 3]
    return points_W, np.stack([rows, cols], axis=1)


def fit_table_plane(points_W: np.ndarray, table_z: float, seed: int) -> np.ndarray | None:
    """The level plane near ``table_z`` (normal up) by RANSAC, refined by least squares on its inliers, or None."""
    if len(points_W) < 3 * _RANSAC_STRIDE:
        return None
    sample = points_W[::_RANSAC_STRIDE]
    o3d.utility.random.seed(seed)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(sample))
    model, _ = cloud.segment_plane(PLANE_THRESHOLD, 3, 200)
    normal, offset = np.asarray(model[:3]), float(model[3])
    scale = np.linalg.norm(normal)
    normal, offset = normal / scale, offset / scale
    if normal[2] < 0:
        normal, offset = -normal, -offset
    for _ in range(_REFINEMENTS):
        inliers = sample[np.abs(sample @ normal + offset) <= PLANE_THRESHOLD]
        centroid = inliers.mean(axis=0)
        normal = np.linalg.svd(inliers - centroid, full_matrices=False)[2][2]
        normal = normal if normal[2] > 0 else -normal
        offset = -float(normal @ centroid)
    if normal[2] < math.cos(math.radians(PLANE_MAX_TILT_DEG)) or abs(-offset / normal[2] - table_z) > PLANE_MAX_OFFSET:
        return None
    return np.append(normal, offset)


def min_area_rectangle(xy: np.ndarray) -> tuple[float, tuple[float, float], np.ndarray]:
    """(angle of one side in (-pi/4, pi/4], (its two sides), centre (2,)) of the minimal-area rectangle of ``xy``.

    The minimal rectangle has a side along an edge of the convex hull: every
    edge's direction (modulo 90 degrees) is tried at once.
    """
    try:
        hull = xy[ConvexHull(xy).vertices]
    except QhullError:
        return 0.0, (0.0, 0.0), xy.mean(axis=0)
    edges = np.roll(hull, -1, axis=0) - hull
    angles = np.unique(np.mod(np.arctan2(edges[:, 1], edges[:, 0]), math.pi / 2))
    c, s = np.cos(angles), np.sin(angles)
    along = hull[:, :1] * c + hull[:, 1:] * s  # (vertices, angles): coordinates along each candidate side
    across = -hull[:, :1] * s + hull[:, 1:] * c
    lengths, widths = np.ptp(along, axis=0), np.ptp(across, axis=0)
    best = int(np.argmin(lengths * widths))
    mid_along = (along[:, best].max() + along[:, best].min()) / 2
    mid_across = (across[:, best].max() + across[:, best].min()) / 2
    centre = np.array([c[best] * mid_along - s[best] * mid_across, s[best] * mid_along + c[best] * mid_across])
    return wrap_quarter_turn(float(angles[best])), (float(lengths[best]), float(widths[best])), centre


def _kmeans(xy: np.ndarray, k: int, iterations: int = 20) -> np.ndarray:
    """Labels of a deterministic k-means of ``xy`` (farthest-point initialisation from the first point)."""
    centres = [xy[0]]
    for _ in range(1, k):
        distance = np.min([np.sum((xy - c) ** 2, axis=1) for c in centres], axis=0)
        centres.append(xy[int(np.argmax(distance))])
    centres = np.array(centres)
    labels = np.zeros(len(xy), dtype=int)
    for _ in range(iterations):
        labels = np.argmin(((xy[:, None, :] - centres[None]) ** 2).sum(axis=2), axis=1)
        centres = np.array([xy[labels == j].mean(axis=0) if np.any(labels == j) else centres[j] for j in range(k)])
    return labels


def _top_face(heights: np.ndarray) -> np.ndarray:
    """The points within ``TOP_BAND`` below the cluster's 90th height percentile (robust to depth noise)."""
    return heights >= np.percentile(heights, 90) - TOP_BAND


def _single_block(points: np.ndarray, pixels: np.ndarray, heights: np.ndarray, block_size: float,
                  top: np.ndarray | None = None, rectangle=None) -> list[BlockCluster]:
    """The block of one cluster's points, or none if its top face is not a block's at a block's height.

    ``top`` and ``rectangle`` (its minimal-area rectangle) when already known.
    """
    top = _top_face(heights) if top is None else top
    if top.sum() < 10 or not 0.75 * block_size <= float(np.median(heights[top])) <= 1.5 * block_size:
        return []
    yaw, sides, _ = min_area_rectangle(points[top, :2]) if rectangle is None else rectangle
    if not all(0.7 * block_size <= side <= 1.3 * block_size for side in sides):
        return []
    centre_xy = points[top, :2].mean(axis=0)
    top_z = float(np.median(points[top, 2]))
    return [BlockCluster(np.array([*centre_xy, top_z - block_size / 2]), yaw, top_z, sides, pixels)]


def _blocks_of_cluster(points: np.ndarray, pixels: np.ndarray, heights: np.ndarray,
                       block_size: float) -> list[BlockCluster]:
    """The blocks of one cluster: one, or (blocks touching: a top face 2 to 4 blocks large) k-means parts."""
    top = _top_face(heights)
    if top.sum() < 10:
        return []
    rectangle = min_area_rectangle(points[top, :2])
    sides = rectangle[1]
    count = round(sides[0] * sides[1] / block_size**2)
    if 2 <= count <= 4 and max(sides) > 1.4 * block_size:
        labels = _kmeans(points[top, :2], count)
        owner = labels[cKDTree(points[top, :2]).query(points[:, :2])[1]]
        return [block for j in range(count) for block in _single_block(
            points[owner == j], pixels[owner == j], heights[owner == j], block_size)]
    return _single_block(points, pixels, heights, block_size, top, rectangle)


def _touches_border(pixels: np.ndarray, image_size: tuple[int, int]) -> bool:
    width, height = image_size
    margin = CLOUD_STRIDE
    return bool(np.any(pixels.min(axis=0) < margin) or pixels[:, 0].max() >= height - margin
                or pixels[:, 1].max() >= width - margin)


def find_blocks(points_W: np.ndarray, pixels: np.ndarray, block_size: float, table_z: float,
                seed: int = 0, image_size: tuple[int, int] | None = None) -> TableScene:
    """The table plane and the blocks resting on it (or in a shallow bin on it) in the cloud ``points_W``.

    With the image's (width, height), a cluster that touches the image's
    border is left out: part of it is out of view, so its centre would be off.
    """
    plane = fit_table_plane(points_W, table_z, seed)
    if plane is None:
        return TableScene(None, ())
    heights_W = points_W @ plane[:3] + plane[3]
    band = (heights_W >= 0.5 * block_size) & (heights_W <= 1.75 * block_size)
    points, band_pixels, heights = points_W[band], pixels[band], heights_W[band]
    if len(points) < 10:
        return TableScene(plane, ())
    # DBSCAN on a checkerboard of the cloud's grid (half the points); the others join their nearest's cluster.
    coarse = np.flatnonzero((band_pixels[:, 0] // CLOUD_STRIDE + band_pixels[:, 1] // CLOUD_STRIDE) % 2 == 0)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points[coarse]))
    coarse_labels = np.asarray(cloud.cluster_dbscan(CLUSTER_EPS, 5, print_progress=False))
    labels = coarse_labels[cKDTree(points[coarse]).query(points)[1]]
    blocks = []
    for label in range(int(labels.max(initial=-1)) + 1):
        member = labels == label
        if image_size is not None and _touches_border(band_pixels[member], image_size):
            continue
        blocks += _blocks_of_cluster(points[member], band_pixels[member], heights[member], block_size)
    above = (heights_W >= FOOTPRINT_MARGIN) & (heights_W <= 1.75 * block_size)
    blocks = [_with_footprint_pixels(block, points_W[above], pixels[above]) for block in blocks]
    blocks.sort(key=lambda block: (round(block.p_W[0], 4), round(block.p_W[1], 4)))
    return TableScene(plane, tuple(blocks))


def nearest_colour(rgb_image: np.ndarray, pixels: np.ndarray, colours: dict[str, np.ndarray],
                   stride: int = CLOUD_STRIDE) -> str | None:
    """The colour of ``colours`` nearest in chromaticity (r, g, b over their sum) to a block's saturated pixels.

    ``pixels`` are the block's cloud points' (row, column); each stands for
    the ``stride`` x ``stride`` pixels it was sampled from. Greys (the tag's
    black and white, a plate over it) carry no hue and are left out; shading
    scales r, g and b alike and leaves the chromaticity as it is. None when
    fewer than ``MIN_COLOUR_PIXELS`` pixels carry a hue (a covered top seen
    from straight above) or the hue is far from every colour's
    (``MAX_CHROMA_DISTANCE``): the block's colour is then unknown.
    """
    height, width = rgb_image.shape[:2]
    offsets = np.array([(dr, dc) for dr in range(stride) for dc in range(stride)])
    every = (pixels[:, None, :] + offsets[None]).reshape(-1, 2)
    every = every[(every[:, 0] < height) & (every[:, 1] < width)]
    values = rgb_image[every[:, 0], every[:, 1], :3].astype(float)
    brightest = values.max(axis=1)
    saturated = values[(brightest - values.min(axis=1) >= 0.25 * brightest) & (brightest >= 20)]
    if len(saturated) < MIN_COLOUR_PIXELS:
        return None
    chroma = np.median(saturated / saturated.sum(axis=1, keepdims=True), axis=0)
    names = list(colours)
    references = np.array([np.asarray(colours[n], float) / max(float(np.sum(colours[n])), 1e-9) for n in names])
    distances = np.linalg.norm(references - chroma, axis=1)
    best = int(np.argmin(distances))
    return names[best] if distances[best] <= MAX_CHROMA_DISTANCE else None


def _with_footprint_pixels(block: BlockCluster, points_W: np.ndarray, pixels: np.ndarray) -> BlockCluster:
    """``block`` with the pixels of the points (above the table) inside its footprint: its sides' too.

    A cluster holds a block's upper half; its colour is read from all the
    camera sees of it.
    """
    c, s = math.cos(block.yaw), math.sin(block.yaw)
    d = points_W[:, :2] - block.p_W[:2]
    half = np.asarray(block.top_extent) / 2 + FOOTPRINT_MARGIN
    inside = (np.abs(d @ [c, s]) <= half[0]) & (np.abs(d @ [-s, c]) <= half[1])
    return dataclasses.replace(block, pixels=pixels[inside])
