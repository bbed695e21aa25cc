"""Jerk-limited timing of planar paths with ruckig (Berscheid & Kröger 2021).

Each cusp-free segment of a ``Path`` gets a 1-DoF time-optimal profile of its
arc length, from rest to rest (the robot stops at every cusp and every turn in
place).  Angular-rate limits are met by capping the segment's speed at
``omega_max / max|kappa|`` (curvature from the sampled poses), the
path-velocity decomposition of LaValle 2006, Sec. 14.6.  Turns in place are
profiled on the heading angle with the angular limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from .paths import Path
from .se2 import TURN_IN_PLACE, wrap_angle


@dataclass(frozen=True)
class Reference:
    """A reference state in the world frame W at one instant.

    ``pose`` is (x, y, theta); ``v`` is the signed forward speed (negative in
    reverse), ``omega`` the yaw rate and ``direction`` +1, -1 or 0 (turning
    in place).
    """

    pose: np.ndarray
    v: float
    omega: float
    direction: int


@dataclass(frozen=True)
class _TimedSegment:
    start_time: float
    trajectory: Trajectory
    parameter: np.ndarray
    poses: np.ndarray
    unwrapped_heading: np.ndarray
    rate_per_parameter: np.ndarray
    direction: int

    @property
    def duration(self) -> float:
        return float(self.trajectory.duration)

    def sample(self, local_time: float) -> Reference:
        position, velocity, _ = self.trajectory.at_time(min(max(local_time, 0.0), self.duration))
        p, rate = float(position[0]), float(velocity[0])
        x = np.interp(p, self.parameter, self.poses[:, 0])
        y = np.interp(p, self.parameter, self.poses[:, 1])
        theta = float(wrap_angle(np.interp(p, self.parameter, self.unwrapped_heading)))
        step = int(np.clip(np.searchsorted(self.parameter, p, side="right") - 1, 0, len(self.rate_per_parameter) - 1))
        omega = float(self.rate_per_parameter[step] * rate)
        v = 0.0 if self.direction == TURN_IN_PLACE else self.direction * rate
        return Reference(np.array([x, y, theta]), v, omega, self.direction)


class TimedPath:
    """A ``Path`` with a jerk-limited time law; ``sample(t)`` gives references."""

    def __init__(self, path: Path, segments: list[_TimedSegment]) -> None:
        self.path = path
        self._segments = segments
        self._starts = np.array([s.start_time for s in segments])
        self.duration = float(segments[-1].start_time + segments[-1].duration) if segments else 0.0

    def __deepcopy__(self, memo) -> "TimedPath":
        """A timed path is never changed after construction (and ruckig's trajectories cannot be copied): share it."""
        return self

    @property
    def segment_start_times(self) -> np.ndarray:
        return self._starts.copy()

    def sample(self, t: float) -> Reference:
        """Reference at time ``t`` (s), clamped to [0, duration]."""
        if not self._segments:
            return Reference(self.path.poses[-1].copy(), 0.0, 0.0, int(self.path.directions[-1]))
        index = int(np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._segments) - 1))
        segment = self._segments[index]
        return segment.sample(t - segment.start_time)

    def sample_many(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Poses (T, 3), speeds (T,), yaw rates (T,) and directions (T,) at ``times``."""
        references = [self.sample(float(t)) for t in np.asarray(times, dtype=float)]
        return (
            np.array([r.pose for r in references]).reshape(-1, 3),
            np.array([r.v for r in references]),
            np.array([r.omega for r in references]),
            np.array([r.direction for r in references], dtype=int),
        )


def time_path(
    path: Path,
    v_max: float = 0.22,
    a_max: float = 0.5,
    j_max: float = 2.0,
    omega_max: float = 1.5,
    alpha_max: float = 3.0,
    angular_jerk_max: float = 12.0,
) -> TimedPath:
    """Time ``path`` segment by segment, at rest at every cusp and turn in place."""
    segments: list[_TimedSegment] = []
    clock = 0.0
    for piece in path.segments():
        if len(piece.poses) < 2:
            continue
        heading = np.unwrap(piece.poses[:, 2])
        turning = np.diff(heading)
        if piece.directions[0] == TURN_IN_PLACE:
            parameter = np.concatenate([[0.0], np.cumsum(np.abs(turning))])
            rate_per_parameter = np.sign(turning)
            limits = (omega_max, alpha_max, angular_jerk_max)
        else:
            steps = np.hypot(*np.diff(piece.poses[:, :2], axis=0).T)
            parameter = np.concatenate([[0.0], np.cumsum(steps)])
            rate_per_parameter = np.divide(turning, steps, out=np.zeros_like(steps), where=steps > 1e-12)
            peak_curvature = float(np.max(np.abs(rate_per_parameter), initial=0.0))
            speed_cap = curvature_speed_cap(peak_curvature, v_max, omega_max)
            limits = (speed_cap, a_max, j_max)
        total = float(parameter[-1])
        if total < 1e-9:
            continue
        trajectory = _rest_to_rest(total, *limits)
        segments.append(
            _TimedSegment(clock, trajectory, parameter, piece.poses, heading, rate_per_parameter, int(piece.directions[0]))
        )
        clock += float(trajectory.duration)
    return TimedPath(path, segments)


def _rest_to_rest(distance: float, velocity: float, acceleration: float, jerk: float) -> Trajectory:
    """Time-optimal jerk-limited 1-DoF motion over ``distance`` (ruckig)."""
    generator = Ruckig(1)
    request = InputParameter(1)
    request.current_position = [0.0]
    request.current_velocity = [0.0]
    request.current_acceleration = [0.0]
    request.target_position = [distance]
    request.target_velocity = [0.0]
    request.target_acceleration = [0.0]
    request.max_velocity = [velocity]
    request.max_acceleration = [acceleration]
    request.max_jerk = [jerk]
    trajectory = Trajectory(1)
    result = generator.calculate(request, trajectory)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"ruckig failed ({result}) for distance {distance:.4f}")
    return trajectory


def curvature_speed_cap(kappa: float, v_max: float, omega_max: float) -> float:
    """Largest speed with |kappa| * v <= omega_max, at most ``v_max``."""
    return v_max if abs(kappa) * v_max <= omega_max else omega_max / abs(kappa)
