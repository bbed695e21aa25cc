"""Collision-free planar paths for a differential-drive robot, planned with OMPL.

``plan_path`` searches one of three spaces (LaValle 2006, Ch. 5 and 15.3):

- ``"reeds_shepp"``: shortest car paths with cusps (Reeds & Shepp 1990);
- ``"dubins"``: forward-only car paths (Dubins 1957), e.g. while pushing;
- ``"se2"``: a robot that may turn in place; every edge is executed as
  turn, straight drive (forward or reverse, whichever turns less), turn.

The planner is RRT-Connect (Kuffner & LaValle 2000), or goal-biased RRT for
Dubins, followed by a deterministic greedy shortcut pass.  Edges are checked against the occupancy distance field
with certified adaptive sampling: between two samples no footprint point moves
farther than ``L * h`` (``L = 1 + reach / turning_radius`` for car paths), so
an interval whose end slacks sum to more than ``L * h`` cannot collide.
Intervals that are not certified are bisected down to ``check_resolution``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from .occupancy import Footprint, OccupancyMap
from .se2 import turn_drive_turn, turn_drive_turn_samples, wrap_angle

SPACES = ("reeds_shepp", "dubins", "se2")
EDGE_RANGE = 0.5
"""Longest tree edge (m of path length): short edges are cheap to check and explore clutter well."""


class PathPlanningFailure(RuntimeError):
    """No collision-free path: the message names start, goal and the reason."""


@dataclass(frozen=True)
class Path:
    """A planar path in the world frame W.

    ``poses`` is (N, 3): x, y, theta.  ``directions[i]`` is the travel
    direction on the segment from pose i to pose i + 1: +1 forward, -1
    reverse, 0 turning in place (:data:`.se2.TURN_IN_PLACE`); the last entry
    repeats the final segment's.
    ``goal_index`` names which candidate goal the path reaches.
    """

    def __deepcopy__(self, memo) -> "Path":
        """A path is never changed after planning: share it."""
        return self


    poses: np.ndarray
    directions: np.ndarray
    goal_index: int = 0

    def __post_init__(self) -> None:
        poses = np.asarray(self.poses, dtype=float).reshape(-1, 3)
        directions = np.asarray(self.directions, dtype=int).reshape(-1)
        if len(directions) != len(poses):
            raise ValueError("directions needs one entry per pose")
        object.__setattr__(self, "poses", poses)
        object.__setattr__(self, "directions", directions)

    @property
    def length(self) -> float:
        """Translational arc length (m); turns in place add nothing."""
        return float(np.sum(np.hypot(*np.diff(self.poses[:, :2], axis=0).T)))

    @property
    def has_reverse(self) -> bool:
        return bool(np.any(self.directions[:-1] < 0))

    def segments(self) -> list["Path"]:
        """Sub-paths of constant direction, split at cusps (shared end poses)."""
        if len(self.poses) < 2:
            return [self]
        travel = self.directions[:-1]
        breaks = np.flatnonzero(np.diff(travel)) + 1
        bounds = np.concatenate([[0], breaks, [len(travel)]])
        return [
            Path(self.poses[a : b + 1], np.full(b - a + 1, travel[a]), self.goal_index)
            for a, b in zip(bounds[:-1], bounds[1:])
        ]

    def interpolate(self, spacing: float, angle_spacing: float = 0.05) -> "Path":
        """Insert poses so that no step exceeds ``spacing`` (m) or ``angle_spacing`` (rad)."""
        poses, directions = [self.poses[:1]], []
        for i in range(len(self.poses) - 1):
            a, b = self.poses[i], self.poses[i + 1]
            turn = wrap_angle(b[2] - a[2])
            steps = max(
                1,
                math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / spacing),
                math.ceil(abs(turn) / angle_spacing),
            )
            f = np.arange(1, steps + 1)[:, None] / steps
            block = a + f * np.array([b[0] - a[0], b[1] - a[1], turn])
            block[:, 2] = wrap_angle(block[:, 2])
            poses.append(block)
            directions.append(np.full(steps, self.directions[i]))
        directions.append(self.directions[-1:])
        return Path(np.concatenate(poses), np.concatenate(directions), self.goal_index)


def plan_path(
    occupancy: OccupancyMap,
    footprint: Footprint,
    start: Sequence[float],
    goal: Sequence[float] | Sequence[Sequence[float]],
    *,
    space: str = "reeds_shepp",
    turning_radius: float = 0.2,
    margin: float = 0.02,
    time_limit: float = 1.0,
    seed: int = 0,
    goal_tolerance: float = 1e-6,
    sample_spacing: float = 0.01,
    check_resolution: float = 0.004,
    max_edge_checks: int | None = None,
) -> Path:
    """Plan a collision-free path from ``start`` to ``goal`` (world poses x, y, theta).

    ``goal`` is one pose or a list of candidate poses used as one goal set;
    the returned ``Path.goal_index`` says which was reached.  The result is
    sampled every ``sample_spacing`` metres, with exact cusps.  With
    ``max_edge_checks`` the search stops after that many edge checks (work,
    not wall time, so the same seed gives the same path however loaded the
    machine is; ``time_limit`` then only caps the wall time as a safety net);
    without it, after ``time_limit`` seconds.  Raises ``PathPlanningFailure``.
    """
    if space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, not {space!r}")
    start = np.asarray(start, dtype=float).reshape(3)
    goals = np.asarray(goal, dtype=float).reshape(-1, 3)
    checker = _EdgeChecker(occupancy, footprint, margin, space, turning_radius, check_resolution)
    start_slack = checker.pose_slack(start)
    if start_slack < 0.0:
        raise PathPlanningFailure(
            f"start {_fmt(start)} is in collision (clearance short by {-start_slack:.3f} m "
            f"with margin {margin} m); goal {_fmt(goals[0])}"
        )
    goal_slack = occupancy.slack(footprint, goals, margin)
    if np.all(goal_slack < 0.0):
        raise PathPlanningFailure(
            f"every goal is in collision: {', '.join(_fmt(g) for g in goals)} "
            f"(clearance short by {-goal_slack.max():.3f} m with margin {margin} m); "
            f"start {_fmt(start)}"
        )
    states = _solve(checker, start, goals[goal_slack >= 0.0], time_limit, seed, goal_tolerance, max_edge_checks)
    vertices = checker.shortcut(states)
    goal_index = int(np.argmin(np.sum(np.abs(goals - vertices[-1]), axis=1)))
    return checker.densify(vertices, sample_spacing, goal_index)


def _fmt(pose: np.ndarray) -> str:
    return f"({pose[0]:.3f}, {pose[1]:.3f}, {pose[2]:.3f})"


def _solve(checker, start, goals, time_limit, seed, goal_tolerance, max_edge_checks=None) -> np.ndarray:
    """RRT-Connect from start to the goal set; returns the vertex poses (K, 3)."""
    previous_level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(max(1, int(seed) + 1))
        state_space = checker.state_space
        setup = og.SimpleSetup(state_space)
        info = setup.getSpaceInformation()
        setup.setStateValidityChecker(checker.state_is_valid)
        validator = _MotionValidator(info, checker)
        info.setMotionValidator(validator)
        setup.setStartState(checker.to_state(start))
        goal_set = ob.GoalStates(info)
        for pose in goals:
            goal_set.addState(checker.to_state(pose))
        goal_set.setThreshold(goal_tolerance)
        setup.setGoal(goal_set)
        setup.setPlanner(_planner_for(checker.space, info))
        if max_edge_checks is None:
            status = setup.solve(time_limit)
            budget = f"{time_limit} s"
        else:
            work = ob.PlannerTerminationCondition(lambda: checker.edge_checks >= max_edge_checks)
            status = setup.solve(ob.plannerOrTerminationCondition(work, ob.timedPlannerTerminationCondition(time_limit)))
            budget = f"{max_edge_checks} edge checks ({checker.edge_checks} made)"
        if not setup.haveExactSolutionPath():
            raise PathPlanningFailure(
                f"no path from {_fmt(start)} to {', '.join(_fmt(g) for g in goals)} "
                f"found within {budget} ({status}, space {checker.space})"
            )
        solution = setup.getSolutionPath()
        return np.array([checker.from_state(s) for s in solution.getStates()])
    finally:
        ou.setLogLevel(previous_level)


def _planner_for(space: str, info: ob.SpaceInformation) -> ob.Planner:
    """RRT-Connect, except single-tree goal-biased RRT for the asymmetric
    Dubins space, where joining two trees rarely succeeds (LaValle 2006, 14.4)."""
    if space == "dubins":
        planner = og.RRT(info)
        planner.setGoalBias(0.1)
    else:
        planner = og.RRTConnect(info)
    planner.setRange(EDGE_RANGE)
    return planner


class _MotionValidator(ob.MotionValidator):
    """OMPL hook delegating edge checks to the certified edge checker."""

    def __init__(self, info: ob.SpaceInformation, checker: "_EdgeChecker") -> None:
        super().__init__(info)
        self._checker = checker

    def checkMotion(self, s1, s2, *last_valid) -> bool:  # noqa: N802 (OMPL's name)
        checker = self._checker
        return checker.edge_is_free(checker.from_state(s1), checker.from_state(s2))


class _EdgeChecker:
    """Pose and edge validity for one query, plus edge interpolation."""

    def __init__(self, occupancy, footprint, margin, space, turning_radius, check_resolution, coarse_step=0.05):
        self.occupancy = occupancy
        self.footprint = footprint
        self.margin = margin
        self.space = space
        self.check_resolution = check_resolution
        self.coarse_step = coarse_step
        self.first_pass_stride = 4
        self.edge_checks = 0
        xmin, ymin, xmax, ymax = occupancy.bounds
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0, xmin)
        bounds.setLow(1, ymin)
        bounds.setHigh(0, xmax)
        bounds.setHigh(1, ymax)
        if space == "reeds_shepp":
            self.state_space = ob.ReedsSheppStateSpace(turning_radius)
        elif space == "dubins":
            self.state_space = ob.DubinsStateSpace(turning_radius, False)
        else:
            self.state_space = ob.SE2StateSpace()
        self.state_space.setBounds(bounds)
        self.reach = footprint.reach
        self.lipschitz = 1.0 + self.reach / turning_radius
        self._a = self.state_space.allocState()
        self._b = self.state_space.allocState()
        self._scratch = self.state_space.allocState()

    def to_state(self, pose):
        state = self.state_space.allocState()
        state.setX(float(pose[0]))
        state.setY(float(pose[1]))
        state.setYaw(float(wrap_angle(pose[2])))
        return state

    @staticmethod
    def from_state(state) -> np.ndarray:
        return np.array([state.getX(), state.getY(), state.getYaw()])

    def pose_slack(self, pose) -> float:
        return self.occupancy.pose_slack(self.footprint, pose, self.margin)

    def state_is_valid(self, state) -> bool:
        x, y, yaw = state.getX(), state.getY(), state.getYaw()
        return self.pose_slack((x, y, yaw)) >= 0.0

    def edge_sampler(self, a: np.ndarray, b: np.ndarray) -> tuple[Callable, float]:
        """A function of fractions in [0, 1] giving poses on edge a->b, and the
        edge's length in units of maximal footprint displacement."""
        if self.space == "se2":
            return turn_drive_turn(a, b, self.reach)
        sa, sb, scratch = self._a, self._b, self._scratch
        for state, pose in ((sa, a), (sb, b)):
            state.setX(float(pose[0]))
            state.setY(float(pose[1]))
            state.setYaw(float(wrap_angle(pose[2])))
        interpolate = self.state_space.interpolate

        def poses_at(fractions: np.ndarray) -> np.ndarray:
            out = np.empty((len(fractions), 3))
            for i, f in enumerate(fractions):
                interpolate(sa, sb, float(f), scratch)
                out[i] = scratch.getX(), scratch.getY(), scratch.getYaw()
            return out

        return poses_at, self.state_space.distance(sa, sb) * self.lipschitz

    def edge_is_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Certified check that the footprint stays clear along edge a->b."""
        self.edge_checks += 1
        poses_at, extent = self.edge_sampler(a, b)
        n = max(1, math.ceil(extent / self.coarse_step))
        lo = np.linspace(0.0, 1.0, n + 1)
        slack = np.empty(n + 1)
        first_pass = np.zeros(n + 1, dtype=bool)
        first_pass[:: self.first_pass_stride] = True
        first_pass[-1] = True
        for selected in (first_pass, ~first_pass):
            if not np.any(selected):
                continue
            slack[selected] = self.occupancy.slack(self.footprint, poses_at(lo[selected]), self.margin)
            if np.any(slack[selected] < 0.0):
                return False
        lo, hi, slack_lo, slack_hi = lo[:-1], lo[1:], slack[:-1], slack[1:]
        while True:
            width = (hi - lo) * extent
            pending = slack_lo + slack_hi < width
            if not np.any(pending) or width[0] <= self.check_resolution:
                return True
            lo, hi, slack_lo, slack_hi = lo[pending], hi[pending], slack_lo[pending], slack_hi[pending]
            mid = 0.5 * (lo + hi)
            slack_mid = self.occupancy.slack(self.footprint, poses_at(mid), self.margin)
            if np.any(slack_mid < 0.0):
                return False
            lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
            slack_lo, slack_hi = (
                np.concatenate([slack_lo, slack_mid]),
                np.concatenate([slack_mid, slack_hi]),
            )

    def shortcut(self, vertices: np.ndarray) -> np.ndarray:
        """Greedy deterministic shortcutting: from each kept vertex jump to the
        farthest later vertex reachable by one free edge."""
        kept = [0]
        while kept[-1] < len(vertices) - 1:
            i = kept[-1]
            j = len(vertices) - 1
            while j > i + 1 and not self.edge_is_free(vertices[i], vertices[j]):
                j -= 1
            kept.append(j)
        return vertices[kept]

    def densify(self, vertices: np.ndarray, spacing: float, goal_index: int) -> Path:
        """Sample every edge every ``spacing`` metres (and at its cusps)."""
        poses, directions = [vertices[:1]], []
        for a, b in zip(vertices[:-1], vertices[1:]):
            edge_poses, edge_directions = self._sample_edge(a, b, spacing)
            poses.append(edge_poses[1:])
            directions.append(edge_directions)
        directions = np.concatenate(directions + [[0]]) if directions else np.zeros(1, int)
        if len(directions) > 1:
            directions[-1] = directions[-2]
        return Path(np.concatenate(poses), directions, goal_index)

    def _sample_edge(self, a, b, spacing):
        """Poses every ``spacing`` metres along edge a->b plus its exact cusps,
        and the direction of each segment."""
        if self.space == "se2":
            return turn_drive_turn_samples(a, b, spacing)
        poses_at, extent = self.edge_sampler(a, b)
        length = extent / self.lipschitz
        fractions = np.linspace(0.0, 1.0, max(2, math.ceil(length / spacing) + 1))
        signs = _tangent_signs(poses_at, fractions)
        cusps = [
            _bisect_sign_change(poses_at, fractions[k], fractions[k + 1], signs[k])
            for k in np.flatnonzero(signs[:-1] != signs[1:])
        ]
        fractions = np.sort(np.concatenate([fractions, cusps]))
        directions = _tangent_signs(poses_at, 0.5 * (fractions[:-1] + fractions[1:]))
        return poses_at(fractions), directions


def _tangent_signs(poses_at, fractions, probe=1e-6):
    """+1 where the edge moves along the heading at ``fractions``, else -1."""
    forward = fractions + probe <= 1.0
    ahead = np.where(forward, fractions + probe, fractions - probe)
    here, there = poses_at(fractions), poses_at(ahead)
    along = (there[:, 0] - here[:, 0]) * np.cos(here[:, 2]) + (there[:, 1] - here[:, 1]) * np.sin(here[:, 2])
    return np.where((along >= 0.0) == forward, 1, -1)


def _bisect_sign_change(poses_at, lo, hi, sign_lo, iterations=40):
    """The fraction in (lo, hi) where the travel direction flips (a cusp)."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if _tangent_signs(poses_at, np.array([mid]))[0] == sign_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
