"""A planar scanning LIDAR (Hokuyo-like) by ray casting against proximity shapes.

`PlanarLidar` is mounted on a body B at pose X_BS.  Its sensor frame S scans
in its own x-y plane: ray i leaves p_WS along R_WS [cos a_i, sin a_i, 0], with
a_i spread evenly over [-fov/2, +fov/2] (a = 0 is S's +x axis).  Scans are
sampled by a periodic discrete update at `rate_hz`, like a real sensor, and
held in the Context between samples.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import QueryObject, SceneGraph, SceneGraphInspector
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Body
from pydrake.perception import BaseField, Fields, PointCloud
from pydrake.systems.framework import Context, DiscreteValues, LeafSystem

from groundplan.planning.motion.raycast import ScanModel
from groundplan.systems.scene_shapes import SceneShapes


@dataclass(frozen=True)
class LidarSpec(ScanModel):
    """The scan model (:class:`~groundplan.planning.motion.raycast.ScanModel`: rays, range limits, noise, rate,
    ``miss_range`` for no return, as in ROS REP 117) plus where and when a Drake LIDAR samples it: scans are taken
    at `phase_s` + k / `rate_hz`, and with no explicit mount pose X_BS the sensor sits `offset_x` ahead of the
    body's origin and `height` along its z axis. Defaults follow a Hokuyo URG-04LX on a Turtlebot."""

    phase_s: float = 0.0
    height: float = 0.2


class PlanarLidar(LeafSystem):
    """Periodically sampled planar range scanner.

    Input ports:
        geometry_query: SceneGraph's QueryObject.
    Output ports:
        ranges: BasicVector of `spec.rays` ranges (m), `spec.miss_range` for no return.
        point_cloud: PointCloud of the returns of the latest scan, in the world frame W,
            one point per ray that hit something (misses are left out).

    Gaussian range noise for scan k (taken at time k / rate_hz) is drawn from
    numpy.random.default_rng([seed, k]), so equal seeds give equal scans
    whatever the simulation's step pattern, and no generator lives outside
    the Context.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        scene_graph_or_inspector: SceneGraph | SceneGraphInspector,
        body: Body,
        X_BS: RigidTransform | None = None,
        spec: LidarSpec = LidarSpec(),
        seed: int = 0,
        ignored_bodies: Iterable[Body] = (),
    ):
        """Mounts the scanner on `body` at X_BS (default: `spec.offset_x` along B's x, `spec.height` along its z).

        The geometries of `body` and of `ignored_bodies` (e.g. the robot's
        other links) are invisible to the scanner.  Build after
        `plant.Finalize()`.
        """
        super().__init__()
        self._spec = spec
        self._seed = seed
        self._X_BS = RigidTransform([spec.offset_x, 0.0, spec.height]) if X_BS is None else X_BS
        self._body_frame_id = plant.GetBodyFrameIdOrThrow(body.index())
        ignored = [self._body_frame_id] + [plant.GetBodyFrameIdOrThrow(b.index()) for b in ignored_bodies]
        self._shapes = SceneShapes(scene_graph_or_inspector, ignored_frame_ids=ignored)
        angles = spec.angles()
        self._directions_S = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)

        self._query_port = self.DeclareAbstractInputPort("geometry_query", AbstractValue.Make(QueryObject()))
        self._ranges_index = self.DeclareDiscreteState(np.full(spec.rays, spec.miss_range))
        # X_WS of the latest scan, as [R_WS row-major (9), p_WS (3)], so the
        # point cloud matches the scan even after the body has moved on.
        self._scan_pose_index = self.DeclareDiscreteState(np.concatenate([np.eye(3).ravel(), np.zeros(3)]))
        self.DeclarePeriodicDiscreteUpdateEvent(1.0 / spec.rate_hz, spec.phase_s, self._scan)
        self.DeclareStateOutputPort("ranges", self._ranges_index)
        self.DeclareAbstractOutputPort(
            "point_cloud",
            lambda: AbstractValue.Make(PointCloud(0, Fields(BaseField.kXYZs))),
            self._calc_point_cloud,
            prerequisites_of_calc={self.xd_ticket()},
        )

    @property
    def spec(self) -> LidarSpec:
        return self._spec

    def X_BS(self) -> RigidTransform:
        """Pose of the sensor frame S in the mounting body's frame B."""
        return self._X_BS

    def scan_index(self, time: float) -> int:
        """Index of the scan sampled at `time` (phase_s + k / rate_hz): unique per scan."""
        return round(time * self._spec.rate_hz)

    def measure(self, query_object: QueryObject, scan_index: int) -> tuple[np.ndarray, RigidTransform]:
        """One scan: the noisy ranges and the sensor pose X_WS they were taken from."""
        spec = self._spec
        X_WS = query_object.GetPoseInWorld(self._body_frame_id) @ self._X_BS
        R_WS, p_WS = X_WS.rotation().matrix(), X_WS.translation()
        directions_W = self._directions_S @ R_WS.T
        poses = self._shapes.poses_in_world(query_object)
        nearby = self._shapes.near_plane(poses, p_WS, R_WS[:, 2]) & self._shapes.within_distance(
            poses, p_WS, spec.range_max
        )
        true_ranges = self._shapes.cast_rays(poses, p_WS, directions_W, spec.range_max, nearby)
        return spec.measured(true_ranges, np.random.default_rng([self._seed, scan_index])), X_WS

    def _scan(self, context: Context, discrete_state: DiscreteValues) -> None:
        query_object = self._query_port.Eval(context)
        ranges, X_WS = self.measure(query_object, self.scan_index(context.get_time()))
        discrete_state.set_value(self._ranges_index, ranges)
        discrete_state.set_value(
            self._scan_pose_index, np.concatenate([X_WS.rotation().matrix().ravel(), X_WS.translation()])
        )

    def _calc_point_cloud(self, context: Context, output: AbstractValue) -> None:
        ranges = context.get_discrete_state(self._ranges_index).get_value()
        scan_pose = context.get_discrete_state(self._scan_pose_index).get_value()
        R_WS, p_WS = scan_pose[:9].reshape(3, 3), scan_pose[9:]
        returned = np.isfinite(ranges) & (ranges != self._spec.miss_range)
        p_WP = p_WS + (ranges[returned, None] * self._directions_S[returned]) @ R_WS.T
        cloud = output.get_mutable_value()
        cloud.resize(len(p_WP))
        cloud.mutable_xyzs()[:] = p_WP.T
