"""The wrist camera's block perception: tags and depth, rendered only when a scan is asked for (dissertation 5.3.2).

How the lead uses it (after ``plant.Finalize()``, before ``builder.Build()``)::

    perception = builder.AddSystem(WristPerception(
        plant, scene_graph, "left_hand_camera", X_BC, world,      # camera body (+ model_instance=...), mount
        mode="image", seed=seed, blocks=blocks))                 # blocks: needed by mode "geometric" only
    builder.Connect(scene_graph.get_query_output_port(), perception.GetInputPort("geometry_query"))
    builder.Connect(scan_counter, perception.GetInputPort("scan_request"))   # 1-vector; or FixValue
    perception.GetOutputPort("detections")   # tuple[BlockObservation, ...] of the last scan
    perception.GetOutputPort("scan_count")   # 1-vector: scans completed
    perception.GetOutputPort("scan_camera")  # RigidTransform X_WC of the last scan (None before the first)

A scan skill raises ``scan_request`` (any change of its value asks for one
scan) and waits until ``scan_count`` grows; the scan is taken at the next
periodic tick (``rate_hz``, phase ``phase_s``), the camera at its pose at
that instant: the camera body's frame pose from the query object composed
with the mount X_BC (frame C as Drake's cameras: z forward, x right, y
down), so it works on a moving wrist. No tick renders without a request.
In mode ``"image"`` the images rendered at that tick are read on a thread
of the camera's own and the scan is published :data:`READ_TICKS` ticks
later (the same detections, a fixed sim-time latency, so runs stay
deterministic): a paced control loop does not wait for tag detection and
depth clustering.

Mode ``"image"`` (the default) renders the colour and depth images with
SceneGraph's VTK renderer (``renderer_name``, added unless the scene graph
has one of that name), adds seeded white noise (Drake renders exact images:
``depth_noise_std`` m along each ray of the cloud, ``pixel_noise_std`` grey
levels on the grey image the tags are read in, from
``numpy.random.default_rng([seed, scan])``), detects tag36h11 tags with
``pupil-apriltags`` (Olson 2011; Wang & Olson 2016) and finds the blocks in
the depth cloud (:mod:`groundplan.systems.block_clusters`). A tag alone
gives a block by the pose of its corners' homography (:func:`square_pose`;
source ``"tag"``); a tag on a depth cluster is fused: its four corners' rays
are cut with the plane of the block's top face measured in depth, which
fixes the tag's scale and removes the planar pose ambiguity of a small tag
seen face-on (source ``"fused"``); a cluster with no tag is still a block,
its colour read from its pixels, top and sides (source ``"depth"``,
``tag_id`` None; ``colour`` None if unreadable). Mode ``"geometric"``
reports every block of ``blocks`` whose centre is in view and at a resting
height on the table (or in the bin: not held in the gripper), at its true
pose plus noise from the same generator (no occlusion, no rendering; for
speed).
Images stay out of the Context: only the detection tuple and two counters
are state; :attr:`last_scan` keeps the last scan's images, camera pose and
timings for debugging and tests.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import Future, ThreadPoolExecutor
from collections.abc import Sequence

import numpy as np
import pupil_apriltags
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    LightParameter,
    MakeRenderEngineVtk,
    QueryObject,
    RenderCameraCore,
    RenderEngineVtkParams,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import Context, LeafSystem, State
from pydrake.systems.sensors import CameraInfo

from ..worlds.apriltag_textures import BORDER_CELLS, TOTAL_CELLS
from ..worlds.table import TabletopWorld
from ..worlds.table_scene import TILE_LIFT, TaggedBlock
from .block_clusters import Intrinsics, TableScene, depth_to_cloud, find_blocks, nearest_colour, wrap_quarter_turn
from .scan_observations import (BlockObservation, ScanResult, TagSighting, square_pose, square_yaw,
                                tag_corners_on_plane, yaw_of_x_axis)

SCAN_RATE_HZ = 30.0
SCAN_PHASE_S = 0.01
DEPTH_NOISE_STD = 0.001
"""m: the depth noise of a short-range RGB-D camera at 0.4 m (about 0.25% of the range), white, seeded per scan."""
PIXEL_NOISE_STD = 2.0
"""Grey levels of white noise on the grey image the tags are detected in, seeded per scan."""
READ_TICKS = 2
"""A scan's detections are published this many camera ticks after its render (67 ms at 30 Hz): reading the
images (tags, depth: 25-50 ms on a shared core) runs beside the simulation instead of inside one tick."""
FUSE_DISTANCE = 0.02
"""m (half a block): a tag is fused with the cluster its corners, cut with the cluster's top plane, centre on."""


