"""Planar poses (x, y, theta) of a robot that can turn in place: angles and the turn-drive-turn edge.

The ``"se2"`` space of :func:`.paths.plan_path` joins two poses the way a
differential drive can follow exactly: turn in place towards the goal
position, drive straight (forward, or in reverse when that turns less), turn
in place to the goal heading. OMPL's Reeds-Shepp and Dubins spaces bring
their own steering functions; this one is ours, pure numpy, used by the
edge checker and the path sampler of :mod:`.paths`; the trajectory timing
(:mod:`.timing`) and tracking (:mod:`.tracking`) share the angle wrapping
and the turn-in-place direction code.
"""

from __future__ import annotations

import math

import numpy as np

#: ``Path.directions`` entry of a segment turned in place (+1 is forward, -1 reverse).
TURN_IN_PLACE = 0


def wrap_angle(angle):
    """Angle(s) wrapped to [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


def turn_drive_turn(a: np.ndarray, b: np.ndarray, reach: float):
    """The edge a->b as a continuous motion: turn in place, drive straight, turn in place.

    Returns ``poses_at(fractions)`` and the extent in footprint displacement
    (rotation weighted by ``reach``).
    """
    turn_1, distance, direction, turn_2 = turn_drive_turn_parts(a, b)
    rotation_weight = max(reach, 1e-9)
    pieces = np.array([abs(turn_1) * rotation_weight, distance, abs(turn_2) * rotation_weight])
    extent = float(pieces.sum())
    knots = np.concatenate([[0.0], np.cumsum(pieces)]) / max(extent, 1e-12)
    drive_heading = a[2] + turn_1
    unit = np.array([math.cos(drive_heading), math.sin(drive_heading)]) * direction

    def poses_at(fractions: np.ndarray) -> np.ndarray:
        f = np.asarray(fractions, dtype=float)
        u1 = np.clip(f / max(knots[1], 1e-12), 0.0, 1.0) if knots[1] > 0 else (f >= 0).astype(float)
        u2 = np.clip((f - knots[1]) / max(knots[2] - knots[1], 1e-12), 0.0, 1.0)
        u3 = np.clip((f - knots[2]) / max(knots[3] - knots[2], 1e-12), 0.0, 1.0)
        xy = a[:2] + (u2 * distance)[:, None] * unit
        theta = wrap_angle(a[2] + u1 * turn_1 + u3 * turn_2)
        return np.column_stack([xy, theta])

    return poses_at, extent


def turn_drive_turn_parts(a: np.ndarray, b: np.ndarray) -> tuple[float, float, int, float]:
    """Turn, distance, direction (+1/-1) and final turn joining poses a and b."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    distance = math.hypot(dx, dy)
    if distance < 1e-9:
        return float(wrap_angle(b[2] - a[2])), 0.0, 1, 0.0
    bearing = math.atan2(dy, dx)
    best = None
    for direction, heading in ((1, bearing), (-1, bearing + math.pi)):
        turn_1 = float(wrap_angle(heading - a[2]))
        turn_2 = float(wrap_angle(b[2] - heading))
        cost = abs(turn_1) + abs(turn_2)
        if best is None or cost < best[0] - 1e-9:
            best = (cost, turn_1, direction, turn_2)
    _, turn_1, direction, turn_2 = best
    return turn_1, distance, direction, turn_2


def turn_drive_turn_samples(a, b, spacing, angle_spacing=0.05):
    """Sampled se2 edge: poses and per-segment directions (0 for turns)."""
    turn_1, distance, direction, turn_2 = turn_drive_turn_parts(a, b)
    poses, directions = [a[None, :]], []
    heading = a[2]
    if abs(turn_1) > 1e-9:
        n = max(1, math.ceil(abs(turn_1) / angle_spacing))
        angles = heading + turn_1 * np.arange(1, n + 1) / n
        poses.append(np.column_stack([np.full((n, 2), a[:2]), wrap_angle(angles)]))
        directions.append(np.full(n, TURN_IN_PLACE))
        heading = heading + turn_1
    if distance > 1e-9:
        n = max(1, math.ceil(distance / spacing))
        s = distance * np.arange(1, n + 1) / n * direction
        xy = a[:2] + s[:, None] * np.array([math.cos(heading), math.sin(heading)])
        poses.append(np.column_stack([xy, np.full(n, wrap_angle(heading))]))
        directions.append(np.full(n, direction))
    if abs(turn_2) > 1e-9:
        n = max(1, math.ceil(abs(turn_2) / angle_spacing))
        angles = heading + turn_2 * np.arange(1, n + 1) / n
        poses.append(np.column_stack([np.full((n, 2), b[:2]), wrap_angle(angles)]))
        directions.append(np.full(n, TURN_IN_PLACE))
    if not directions:
        return np.vstack([a, a]), np.array([1])
    return np.concatenate(poses), np.concatenate(directions)
