"""Collision-free paths in a robot arm's joint space (OMPL) and their jerk-limited timing (ruckig).

:func:`plan_joint_path` searches the box of joint limits with RRT-Connect
(Kuffner & LaValle 2000) under a plain validity callable (the robot brings
its own collision checker: this module knows no plant), checking every edge
at ``resolution`` rad, then shortcuts the vertices greedily: the first
vertex is joined to the farthest later one whose straight edge is free.

:func:`time_joint_path` times the vertices with ruckig (Berscheid & Kröger
2021): each straight edge is one multi-DoF, phase-synchronised profile from
rest to rest, so the arm moves along the checked straight line under every
joint's velocity, acceleration and jerk limit, and stops at each vertex.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory


class JointPathFailure(RuntimeError):
    """No collision-free joint path was found (the message says why)."""


def _edge_free(is_valid: Callable[[np.ndarray], bool], a: np.ndarray, b: np.ndarray, resolution: float) -> bool:
    steps = max(1, int(np.ceil(np.max(np.abs(b - a)) / resolution)))
    return all(is_valid(a + (b - a) * (k / steps)) for k in range(1, steps + 1))


def plan_joint_path(start: Sequence[float], goal: Sequence[float], is_valid: Callable[[np.ndarray], bool],
                    lower: Sequence[float], upper: Sequence[float], *, time_limit: float = 2.0, seed: int = 0,
                    resolution: float = 0.02) -> np.ndarray:
    """Vertices (K, n) of a collision-free straight-edged path from ``start`` to ``goal``; raises
    :class:`JointPathFailure`. A free straight line is returned as is, without searching."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    for name, q in (("start", start), ("goal", goal)):
        if not is_valid(q):
            raise JointPathFailure(f"the {name} configuration {np.round(q, 3).tolist()} is in collision")
    if _edge_free(is_valid, start, goal, resolution):
        return np.array([start, goal])
    n = len(start)
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    previous_level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(max(1, int(seed) + 1))
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(lambda state: bool(is_valid(np.array([state[i] for i in range(n)]))))
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(resolution / max(space.getMaximumExtent(), 1e-9))
        start_state, goal_state = space.allocState(), space.allocState()
        for i in range(n):
            start_state[i], goal_state[i] = float(start[i]), float(goal[i])
        setup.setStartAndGoalStates(start_state, goal_state)
        setup.setPlanner(og.RRTConnect(info))
        setup.solve(time_limit)
        if not setup.haveExactSolutionPath():
            raise JointPathFailure(f"no joint path found within {time_limit} s (RRT-Connect)")
        states = setup.getSolutionPath().getStates()
        vertices = np.array([[s[i] for i in range(n)] for s in states])
    finally:
        ou.setLogLevel(previous_level)
    return shortcut(vertices, is_valid, resolution)


def shortcut(vertices: np.ndarray, is_valid: Callable[[np.ndarray], bool], resolution: float) -> np.ndarray:
    """Greedy shortcutting: from each kept vertex, jump to the farthest later vertex reachable by a free edge."""
    kept, i = [vertices[0]], 0
    while i < len(vertices) - 1:
        j = len(vertices) - 1
        while j > i + 1 and not _edge_free(is_valid, vertices[i], vertices[j], resolution):
            j -= 1
        kept.append(vertices[j])
        i = j
    return np.array(kept)


@dataclass(frozen=True)
class JointLimits:
    """Per-joint velocity (rad/s), acceleration (rad/s^2) and jerk (rad/s^3) limits."""

    velocity: tuple[float, ...]
    acceleration: tuple[float, ...]
    jerk: tuple[float, ...]


class JointTrajectory:
    """Rest-to-rest ruckig profiles along consecutive straight edges; ``sample(t)`` gives q at time t."""

    def __init__(self, vertices: np.ndarray, profiles: list[Trajectory]):
        self.vertices = vertices
        self._profiles = profiles
        durations = [float(p.duration) for p in profiles]
        self._starts = np.concatenate([[0.0], np.cumsum(durations)])
        self.duration = float(self._starts[-1])

    def __deepcopy__(self, memo) -> "JointTrajectory":
        return self  # never changed after timing

    def sample(self, t: float) -> np.ndarray:
        if not self._profiles or t >= self.duration:
            return self.vertices[-1].copy()
        k = int(np.searchsorted(self._starts, max(t, 0.0), side="right") - 1)
        position, _, _ = self._profiles[k].at_time(max(t, 0.0) - self._starts[k])
        return np.asarray(position)


def time_joint_path(vertices: np.ndarray, limits: JointLimits) -> JointTrajectory:
    """Time ``vertices`` edge by edge under ``limits`` (see the module docstring)."""
    vertices = np.asarray(vertices, float)
    n = vertices.shape[1]
    profiles = []
    for a, b in zip(vertices[:-1], vertices[1:]):
        if np.max(np.abs(b - a)) < 1e-9:
            continue
        generator = Ruckig(n)
        request = InputParameter(n)
        request.current_position, request.target_position = a.tolist(), b.tolist()
        request.current_velocity = request.current_acceleration = [0.0] * n
        request.target_velocity = request.target_acceleration = [0.0] * n
        request.max_velocity = list(limits.velocity)
        request.max_acceleration = list(limits.acceleration)
        request.max_jerk = list(limits.jerk)
        request.synchronization = Synchronization.Phase
        trajectory = Trajectory(n)
        result = generator.calculate(request, trajectory)
        if result not in (Result.Working, Result.Finished):
            raise JointPathFailure(f"ruckig failed ({result}) on the edge {np.round(a, 3)} -> {np.round(b, 3)}")
        profiles.append(trajectory)
    return JointTrajectory(vertices, profiles)
