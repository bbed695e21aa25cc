"""What one wrist-camera scan observes, and the geometry of a tag seen by a pinhole camera (dissertation 5.3.2).

:class:`BlockObservation` is the value the wrist camera's ``detections`` port
reports (:mod:`.wrist_perception`); :class:`TagSighting` and
:class:`ScanResult` are a scan's intermediate and whole results. The
functions lay a tag's image corners on the table plane and recover a
square's yaw and pose from its pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform

from .block_clusters import Intrinsics, TableScene, wrap_quarter_turn


@dataclass(frozen=True, eq=False)
class BlockObservation:
    """One block seen in one scan: its centre p_W (3,), yaw about z (rad, in (-pi/4, pi/4]), colour, tag id.

    ``source``: "tag" (a tag alone), "depth" (a cluster without a tag;
    colour from its pixels), "fused" (a tag on a cluster). ``colour`` is
    None when a block without a readable tag shows no readable colour either
    (its top covered, seen from straight above): a task that spares a colour
    must not move it on this scan's word. ``scan`` is the scan's number (1
    for the first), ``time`` the instant it was taken.
    """

    tag_id: int | None
    colour: str | None
    p_W: np.ndarray
    yaw: float
    source: str
    scan: int
    time: float

    def __deepcopy__(self, memo) -> "BlockObservation":
        """A value, never changed once made: share it when the Context is copied."""
        return self


@dataclass(frozen=True, eq=False)
class TagSighting:
    """A decoded tag: its id, its corners in the image (4, 2) and the block the tag's own pose estimate gives."""

    tag_id: int
    corners_px: np.ndarray
    p_W: np.ndarray
    yaw: float


@dataclass(eq=False)
class ScanResult:
    """Everything one scan produced; ``observations`` is what the ``detections`` port reports."""

    observations: tuple[BlockObservation, ...]
    tags: tuple[TagSighting, ...] = ()
    scene: TableScene | None = None
    X_WC: RigidTransform | None = None
    rgb: np.ndarray | None = None
    depth: np.ndarray | None = None
    timing_ms: dict[str, float] = field(default_factory=dict)


def yaw_of_x_axis(R_WA: np.ndarray) -> float:
    return wrap_quarter_turn(math.atan2(R_WA[1, 0], R_WA[0, 0]))


def tag_corners_on_plane(corners_px: np.ndarray, intrinsics: Intrinsics, X_WC: RigidTransform,
                         height: float) -> np.ndarray:
    """The tag's corners (4, 3) in W: their pixels' rays from the camera cut with the level plane z = ``height``."""
    d_W = intrinsics.rays_C(corners_px[:, 0], corners_px[:, 1]) @ X_WC.rotation().matrix().T
    p_WC = X_WC.translation()
    return p_WC + d_W * ((height - p_WC[2]) / d_W[:, 2])[:, None]


def square_yaw(corners_W: np.ndarray) -> float:
    """Yaw (modulo 90 degrees) of a square from its corners in order: the mean of its four edges' angles."""
    edges = np.roll(corners_W, -1, axis=0)[:, :2] - corners_W[:, :2]
    angles = np.arctan2(edges[:, 1], edges[:, 0])
    return wrap_quarter_turn(math.atan2(np.sin(4 * angles).sum(), np.cos(4 * angles).sum()) / 4)


def square_pose(corners_px: np.ndarray, intrinsics: Intrinsics, edge: float) -> tuple[np.ndarray, np.ndarray]:
    """(R_CA, p_CA) of a square of ``edge`` (m) from its corners' pixels in cyclic order: the homography pose.

    The plane-to-image homography of the four corners (DLT), decomposed with
    the intrinsics (Zhang 2000), its rotation projected onto SO(3); A's
    origin is the square's centre, its x along an edge, its z the outward
    normal (towards the camera). AprilTag's own refinement is not used: its
    C code prints to stdout when it meets two minima.
    """
    h = edge / 2
    square = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    rows = []
    for (x, y), (u, v) in zip(square, corners_px):
        rows.append([x, y, 1, 0, 0, 0, -u * x, -u * y, -u])
        rows.append([0, 0, 0, x, y, 1, -v * x, -v * y, -v])
    H = np.linalg.svd(np.array(rows))[2][-1].reshape(3, 3)
    k = intrinsics
    K_inv = np.array([[1 / k.fx, 0, -k.cx / k.fx], [0, 1 / k.fy, -k.cy / k.fy], [0, 0, 1]])
    M = K_inv @ H
    M /= (np.linalg.norm(M[:, 0]) + np.linalg.norm(M[:, 1])) / 2
    if M[2, 2] < 0:
        M = -M
    r1, r2, p_CA = M[:, 0], M[:, 1], M[:, 2]
    r3 = np.cross(r1, r2)
    if r3 @ p_CA > 0:  # mirrored corner order: keep A right-handed with z facing the camera
        r2, r3 = -r2, -r3
    U, _, Vt = np.linalg.svd(np.stack([r1, r2, r3], axis=1))
    return U @ Vt, p_CA