def room_lights() -> list[LightParameter]:
    """A dim headlight and three lights from 45 degrees up around the table (W): every face a camera sees is lit.

    Drake's default is the headlight alone, which leaves the sides of a block
    seen from above black, and its colour unreadable when its top is covered.
    """
    lights = [LightParameter(frame="camera", intensity=0.4)]
    for azimuth in (0.0, 2 * math.pi / 3, 4 * math.pi / 3):
        direction = np.array([math.cos(azimuth), math.sin(azimuth), -1.0]) / math.sqrt(2)
        lights.append(LightParameter(frame="world", direction=direction, intensity=0.35))
    return lights


class WristPerception(LeafSystem):
    """Blocks seen by a camera mounted on a body, one scan per change of ``scan_request``.

    Input ports: ``geometry_query`` (SceneGraph's QueryObject), ``scan_request`` (1-vector).
    Output ports: ``detections`` (tuple of :class:`BlockObservation`), ``scan_count`` (1-vector),
    ``scan_camera`` (X_WC of the last scan, None before the first).
    """

    def __init__(self, plant: MultibodyPlant, scene_graph: SceneGraph, camera_body: str, X_BC: RigidTransform,
                 world: TabletopWorld, model_instance: ModelInstanceIndex | str | None = None, mode: str = "image",
                 seed: int = 0, blocks: Sequence[TaggedBlock] = (), rate_hz: float = SCAN_RATE_HZ,
                 phase_s: float = SCAN_PHASE_S, renderer_name: str = "wrist_vtk",
                 position_noise_std: float = 0.001, yaw_noise_std: float = math.radians(0.5),
                 depth_noise_std: float = DEPTH_NOISE_STD, pixel_noise_std: float = PIXEL_NOISE_STD):
        super().__init__()
        if mode not in ("image", "geometric"):
            raise ValueError(f"WristPerception mode {mode!r} is not supported; use 'image' or 'geometric'")
        if mode == "geometric" and not blocks:
            raise ValueError("WristPerception mode 'geometric' needs the blocks it reports")
        if isinstance(model_instance, str):
            model_instance = plant.GetModelInstanceByName(model_instance)
        body = (plant.GetBodyByName(camera_body) if model_instance is None
                else plant.GetBodyByName(camera_body, model_instance))
        self._frame_id = plant.GetBodyFrameIdOrThrow(body.index())
        self._X_BC = X_BC
        self._world = world
        self._mode = mode
        self._seed = seed
        self._noise = (position_noise_std, yaw_noise_std)
        self._image_noise = (depth_noise_std, pixel_noise_std)
        self._blocks = tuple((block, plant.GetBodyFrameIdOrThrow(block.body)) for block in blocks)
        cam = world.camera
        info = CameraInfo(cam.width, cam.height, math.radians(cam.fov_y_deg))
        self.intrinsics = Intrinsics.from_fov(cam.width, cam.height, cam.fov_y_deg)
        if mode == "image":
            if not scene_graph.HasRenderer(renderer_name):
                scene_graph.AddRenderer(renderer_name, MakeRenderEngineVtk(RenderEngineVtkParams(lights=room_lights())))
            core = RenderCameraCore(renderer_name, info, ClippingRange(0.5 * cam.depth_min, cam.depth_max + 1.0),
                                    RigidTransform())
            self._color_camera = ColorRenderCamera(core, False)
            self._depth_camera = DepthRenderCamera(core, DepthRange(cam.depth_min, cam.depth_max))
            self._detector = pupil_apriltags.Detector(families="tag36h11", nthreads=1, quad_decimate=1.0,
                                                      quad_sigma=0.8)
        self.last_scan: ScanResult | None = None
        self.render_count = 0
        self._query_port = self.DeclareAbstractInputPort("geometry_query", AbstractValue.Make(QueryObject()))
        self._request_port = self.DeclareVectorInputPort("scan_request", 1)
        self._detections = self.DeclareAbstractState(AbstractValue.Make(()))
        self._request_seen = self.DeclareDiscreteState(1)
        self._count = self.DeclareDiscreteState(1)
        self._in_flight = self.DeclareDiscreteState(2)
        """The number of the scan whose images are being read (0: none) and when it is due; the reading is in ``_jobs`` (the last
        scan's only: a Context holds one scan in flight at most)."""
        self._jobs: dict[int, tuple[Future, RigidTransform]] = {}
        self._reader: ThreadPoolExecutor | None = None
        self._period = 1.0 / rate_hz
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / rate_hz, phase_s, self._tick)
        self._scan_camera = self.DeclareAbstractState(AbstractValue.Make(None))
        self.DeclareStateOutputPort("detections", self._detections)
        self.DeclareStateOutputPort("scan_count", self._count)
        self.DeclareStateOutputPort("scan_camera", self._scan_camera)

    def camera_pose(self, query_object: QueryObject) -> RigidTransform:
        """X_WC: the camera's pose in W now."""
        return query_object.GetPoseInWorld(self._frame_id) @ self._X_BC

    def scan(self, query_object: QueryObject, scan: int, time_s: float) -> ScanResult:
        """One scan from the camera's current pose (renders in mode "image"); also kept as :attr:`last_scan`."""
        result = self._scan_image(query_object, scan, time_s) if self._mode == "image" else \
            self._scan_geometric(query_object, scan, time_s)
        self.last_scan = result
        return result

    def _tick(self, context: Context, state: State) -> None:
        """A new request renders now; in mode "image" the images are read (tags, depth) on a thread of their
        own and published :data:`READ_TICKS` ticks later (a camera pipeline's latency): the control ticks in
        between do not wait for it."""
        in_flight, due = context.get_discrete_state(self._in_flight).value()
        if in_flight and context.get_time() < due:
            return
        if in_flight:
            job, X_WC = self._jobs[int(in_flight)]
            self._publish(state, int(in_flight), job.result(), X_WC)
            return
        request = self._request_port.Eval(context)[0] if self._request_port.HasValue(context) else 0.0
        if request == context.get_discrete_state(self._request_seen).GetAtIndex(0):
            return
        count = int(context.get_discrete_state(self._count).GetAtIndex(0)) + 1
        state.get_mutable_discrete_state(self._request_seen).SetAtIndex(0, request)
        query_object, now = self._query_port.Eval(context), context.get_time()
        if self._mode != "image":
            self._publish(state, count, self.scan(query_object, count, now), None)
            return
        X_WC, rgb, depth, render_ms = self._render_scan(query_object)
        if self._reader is None:
            self._reader = ThreadPoolExecutor(max_workers=1, thread_name_prefix="wrist_camera")
        self._jobs = {count: (self._reader.submit(self._read_images, X_WC, rgb, depth, render_ms, count, now), X_WC)}
        state.get_mutable_discrete_state(self._in_flight).set_value([count, now + (READ_TICKS - 0.5) * self._period])

    def _publish(self, state: State, count: int, result: ScanResult, X_WC: RigidTransform | None) -> None:
        self.last_scan = result
        state.get_mutable_abstract_state(self._detections).set_value(result.observations)
        state.get_mutable_abstract_state(self._scan_camera).set_value(result.X_WC if X_WC is None else X_WC)
        state.get_mutable_discrete_state(self._count).SetAtIndex(0, count)
        state.get_mutable_discrete_state(self._in_flight).set_value([0.0, 0.0])

    def render(self, query_object: QueryObject) -> tuple[np.ndarray, np.ndarray]:
        """The colour (h, w, 3) uint8 and depth (h, w) float32 images from the camera's current pose."""
        self.render_count += 1
        rgb = query_object.RenderColorImage(self._color_camera, self._frame_id, self._X_BC).data[..., :3]
        depth = query_object.RenderDepthImage(self._depth_camera, self._frame_id, self._X_BC).data[..., 0]
        return rgb, depth

    def _scan_image(self, query_object: QueryObject, scan: int, time_s: float) -> ScanResult:
        return self._read_images(*self._render_scan(query_object), scan, time_s)

    def _render_scan(self, query_object: QueryObject) -> tuple[RigidTransform, np.ndarray, np.ndarray, float]:
        """The camera's pose, its colour and depth images now, and the render's cost (ms)."""
        clock = time.perf_counter()
        X_WC = self.camera_pose(query_object)
        rgb, depth = self.render(query_object)
        return X_WC, np.array(rgb), np.array(depth), 1000 * (time.perf_counter() - clock)

    def _read_images(self, X_WC: RigidTransform, rgb: np.ndarray, depth: np.ndarray, render_ms: float, scan: int,
                     time_s: float) -> ScanResult:
        """The blocks in one scan's images (a pure function of its arguments: it may run on another thread)."""
        world = self._world
        timing = {"render": render_ms / 1000}
        clock = time.perf_counter()
        rng = np.random.default_rng([self._seed, scan])
        depth_std, pixel_std = self._image_noise
        gray = rgb.astype(np.float32) @ np.array([0.299, 0.587, 0.114], dtype=np.float32)  # ITU-R BT.601 luma
        if pixel_std > 0:
            gray += pixel_std * rng.standard_normal(size=gray.shape, dtype=np.float32)
        tags = self.detect_tags(np.clip(gray, 0, 255).astype(np.uint8), X_WC)
        timing["tags"] = time.perf_counter() - clock
        clock = time.perf_counter()
        points_W, pixels = depth_to_cloud(depth, self.intrinsics, X_WC.GetAsMatrix4())
        if depth_std > 0:
            # Noise along each pixel's ray, as a depth camera's: scale the point about the camera's centre.
            p_WC = X_WC.translation()
            rays = points_W - p_WC
            z = rays @ X_WC.rotation().matrix()[:, 2]
            points_W = p_WC + rays * (1.0 + rng.normal(0.0, depth_std, size=len(z)) / z)[:, None]
        scene = find_blocks(points_W, pixels, world.block_size, world.table.z, seed=self._seed + scan,
                            image_size=(self.intrinsics.width, self.intrinsics.height))
        timing["depth"] = time.perf_counter() - clock
        observations = self.fuse(tags, scene, rgb, X_WC, scan, time_s)
        timing = {key: 1000 * value for key, value in timing.items()}
        return ScanResult(observations, tags, scene, X_WC, rgb, depth, timing)

    def detect_tags(self, gray: np.ndarray, X_WC: RigidTransform) -> tuple[TagSighting, ...]:
        """The known tags in the grey (h, w) uint8 image, each with the block its own pose estimate gives."""
        world = self._world
        black_edge = world.tag_edge * BORDER_CELLS / TOTAL_CELLS
        sightings = []
        for result in self._detector.detect(gray):
            if result.tag_id not in world.tag_colours:
                continue
            corners = np.asarray(result.corners, float)
            R_CA, p_CA = square_pose(corners, self.intrinsics, black_edge)
            R_WA = X_WC.rotation().matrix() @ R_CA
            p_W = X_WC @ p_CA - R_WA[:, 2] * (world.block_size / 2 + TILE_LIFT)
            sightings.append(TagSighting(result.tag_id, corners, p_W, yaw_of_x_axis(R_WA)))
        return tuple(sorted(sightings, key=lambda sighting: sighting.tag_id))

    def fuse(self, tags: Sequence[TagSighting], scene: TableScene, rgb: np.ndarray, X_WC: RigidTransform,
             scan: int, time_s: float) -> tuple[BlockObservation, ...]:
        """Each tag fused with the cluster its corners land on; unmatched tags and clusters on their own.

        A tag's corners are cut with each cluster's top plane; the tag goes
        with the cluster whose centre that puts it nearest, within
        ``FUSE_DISTANCE`` in xy.
        """
        world = self._world
        observations = []
        unmatched = list(scene.blocks)
        for tag in tags:
            colour = world.tag_colours[tag.tag_id]
            best = None
            for cluster in unmatched:
                corners_W = tag_corners_on_plane(tag.corners_px, self.intrinsics, X_WC, cluster.top_z + TILE_LIFT)
                distance = float(np.hypot(*(corners_W[:, :2].mean(axis=0) - cluster.p_W[:2])))
                if distance <= FUSE_DISTANCE and (best is None or distance < best[0]):
                    best = (distance, cluster, corners_W)
            if best is None:
                observations.append(BlockObservation(tag.tag_id, colour, tag.p_W, tag.yaw, "tag", scan, time_s))
                continue
            _, cluster, corners_W = best
            unmatched.remove(cluster)
            p_W = np.append(corners_W[:, :2].mean(axis=0), cluster.top_z - TILE_LIFT - world.block_size / 2)
            observations.append(BlockObservation(tag.tag_id, colour, p_W, square_yaw(corners_W), "fused", scan, time_s))
        colours = {name: world.rgb(name) for name in world.colours}
        for cluster in unmatched:
            colour = nearest_colour(rgb, cluster.pixels, colours)
            observations.append(BlockObservation(None, colour, cluster.p_W, cluster.yaw, "depth", scan, time_s))
        return tuple(observations)

    def _scan_geometric(self, query_object: QueryObject, scan: int, time_s: float) -> ScanResult:
        world, k = self._world, self.intrinsics
        X_WC = self.camera_pose(query_object)
        X_CW = X_WC.inverse()
        rng = np.random.default_rng([self._seed, scan])
        position_std, yaw_std = self._noise
        observations = []
        colours = {name: world.rgb(name) for name in world.colours}
        resting_z_max = world.table.z + 1.25 * world.block_size  # as image mode: not a block held above the table
        for block, frame_id in self._blocks:
            noise = rng.normal(size=3) * [position_std, position_std, yaw_std]  # drawn for every block, seen or not
            X_WB = query_object.GetPoseInWorld(frame_id)
            p_C = X_CW @ X_WB.translation()
            u, v = k.fx * p_C[0] / p_C[2] + k.cx, k.fy * p_C[1] / p_C[2] + k.cy
            seen = (world.camera.depth_min <= p_C[2] <= world.camera.depth_max and 0 <= u < k.width
                    and 0 <= v < k.height and world.table.z < X_WB.translation()[2] <= resting_z_max)
            if not seen:
                continue
            R = X_WB.rotation().matrix()
            colour = world.tag_colours[block.tag_id] if block.tag_id is not None else \
                _nearest_rgb(block.rgb, colours)
            observations.append(BlockObservation(
                block.tag_id, colour, X_WB.translation() + [noise[0], noise[1], 0.0],
                wrap_quarter_turn(math.atan2(R[1, 0], R[0, 0]) + noise[2]),
                "tag" if block.tag_id is not None else "depth", scan, time_s))
        return ScanResult(tuple(observations), X_WC=X_WC)


def _nearest_rgb(rgb, colours: dict[str, np.ndarray]) -> str:
    return min(colours, key=lambda name: float(np.linalg.norm(colours[name] - np.asarray(rgb))))
