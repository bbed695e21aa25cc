"""Closed-loop tracking for a unicycle (differential-drive) robot.

``UnicycleTracker`` is the tracking law of Kanayama et al. 1990 ("A stable
tracking control method for an autonomous mobile robot"), eq. (9).  Reverse
motion is tracked as forward motion of a robot whose heading is turned by pi.
The helpers ``StraightLineController`` and ``TurnController`` close the loop
on one-cell moves and quarter turns.  All controllers are stateless: the
command depends only on the current pose (world frame W) and the reference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .se2 import wrap_angle
from .timing import Reference


@dataclass(frozen=True)
class Command:
    """A velocity command: forward speed v (m/s), yaw rate omega (rad/s)."""

    v: float
    omega: float
    done: bool = False


@dataclass(frozen=True)
class UnicycleTracker:
    """Kanayama tracking: v = v_r cos e_th + kx e_x, w = w_r + v_r (ky e_y + kth sin e_th).

    Gains: ``kx`` (1/s), ``ky`` (1/m^2), ``ktheta`` (1/m).  ``k_heading_min``
    (1/s) keeps heading feedback alive when the reference is slow or turning
    in place, where Kanayama's ``v_r * ktheta`` term vanishes.  Outputs are
    saturated to ``v_max`` and ``omega_max``.
    """

    kx: float = 2.0
    ky: float = 80.0
    ktheta: float = 18.0
    v_max: float = 0.22
    omega_max: float = 1.5
    k_heading_min: float = 2.0

    def command(self, pose: Sequence[float], reference: Reference) -> tuple[float, float]:
        """(v, omega) steering ``pose`` (x, y, theta in W) onto ``reference``."""
        x, y, theta = (float(c) for c in pose)
        xr, yr, theta_r = (float(c) for c in reference.pose)
        v_r, omega_r = float(reference.v), float(reference.omega)
        reverse = reference.direction < 0 or (reference.direction == 0 and v_r < 0.0)
        if reverse:
            theta, theta_r, v_r = theta + math.pi, theta_r + math.pi, -v_r
        c, s = math.cos(theta), math.sin(theta)
        e_x = c * (xr - x) + s * (yr - y)
        e_y = -s * (xr - x) + c * (yr - y)
        e_theta = float(wrap_angle(theta_r - theta))
        v = v_r * math.cos(e_theta) + self.kx * e_x
        heading_gain = max(v_r * self.ktheta, self.k_heading_min)
        omega = omega_r + v_r * self.ky * e_y + heading_gain * math.sin(e_theta)
        if reverse:
            v = -v
        return _clip(v, self.v_max), _clip(omega, self.omega_max)


@dataclass(frozen=True)
class StraightLineController:
    """Drive ``distance`` metres (negative: reverse) along the heading of ``start_pose``.

    Speed follows the braking curve sqrt(2 a d) to the target and ramps up
    from ``v_min`` after the start; lateral and heading errors steer back to
    the line.  ``done`` once the remaining distance is within ``tolerance``.
    """

    start_pose: tuple[float, float, float]
    distance: float
    v_max: float = 0.22
    a_max: float = 0.5
    v_min: float = 0.03
    k_lateral: float = 6.0
    k_heading: float = 3.0
    omega_max: float = 1.5
    tolerance: float = 0.005

    @property
    def goal_pose(self) -> np.ndarray:
        x0, y0, theta0 = self.start_pose
        return np.array([x0 + self.distance * math.cos(theta0), y0 + self.distance * math.sin(theta0), theta0])

    def command(self, pose: Sequence[float]) -> Command:
        x0, y0, theta0 = self.start_pose
        x, y, theta = (float(c) for c in pose)
        c, s = math.cos(theta0), math.sin(theta0)
        progress = c * (x - x0) + s * (y - y0)
        lateral = -s * (x - x0) + c * (y - y0)
        remaining = self.distance - progress
        if abs(remaining) <= self.tolerance:
            return Command(0.0, 0.0, True)
        direction = 1.0 if remaining > 0.0 else -1.0
        travelled = max(progress * math.copysign(1.0, self.distance), 0.0)
        speed = min(
            self.v_max,
            math.sqrt(2.0 * self.a_max * abs(remaining)),
            math.sqrt(2.0 * self.a_max * travelled) + self.v_min,
        )
        heading_error = float(wrap_angle(theta0 - theta))
        omega = self.k_heading * heading_error - direction * self.k_lateral * lateral
        return Command(direction * max(speed, self.v_min), _clip(omega, self.omega_max), False)


@dataclass(frozen=True)
class TurnController:
    """Turn in place to ``target_heading`` (rad, in W) with a braking-curve rate."""

    target_heading: float
    omega_max: float = 1.5
    alpha_max: float = 3.0
    omega_min: float = 0.1
    tolerance: float = 0.01

    def command(self, pose: Sequence[float]) -> Command:
        error = float(wrap_angle(self.target_heading - float(pose[2])))
        if abs(error) <= self.tolerance:
            return Command(0.0, 0.0, True)
        rate = min(self.omega_max, math.sqrt(2.0 * self.alpha_max * abs(error)))
        return Command(0.0, math.copysign(max(rate, self.omega_min), error), False)


def _clip(value: float, limit: float) -> float:
    return float(min(max(value, -limit), limit))
