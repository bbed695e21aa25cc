"""Localisation from the LIDAR: scans matched to the known map by ICP (open3d), seeded by wheel odometry.

The Movo (dissertation ch. 7) knows the corridor map but not its pose:
:class:`LidarLocaliser` keeps an estimate X_WB (x, y, yaw) in its Context
and, at every scan (the LIDAR's rate, just after its samples), predicts it
forward by the odometry since the last scan and corrects the prediction by
point-to-point ICP (Besl & McKay 1992; open3d's ``registration_icp``) of the
scan's returns, in B, against the map's wall faces sampled as a 2-D point
set. Odometry is the base's true body velocity, as wheel encoders report it,
with a seeded scale error per run and Gaussian noise per step: without the
scans the estimate drifts. An ICP result that matches too few returns or
jumps farther than ``max_correction_m`` from the prediction is refused and
the prediction kept.

Outputs: ``detections``, the estimate as the robot tag's detection (the
fiducial detector's format, so the corridor world's state projection reads
it unchanged and the planner plans from the estimate), and ``estimate``
(x, y, yaw). With a Meshcat, the estimate is drawn as a green outline of
the base beside the true robot (also in the recording). The Context keeps a
log of (t, estimate, true pose) for scoring (:meth:`LidarLocaliser.errors`);
the estimator itself never reads the true pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import open3d as o3d
from pydrake.common.value import AbstractValue
from pydrake.geometry import Box, Meshcat, Rgba
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from ..planning.motion.se2 import wrap_angle
from .fiducials import Detection
from .log import Log

MESHCAT_PATH = "/groundplan/localisation"


@dataclass(frozen=True)
class LocaliserConfig:
    map_spacing_m: float = 0.02
    max_correspondence_m: float = 0.25
    max_iterations: int = 30
    min_fitness: float = 0.5
    max_correction_m: float = 0.3
    odometry_scale_std: float = 0.03
    odometry_yaw_scale_std: float = 0.03
    odometry_noise: float = 0.01


def map_points(segments: np.ndarray, spacing: float) -> np.ndarray:
    """(M, 2) points every ``spacing`` m along the wall faces [x0, y0, x1, y1]."""
    points = []
    for x0, y0, x1, y1 in np.asarray(segments, dtype=float):
        n = max(2, int(math.ceil(math.hypot(x1 - x0, y1 - y0) / spacing)) + 1)
        s = np.linspace(0.0, 1.0, n)
        points.append(np.column_stack([x0 + s * (x1 - x0), y0 + s * (y1 - y0)]))
    return np.concatenate(points)


def _cloud(points_2d: np.ndarray) -> o3d.geometry.PointCloud:
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.column_stack([points_2d, np.zeros(len(points_2d))])))


def _matrix(pose) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.array([[c, -s, 0.0, pose[0]], [s, c, 0.0, pose[1]], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


class ScanMatcher:
    """ICP of scan returns (in B) against a map point set, from an initial pose (x, y, yaw in W)."""

    def __init__(self, segments: np.ndarray, config: LocaliserConfig = LocaliserConfig()):
        self.config = config
        self.target = _cloud(map_points(segments, config.map_spacing_m))
        self.target_tree = o3d.geometry.KDTreeFlann(self.target)

    def match(self, points_B: np.ndarray, initial) -> tuple[np.ndarray, float]:
        """The pose that best lays ``points_B`` on the map, and the share of points matched (ICP fitness)."""
        if len(points_B) < 10:
            return np.asarray(initial, dtype=float), 0.0
        result = o3d.pipelines.registration.registration_icp(
            _cloud(points_B), self.target, self.config.max_correspondence_m, _matrix(initial),
            o3d.pipelines.registration.TransformationEstimationPointToPoint(),
            o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=self.config.max_iterations))
        T = np.asarray(result.transformation)
        return np.array([T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])]), float(result.fitness)


class LidarLocaliser(LeafSystem):
    """Ranges and plant state in; ``detections`` (the estimate as the robot tag's) and ``estimate`` out.

    ``angles`` are the scan's ray angles in S, ``X_BS`` the sensor's mount
    (planar: its x, y and yaw in B are used), ``q_start``/``v_start`` where the
    base's planar joint sits in the plant's state, ``start`` the known initial
    pose, ``tag`` the (tag id, X_BT) the projection tracks the robot by.
    """

    def __init__(self, segments: np.ndarray, angles: np.ndarray, X_BS: RigidTransform, state_size: int,
                 q_start: int, v_start: int, nq: int, start, rate_hz: float, offset_s: float, tag: tuple,
                 seed: int = 0, config: LocaliserConfig = LocaliserConfig(), meshcat: Meshcat | None = None,
                 outline: tuple[float, float] = (0.5, 0.44)):
        super().__init__()
        self.matcher = ScanMatcher(segments, config)
        self.config, self._period = config, 1.0 / rate_hz
        self.rate_hz, self.offset_s = rate_hz, offset_s
        self._cos, self._sin = np.cos(angles), np.sin(angles)
        p, yaw = X_BS.translation(), RollPitchYaw(X_BS.rotation()).yaw_angle()
        self._mount = (float(p[0]), float(p[1]), float(yaw))
        self._q, self._v, self._nq = q_start, v_start, nq
        self._tag_id, self._X_BT = tag
        self._seed = seed
        rng = np.random.default_rng([seed, 15])
        self._odometry_scale = 1.0 + rng.normal(0.0, [config.odometry_scale_std, config.odometry_scale_std,
                                                      config.odometry_yaw_scale_std])
        self._meshcat = meshcat
        self.ranges_port = self.DeclareVectorInputPort("ranges", len(angles))
        self.state_port = self.DeclareVectorInputPort("plant_state", state_size)
        self._estimate = self.DeclareDiscreteState(np.asarray(start, dtype=float))
        self._log = self.DeclareAbstractState(AbstractValue.Make(Log()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._period, offset_s, self._update)
        self.DeclareVectorOutputPort("estimate", 3, self._calc_estimate, prerequisites_of_calc={self.xd_ticket()})
        self.DeclareAbstractOutputPort("detections", lambda: AbstractValue.Make(()), self._calc_detections,
                                       prerequisites_of_calc={self.xd_ticket()})
        if meshcat is not None:
            meshcat.SetObject(MESHCAT_PATH, Box(outline[0], outline[1], 0.02), Rgba(0.1, 0.85, 0.25, 0.45))
            self.DeclarePeriodicPublishEvent(1.0 / 30.0, 0.0, self._publish)

    def scan_points(self, ranges: np.ndarray) -> np.ndarray:
        """(N, 2) returns of a scan in B."""
        hit = np.isfinite(ranges)
        r = ranges[hit]
        xs, ys = r * self._cos[hit], r * self._sin[hit]
        mx, my, myaw = self._mount
        c, s = math.cos(myaw), math.sin(myaw)
        return np.column_stack([mx + c * xs - s * ys, my + s * xs + c * ys])

    def _odometry(self, context, yaw: float) -> np.ndarray:
        """The body's displacement over one period as the wheels report it (in W, rotated by ``yaw``)."""
        x = self.state_port.Eval(context)
        v_W = x[self._nq + self._v:self._nq + self._v + 3]
        true_yaw = x[self._q + 2]
        c, s = math.cos(true_yaw), math.sin(true_yaw)
        v_B = np.array([c * v_W[0] + s * v_W[1], -s * v_W[0] + c * v_W[1], v_W[2]])
        rng = np.random.default_rng([self._seed, round(context.get_time() / self._period)])
        v_B = v_B * self._odometry_scale + rng.normal(0.0, self.config.odometry_noise, 3)
        mid = yaw + 0.5 * v_B[2] * self._period
        cm, sm = math.cos(mid), math.sin(mid)
        return self._period * np.array([cm * v_B[0] - sm * v_B[1], sm * v_B[0] + cm * v_B[1], v_B[2]])

    def _update(self, context, state) -> EventStatus:
        estimate = np.array(context.get_discrete_state(self._estimate).value())
        predicted = estimate + self._odometry(context, estimate[2])
        matched, fitness = self.matcher.match(self.scan_points(np.asarray(self.ranges_port.Eval(context))), predicted)
        jump = math.hypot(matched[0] - predicted[0], matched[1] - predicted[1])
        accepted = fitness >= self.config.min_fitness and jump <= self.config.max_correction_m
        new = matched if accepted else predicted
        new[2] = wrap_angle(new[2])
        state.get_mutable_discrete_state(self._estimate).set_value(new)
        x = self.state_port.Eval(context)
        truth = x[self._q:self._q + 3]
        log = context.get_abstract_state(self._log).get_value()
        state.get_mutable_abstract_state(self._log).set_value(log.append((context.get_time(), *new, *truth, fitness)))
        return EventStatus.Succeeded()

    def _calc_estimate(self, context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._estimate).value())

    def _calc_detections(self, context, output: AbstractValue) -> None:
        x, y, yaw = context.get_discrete_state(self._estimate).value()
        X_WB = RigidTransform(RollPitchYaw(0.0, 0.0, yaw), [x, y, 0.0])
        output.set_value((Detection(self._tag_id, RigidTransform(), X_WB @ self._X_BT, np.zeros(2),
                                    context.get_time()),))

    def _publish(self, context) -> EventStatus:
        x, y, yaw = context.get_discrete_state(self._estimate).value()
        self._meshcat.SetTransform(MESHCAT_PATH, RigidTransform(RollPitchYaw(0.0, 0.0, yaw), [x, y, 0.32]),
                                   context.get_time())
        return EventStatus.Succeeded()

    def log(self, root_context) -> np.ndarray:
        """(N, 8) rows (t, estimate x y yaw, true x y yaw, ICP fitness), one per scan."""
        rows = list(self.GetMyContextFromRoot(root_context).get_abstract_state(self._log).get_value())
        return np.asarray(rows).reshape(-1, 8)

    def errors(self, root_context) -> np.ndarray:
        """The estimate's position error (m) at every scan."""
        rows = self.log(root_context)
        return np.hypot(rows[:, 1] - rows[:, 4], rows[:, 2] - rows[:, 5])
