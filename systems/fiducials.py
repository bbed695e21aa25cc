"""An AprilTag-like fiducial detector seen through a fixed pinhole camera.

Tags are squares attached to bodies; each tag frame T has its origin at the
tag's centre and z along the tag's outward normal (the side printed with the
code).  The camera frame C follows Drake's RgbdSensor: z forward along the
optical axis, x right, y down in the image.

Geometric mode (the default) decides visibility from the scene instead of
rendering: a tag is detected iff all four corners project inside the image,
its normal faces the camera within `max_view_angle_deg`, and the segments
from the camera centre to its centre and to its four corners are not blocked
by any proximity shape other than those of the body the tag is on; the
reported pose is the true one plus seeded noise.

Image mode renders the camera's colour image with SceneGraph's VTK renderer
(what `RgbdSensor` does, here only at the sample times) and detects the tags
with the AprilTag library (Olson 2011; Wang & Olson 2016; `pupil-apriltags`,
family tag36h11).  The detector registers each tag as a textured tile (see
`apriltag_textures`) on its body with perception and illustration roles, so
occlusion, lighting and pixel size are those of the rendered scene, and the
pose is the library's estimate from the intrinsics and the tag size.  A
tag's `size` is the edge of the printed square including its white border.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pupil_apriltags
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    GeometryInstance,
    IllustrationProperties,
    MakeRenderEngineVtk,
    Mesh,
    PerceptionProperties,
    QueryObject,
    RenderCameraCore,
    RenderEngineVtkParams,
    RenderLabel,
    SceneGraph,
    SceneGraphInspector,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, LeafSystem, State
from pydrake.systems.sensors import CameraInfo

from groundplan.worlds.apriltag_textures import BORDER_CELLS, TOTAL_CELLS, tag_mesh_path
from groundplan.systems.scene_shapes import SceneShapes

_TAG_CORNERS_T = 0.5 * np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])


@dataclass(frozen=True)
class FiducialTag:
    """A square tag of edge `size` (m) on body `body_name` at pose X_BT.

    `model_instance` names the body's model instance when the body name
    alone is ambiguous in the plant.
    """

    tag_id: int
    body_name: str
    X_BT: RigidTransform
    size: float
    model_instance: str | None = None


@dataclass(frozen=True)
class CameraSpec:
    """A fixed pinhole camera at X_WC with intrinsics in pixels.

    Pixel (u, v) of a point p_CP is (fx x / z + cx, fy y / z + cy); the
    image spans [0, width] x [0, height].  In geometric mode noise is added
    to the reported world position (x, y) and yaw (about W's z) of each
    detected tag; image mode reports the AprilTag estimate as it is.
    """

    X_WC: RigidTransform
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    rate_hz: float = 30.0
    phase_s: float = 0.0
    position_noise_std: float = 0.002
    yaw_noise_std: float = 0.005
    max_view_angle_deg: float = 75.0

    @classmethod
    def from_vertical_fov(cls, X_WC: RigidTransform, width: int, height: int, fov_y_deg: float, **options):
        """A camera with square pixels, the principal point at the image centre."""
        focal = height / 2 / math.tan(math.radians(fov_y_deg) / 2)
        return cls(X_WC, width, height, focal, focal, width / 2, height / 2, **options)

    def project(self, p_CP: np.ndarray) -> np.ndarray:
        """Pixel coordinates (n, 2) of points p_CP (n, 3) in front of the camera."""
        z = p_CP[:, 2]
        return np.stack([self.fx * p_CP[:, 0] / z + self.cx, self.fy * p_CP[:, 1] / z + self.cy], axis=1)


@dataclass(frozen=True, eq=False)
class Detection:
    """One detected tag at sample `time`: noisy poses in the camera and world frames."""

    tag_id: int
    X_CT: RigidTransform
    X_WT: RigidTransform
    pixel_center: np.ndarray
    time: float

    def __deepcopy__(self, memo) -> "Detection":
        """A detection is a value, never changed once made: share it (the detector's state is copied per update)."""
        return self


class FiducialDetector(LeafSystem):
    """Periodically reports the tags visible to a fixed camera.

    Input ports:
        geometry_query: SceneGraph's QueryObject.
    Output ports:
        detections: tuple of `Detection`, in the order of `tags`, from the
            latest sample (taken at time phase_s + k / rate_hz).

    Geometric mode: the noise of sample k is drawn from
    numpy.random.default_rng([seed, k]), one (x, y, yaw) triple per tag
    whether or not it is seen, so a tag's noise does not depend on the
    visibility of the others.  Image mode is deterministic; `seed` is unused.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        scene_graph_or_inspector: SceneGraph | SceneGraphInspector,
        tags: Sequence[FiducialTag],
        camera: CameraSpec,
        seed: int = 0,
        mode: str = "geometric",
        renderer_name: str = "fiducial_vtk",
    ):
        """Build after `plant.Finalize()` and before the diagram.

        `mode` is "geometric" or "image".  Image mode needs the SceneGraph
        itself: it registers the tags' textured tiles with the plant's
        source, and adds a VTK renderer named `renderer_name` unless the
        scene graph already has one of that name.
        """
        super().__init__()
        if mode not in ("geometric", "image"):
            raise ValueError(f"FiducialDetector mode {mode!r} is not supported; use 'geometric' or 'image'")
        self._tags = tuple(tags)
        self._camera = camera
        self._seed = seed
        self._mode = mode
        self._X_CW = camera.X_WC.inverse()
        self._tag_frame_ids = [plant.GetBodyFrameIdOrThrow(_body(plant, tag).index()) for tag in self._tags]
        if mode == "geometric":
            self._cos_max_view_angle = math.cos(math.radians(camera.max_view_angle_deg))
            self._shapes = SceneShapes(scene_graph_or_inspector)
            # A tag is never occluded by the body it is printed on.
            self._occluder_masks = [self._shapes.excluding_frames([frame_id]) for frame_id in self._tag_frame_ids]
        else:
            if not isinstance(scene_graph_or_inspector, SceneGraph):
                raise TypeError("FiducialDetector mode 'image' needs the SceneGraph, not an inspector")
            self._image = _AprilTagCamera(plant, scene_graph_or_inspector, self._tags, self._tag_frame_ids, camera,
                                          renderer_name)
        self._query_port = self.DeclareAbstractInputPort("geometry_query", AbstractValue.Make(QueryObject()))
        self._detections_index = self.DeclareAbstractState(AbstractValue.Make(()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / camera.rate_hz, camera.phase_s, self._sample)
        self.DeclareStateOutputPort("detections", self._detections_index)

    @property
    def tags(self) -> tuple[FiducialTag, ...]:
        return self._tags

    @property
    def camera(self) -> CameraSpec:
        return self._camera

    def sample_index(self, time: float) -> int:
        """Index of the sample taken at `time` (phase_s + k / rate_hz): unique per sample."""
        return round(time * self._camera.rate_hz)

    def render_image(self, query_object: QueryObject) -> np.ndarray:
        """Image mode: the grayscale (height, width) uint8 image the tags are detected in."""
        if self._mode != "image":
            raise RuntimeError("FiducialDetector renders images only in mode 'image'")
        return self._image.render(query_object)

    def detect(self, query_object: QueryObject, time: float) -> tuple[Detection, ...]:
        """The detections of the sample taken at `time`."""
        if self._mode == "image":
            return self._image.detect(query_object, time)
        camera = self._camera
        rng = np.random.default_rng([self._seed, self.sample_index(time)])
        noise = rng.normal(size=(len(self._tags), 3)) * [
            camera.position_noise_std,
            camera.position_noise_std,
            camera.yaw_noise_std,
        ]
        candidates = []  # (tag index, X_WT, p_WK: the tag's centre and corners in W)
        for index, (tag, frame_id) in enumerate(zip(self._tags, self._tag_frame_ids)):
            X_WT = query_object.GetPoseInWorld(frame_id) @ tag.X_BT
            p_WK = np.vstack([X_WT.translation(), (X_WT @ (tag.size * _TAG_CORNERS_T).T).T])
            if self._in_view_and_facing(X_WT, p_WK):
                candidates.append((index, X_WT, p_WK))
        if not candidates:
            return ()
        unblocked = self._unblocked(query_object, candidates)
        detections = []
        for (index, X_WT, _), visible in zip(candidates, unblocked):
            if not visible:
                continue
            dx, dy, dyaw = noise[index]
            R_WT_noisy = RotationMatrix.MakeZRotation(dyaw) @ X_WT.rotation()
            X_WT_noisy = RigidTransform(R_WT_noisy, X_WT.translation() + [dx, dy, 0.0])
            X_CT = self._X_CW @ X_WT_noisy
            pixel_center = camera.project(X_CT.translation()[None, :])[0]
            detections.append(Detection(self._tags[index].tag_id, X_CT, X_WT_noisy, pixel_center, time))
        return tuple(detections)

    def _in_view_and_facing(self, X_WT: RigidTransform, p_WK: np.ndarray) -> bool:
        """All corners project inside the image and the tag faces the camera."""
        camera = self._camera
        p_CK = (self._X_CW @ p_WK.T).T
        if np.any(p_CK[:, 2] <= 0.0):
            return False
        pixels = camera.project(p_CK[1:])
        inside = (pixels[:, 0] >= 0) & (pixels[:, 0] <= camera.width)
        inside &= (pixels[:, 1] >= 0) & (pixels[:, 1] <= camera.height)
        if not inside.all():
            return False
        to_camera_W = camera.X_WC.translation() - X_WT.translation()
        normal_W = X_WT.rotation().matrix()[:, 2]
        return normal_W @ to_camera_W >= self._cos_max_view_angle * np.linalg.norm(to_camera_W)

    def _unblocked(self, query_object: QueryObject, candidates) -> list[bool]:
        """Per candidate tag: no shape but its own body's cuts a camera-to-point segment.

        One batched cast: five rays per tag, each tested against the shapes
        not on that tag's body.
        """
        p_WC = self._camera.X_WC.translation()
        segments_W = np.vstack([p_WK for _, _, p_WK in candidates]) - p_WC
        lengths = np.linalg.norm(segments_W, axis=1)
        occluders = np.stack([self._occluder_masks[index] for index, _, _ in candidates], axis=1)
        poses = self._shapes.poses_in_world(query_object)
        nearby = self._shapes.within_distance(poses, p_WC, lengths.max())
        shape_mask = np.repeat(occluders, 5, axis=1) & nearby[:, None]
        distances = self._shapes.cast_rays(poses, p_WC, segments_W / lengths[:, None], shape_mask=shape_mask)
        return list(np.all((distances >= lengths - 1e-6).reshape(-1, 5), axis=1))

    def _sample(self, context: Context, state: State) -> None:
        detections = self.detect(self._query_port.Eval(context), context.get_time())
        state.get_mutable_abstract_state(self._detections_index).set_value(detections)


def _body(plant: MultibodyPlant, tag: FiducialTag):
    if tag.model_instance is None:
        return plant.GetBodyByName(tag.body_name)
    return plant.GetBodyByName(tag.body_name, plant.GetModelInstanceByName(tag.model_instance))


# The printed face floats this far above the tag plane (along T's z) so that it
# never z-fights with a plate the body's model draws there.
_TILE_LIFT = 0.0005


class _AprilTagCamera:
    """Image mode of `FiducialDetector`: render the camera view, detect tag36h11 tags.

    AprilTag's tag frame A has x along image right, y along image down and z
    into the printed face (Wang & Olson 2016); the tile is textured so that A
    is T turned half a turn about x, lifted by _TILE_LIFT.
    """

    def __init__(self, plant: MultibodyPlant, scene_graph: SceneGraph, tags, frame_ids, camera: CameraSpec,
                 renderer_name: str):
        if not scene_graph.HasRenderer(renderer_name):
            scene_graph.AddRenderer(renderer_name, MakeRenderEngineVtk(RenderEngineVtkParams()))
        source_id = plant.get_source_id()
        X_TG = RigidTransform([0.0, 0.0, _TILE_LIFT])
        perception = PerceptionProperties()
        perception.AddProperty("label", "id", RenderLabel.kDontCare)
        for tag, frame_id in zip(tags, frame_ids):
            shape = Mesh(str(tag_mesh_path(tag.tag_id)), tag.size)
            geometry_id = scene_graph.RegisterGeometry(
                source_id, frame_id, GeometryInstance(tag.X_BT @ X_TG, shape, f"fiducial_tag_{tag.tag_id}"))
            scene_graph.AssignRole(source_id, geometry_id, perception)
            scene_graph.AssignRole(source_id, geometry_id, IllustrationProperties())
        info = CameraInfo(camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy)
        self._render_camera = ColorRenderCamera(
            RenderCameraCore(renderer_name, info, ClippingRange(0.05, 100.0), RigidTransform()), False)
        self._world_id = scene_graph.model_inspector().world_frame_id()
        self._tags = {tag.tag_id: tag for tag in tags}
        self._order = {tag.tag_id: index for index, tag in enumerate(tags)}
        self._X_AT = (X_TG @ RigidTransform(RotationMatrix.MakeXRotation(math.pi))).inverse()
        self._camera = camera
        self._detector = pupil_apriltags.Detector(families="tag36h11", nthreads=1, quad_decimate=1.0)

    def render(self, query_object: QueryObject) -> np.ndarray:
        """The camera's image, grayscale (height, width) uint8."""
        rgb = query_object.RenderColorImage(self._render_camera, self._world_id, self._camera.X_WC).data[..., :3]
        gray = rgb.astype(np.uint16) @ np.array([77, 150, 29], dtype=np.uint16) >> 8  # ITU-R BT.601 luma
        return gray.astype(np.uint8)

    def detect(self, query_object: QueryObject, time: float) -> tuple[Detection, ...]:
        """Detections of the tags of `tags` in the image rendered now, in the order of `tags`.

        The estimate is made for a unit tag and scaled to each tag's black
        square (`BORDER_CELLS` of its `TOTAL_CELLS`): the pose's translation
        is linear in the tag size, its rotation independent of it.  A tag a
        few pixels per cell wide seen nearly face-on is subject to AprilTag's
        planar pose ambiguity: its tilt, and with it its depth, can be off.
        """
        camera = self._camera
        found = self._detector.detect(self.render(query_object), estimate_tag_pose=True,
                                      camera_params=(camera.fx, camera.fy, camera.cx, camera.cy), tag_size=1.0)
        detections = []
        for result in found:
            tag = self._tags.get(result.tag_id)
            if tag is None:
                continue
            p_CA = result.pose_t.ravel() * tag.size * BORDER_CELLS / TOTAL_CELLS
            X_CT = RigidTransform(RotationMatrix.ProjectToRotationMatrix(result.pose_R), p_CA) @ self._X_AT
            detections.append(Detection(tag.tag_id, X_CT, camera.X_WC @ X_CT, np.asarray(result.center), time))
        return tuple(sorted(detections, key=lambda detection: self._order[detection.tag_id]))
